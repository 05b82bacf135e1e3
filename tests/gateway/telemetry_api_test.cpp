// /api/telemetry (Open MCT's historical telemetry) without sockets, DDS or a recording file: the
// keys, the bounds and their messages, the answer's shape, and the route through GatewayCore.
#include "clients/gateway/telemetry_api.hpp"

#include "services/common/error.hpp"

#include <gtest/gtest.h>

#include <prometheus/text_serializer.h>

namespace swarmtwin::gateway {
namespace {
using nlohmann::json;

// Statuses once a second from t0 = 1767000000000 ms: coverage 0.1 * k at k s.
class FakeSource : public TelemetrySource {
 public:
  static constexpr std::uint64_t kT0Ms = 1767000000000;
  std::size_t count{10};
  std::size_t Points(const TelemetryKey& key, std::uint64_t start_ns, std::uint64_t end_ns, std::size_t max,
                     std::vector<TelemetryPoint>* out) override {
    std::size_t n = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint64_t t_ns = (kT0Ms + 1000 * k) * 1000000;
      if (t_ns < start_ns || t_ns > end_ns) continue;
      if (n++ < max) out->push_back(Point(key, k));
    }
    return n;
  }
  std::optional<TelemetryPoint> Latest(const TelemetryKey& key, std::uint64_t end_ns) override {
    std::optional<TelemetryPoint> last;
    for (std::size_t k = 0; k < count; ++k) {
      if ((kT0Ms + 1000 * k) * 1000000 <= end_ns) last = Point(key, k);
    }
    return last;
  }

 private:
  static TelemetryPoint Point(const TelemetryKey&, std::size_t k) {
    return {.utc_ms = static_cast<double>(kT0Ms + 1000 * k), .value = 0.1 * static_cast<double>(k),
            .mission_s = static_cast<double>(k)};
  }
};

HttpRequest Get(const std::string& query) { return {.method = "GET", .path = "/api/telemetry", .query = query}; }

json Body(const HttpResponse& r) { return json::parse(r.body); }

std::string Metrics(prometheus::Registry& registry) { return prometheus::TextSerializer().Serialize(registry.Collect()); }

TEST(ParseTelemetryKey, ReadsMissionAndRobotKeys) {
  const TelemetryKey m = ParseTelemetryKey("mission.coverage_fraction");
  EXPECT_EQ(m.subject, TelemetryKey::Subject::kMission);
  EXPECT_EQ(m.field, "coverage_fraction");
  const TelemetryKey r = ParseTelemetryKey("robot.12.heading_rad");
  EXPECT_EQ(r.subject, TelemetryKey::Subject::kRobot);
  EXPECT_EQ(r.robot_id, 12u);
  EXPECT_EQ(r.field, "heading_rad");
}

TEST(ParseTelemetryKey, RefusesUnknownKeysNamingTheValidOnes) {
  for (const char* bad : {"mission.speed", "robot.x.u", "robot.3", "robot..u", "robot.3.speed", "coverage", ""}) {
    try {
      ParseTelemetryKey(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find("\"" + std::string(bad) + "\""), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("coverage_fraction, sources_confirmed"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("u, v, heading_rad, state, samples_sent"), std::string::npos) << e.what();
    }
  }
}

TEST(TelemetryValue, ReadsFieldsAndEnumsAsTheirIndex) {
  const json status{{"coverage_fraction", 0.5}, {"phase", "COMPLETE"}, {"robots_lost", 1}};
  EXPECT_EQ(TelemetryValue(ParseTelemetryKey("mission.coverage_fraction"), status), 0.5);
  EXPECT_EQ(TelemetryValue(ParseTelemetryKey("mission.phase"), status), 3.0);
  EXPECT_EQ(TelemetryValue(ParseTelemetryKey("mission.robots_lost"), status), 1.0);
  EXPECT_FALSE(TelemetryValue(ParseTelemetryKey("mission.samples_accepted"), status));
  const json robot{{"uv", {1.5, 2.5}}, {"heading_rad", 0.25}, {"state", "PAUSED"}, {"samples_sent", 9}};
  EXPECT_EQ(TelemetryValue(ParseTelemetryKey("robot.1.u"), robot), 1.5);
  EXPECT_EQ(TelemetryValue(ParseTelemetryKey("robot.1.v"), robot), 2.5);
  EXPECT_EQ(TelemetryValue(ParseTelemetryKey("robot.1.state"), robot), 5.0);
  EXPECT_EQ(TelemetryValue(ParseTelemetryKey("robot.1.samples_sent"), robot), 9.0);
  EXPECT_FALSE(TelemetryValue(ParseTelemetryKey("robot.1.state"), json{{"state", "FLYING"}}));
}

TEST(TelemetryApi, AnswersThePointsInTheRangeInclusive) {
  FakeSource source;
  prometheus::Registry registry;
  TelemetryApi api(&source, registry);
  const auto r = api.Handle(Get("key=mission.coverage_fraction&start=1767000002000&end=1767000004000"));
  ASSERT_EQ(r.status, 200) << r.body;
  const json b = Body(r);
  EXPECT_EQ(b["key"], "mission.coverage_fraction");
  ASSERT_EQ(b["points"].size(), 3u);
  EXPECT_EQ(b["points"][0]["utc"], 1767000002000.0);
  EXPECT_DOUBLE_EQ(b["points"][2]["value"].get<double>(), 0.4);
  EXPECT_EQ(b["points"][2]["mission_s"], 4.0);
  EXPECT_NE(Metrics(registry).find("swarmtwin_gateway_telemetry_requests_total{result=\"ok\"} 1"), std::string::npos);
}

TEST(TelemetryApi, LatestAnswersTheLastPointAtOrBeforeTheEnd) {
  FakeSource source;
  prometheus::Registry registry;
  TelemetryApi api(&source, registry);
  const json b = Body(api.Handle(Get("key=robot.2.u&start=1767000000000&end=1767000005500&latest=1")));
  ASSERT_EQ(b["points"].size(), 1u);
  EXPECT_EQ(b["points"][0]["utc"], 1767000005000.0);
  // A latest point before the range's start is not in the range.
  EXPECT_TRUE(Body(api.Handle(Get("key=robot.2.u&start=1767000100000&end=1767000200000&latest=1")))["points"].empty());
}

TEST(TelemetryApi, RefusesBadInputWith400NamingTheValueAndCountsIt) {
  FakeSource source;
  prometheus::Registry registry;
  TelemetryApi api(&source, registry);
  const struct {
    std::string query, message, result;
  } cases[] = {
      {"start=1&end=2", "key (missing); expected key=mission.<field> or robot.<id>.<field>", "bad_key"},
      {"key=mission.speed&start=1&end=2", "telemetry key \"mission.speed\": expected mission.<field>", "bad_key"},
      {"key=mission.phase&start=abc&end=2", "start=\"abc\", end=\"2\"; expected whole ms since the Unix epoch", "bad_range"},
      {"key=mission.phase&start=-5&end=2", "start=\"-5\"", "bad_range"},
      {"key=mission.phase&end=2", "start=(missing)", "bad_range"},
      {"key=mission.phase&start=1.5&end=2", "start=\"1.5\"", "bad_range"},
      {"key=mission.phase&start=0&end=18446744073709", "in [0, 18446744073708]", "bad_range"},
      {"key=mission.phase&start=2000&end=1000", "start=2000 is after end=1000; expected start <= end", "reversed_range"},
      {"key=mission.phase&start=0&end=2678400001", "the range 2678400001 ms is longer than 2678400000 ms (31 days)",
       "range_too_long"},
      {"key=mission.phase&start=0&end=1&latest=yes", "latest=\"yes\"; expected latest=0 or latest=1", "bad_latest"},
  };
  for (const auto& c : cases) {
    const auto r = api.Handle(Get(c.query));
    EXPECT_EQ(r.status, 400) << c.query;
    EXPECT_NE(Body(r)["error"].get<std::string>().find(c.message), std::string::npos) << c.query << ": " << r.body;
  }
  const std::string metrics = Metrics(registry);
  for (const char* result : {"bad_key\"} 2", "bad_range\"} 5", "reversed_range\"} 1", "range_too_long\"} 1", "bad_latest\"} 1"}) {
    EXPECT_NE(metrics.find(std::string("swarmtwin_gateway_telemetry_requests_total{result=\"") + result), std::string::npos)
        << result << "\n" << metrics;
  }
}

TEST(TelemetryApi, RefusesAnAnswerAboveTheBoundNamingTheCount) {
  FakeSource source;
  source.count = TelemetryApi::kMaxPoints + 1;
  prometheus::Registry registry;
  TelemetryApi api(&source, registry);
  const auto r = api.Handle(Get("key=mission.coverage_fraction&start=1767000000000&end=1768000000000"));
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("has 200001 points in [1767000000000, 1768000000000]; at most 200000 are answered; expected "
                        "a narrower range"),
            std::string::npos)
      << r.body;
}

TEST(TelemetryApi, WithoutARecordingNamesHistoryButStillChecksTheKey) {
  prometheus::Registry registry;
  TelemetryApi api(nullptr, registry);
  const auto r = api.Handle(Get("key=mission.coverage_fraction&start=0&end=1000"));
  EXPECT_EQ(r.status, 404);
  EXPECT_NE(r.body.find("this gateway has no recording, so no history of mission.coverage_fraction; start it with "
                        "--history FILE"),
            std::string::npos)
      << r.body;
  EXPECT_EQ(api.Handle(Get("key=nope&start=0&end=1000")).status, 400);
}

// The route through the core: GET /api/telemetry reaches the source given in the options.
class NoTwin : public TwinPort {
 public:
  json Status() override { throw Error(ErrorCode::kTimeout, "no twin"); }
  json Robots() override { return json::array(); }
  json Sources() override { return json::array(); }
  std::string MapExport() override { return {}; }
  json Command(const std::string&) override { return {}; }
  std::vector<Matched> MatchedEndpoints() override { return {}; }
  json AlarmAction(std::uint64_t, const std::string&, const std::string&) override { return {}; }
};

TEST(GatewayCore, RoutesApiTelemetryToTheRecordingsPoints) {
  FakeSource source;
  NoTwin twin;
  GatewayOptions options;
  options.operator_token = "t";
  options.telemetry = &source;
  GatewayCore core(options, twin);
  const auto r = core.HandleHttp(Get("key=mission.coverage_fraction&start=1767000000000&end=1767000009000"));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(Body(r)["points"].size(), 10u);
  EXPECT_NE(core.MetricsText().find("swarmtwin_gateway_telemetry_requests_total{result=\"ok\"} 1"), std::string::npos);
}

}  // namespace
}  // namespace swarmtwin::gateway
