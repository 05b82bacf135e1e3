// GatewayCore and SendQueue without sockets or DDS: the protocol, the HTTP routes, the queue policy.
#include "clients/gateway/gateway_core.hpp"
#include "services/common/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace swarmtwin::gateway {
namespace {
using nlohmann::json;

// The twin port of a unit test: fixed answers, or kTimeout when there is "no twin".
class FixedTwin : public TwinPort {
 public:
  bool up{true};
  std::vector<std::string> commands;
  json status{{"mission_id", 1},      {"phase", "RUNNING"},      {"coverage_fraction", 0.25},
              {"mean_certainty", 0.3}, {"covered_cells", 100},     {"total_cells", 400},
              {"coverage_threshold", 0.8}, {"sources_confirmed", 2}, {"robots_alive", 4},
              {"robots_lost", 0},
              {"robots_by_state", {{"RW", 2}, {"PSO", 1}, {"DW", 1}, {"CA", 0}, {"NICHE", 0}, {"PAUSED", 0}, {"DONE", 0}}},
              {"elapsed_s", 12.5},     {"time_complete_s", nullptr}, {"samples_accepted", 1234},
              {"samples_duplicate", 5}, {"samples_rejected", 7},     {"sample_gaps", 1}};
  json Status() override { return Check(status); }
  json Robots() override { return Check(json::array()); }
  json Sources() override { return Check(json::array()); }
  std::string MapExport() override { return Check(json("ot")).get<std::string>(); }
  json Command(const std::string& kind) override {
    commands.push_back(kind);
    return Check(status);
  }
  std::vector<Matched> MatchedEndpoints() override { return {{"swarmtwin/twin/status", "reader", 1}}; }
  std::vector<std::string> alarm_actions;
  json AlarmAction(std::uint64_t alarm_id, const std::string& action, const std::string& user) override {
    if (alarm_id != 3) throw Error(ErrorCode::kNotFound, "alarm " + std::to_string(alarm_id) + " is not listed; listed alarms: 3");
    alarm_actions.push_back(action + " " + std::to_string(alarm_id) + " by " + user);
    return Check(json{{"alarm_id", alarm_id}, {"acknowledged", action == "ack"}});
  }

 private:
  json Check(json value) {
    if (!up) throw Error(ErrorCode::kTimeout, "no twin answered the STATUS query");
    return value;
  }
};

GatewayOptions Options() {
  GatewayOptions o;
  o.operator_token = "0123456789abcdef0123456789abcdef";
  o.dashboard_dir = SWARMTWIN_SOURCE_DIR "/clients/dashboard";
  o.node_modules_dir = o.dashboard_dir + "/node_modules";
  return o;
}

std::vector<OutFrame> Drain(Session& s) {
  std::vector<OutFrame> out;
  while (auto f = s.queue().Pop(std::chrono::milliseconds(0))) out.push_back(*f);
  return out;
}

json LastControl(Session& s) {
  json last;
  for (const auto& f : Drain(s)) {
    if (f.frame_class == FrameClass::kControl) last = json::parse(*f.payload);
  }
  return last;
}

HttpRequest Get(const std::string& path, const std::string& query = {}) {
  return {.method = "GET", .path = path, .query = query};
}

TEST(SendQueue, CoalescesFramesOfTheSameTile) {
  SendQueue q(1 << 20);
  auto text = [](const char* s) { return std::make_shared<const std::string>(s); };
  EXPECT_EQ(q.Push({.frame_class = FrameClass::kTile, .channel = 4, .key = 7, .payload = text("old")}),
            SendQueue::PushResult::kQueued);
  q.Push({.frame_class = FrameClass::kStatus, .channel = 1, .key = 1, .payload = text("s")});
  EXPECT_EQ(q.Push({.frame_class = FrameClass::kTile, .channel = 4, .key = 7, .payload = text("new")}),
            SendQueue::PushResult::kCoalesced);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(*q.Pop(std::chrono::milliseconds(0))->payload, "new");  // at the older frame's place
  EXPECT_EQ(q.counters().coalesced, 1u);
}

TEST(SendQueue, DropsTilesFirstThenRobotsAndNeverStatus) {
  SendQueue q(400);
  const auto big = std::make_shared<const std::string>(std::string(100, 'x'));
  q.Push({.frame_class = FrameClass::kStatus, .channel = 1, .payload = big});
  q.Push({.frame_class = FrameClass::kRobot, .channel = 2, .key = 1, .payload = big});
  for (std::uint64_t k = 0; k < 3; ++k) q.Push({.frame_class = FrameClass::kTile, .channel = 4, .key = k, .payload = big});
  const auto c = q.counters();
  EXPECT_EQ(c.dropped[static_cast<int>(FrameClass::kTile)], 2u);
  EXPECT_EQ(c.dropped[static_cast<int>(FrameClass::kRobot)], 0u);
  EXPECT_LE(q.bytes(), 400u);
  for (std::uint64_t m = 1; m <= 3; ++m) q.Push({.frame_class = FrameClass::kStatus, .channel = 1, .key = m, .payload = big});
  EXPECT_EQ(q.counters().dropped[static_cast<int>(FrameClass::kStatus)], 0u);
  EXPECT_GE(q.counters().dropped[static_cast<int>(FrameClass::kRobot)], 1u);
}

TEST(SendQueue, ReportsOverflowWhenStatusAloneExceedsTheBound) {
  SendQueue q(300);
  const auto big = std::make_shared<const std::string>(std::string(200, 'x'));
  EXPECT_EQ(q.Push({.frame_class = FrameClass::kStatus, .payload = big}), SendQueue::PushResult::kQueued);
  EXPECT_EQ(q.Push({.frame_class = FrameClass::kControl, .payload = big}), SendQueue::PushResult::kOverflow);
}

TEST(SendQueue, KeepsOnlyTheNewestUnsentStatusOfAMissionInItsPlace) {
  SendQueue q(1 << 20);
  auto text = [](const char* s) { return std::make_shared<const std::string>(s); };
  q.Push({.frame_class = FrameClass::kStatus, .channel = 1, .key = 7, .payload = text("old")});
  q.Push({.frame_class = FrameClass::kTile, .channel = 4, .key = 1, .payload = text("tile")});
  EXPECT_EQ(q.Push({.frame_class = FrameClass::kStatus, .channel = 1, .key = 7, .payload = text("new")}),
            SendQueue::PushResult::kCoalesced);
  EXPECT_EQ(*q.Pop(std::chrono::milliseconds(0))->payload, "new");
  EXPECT_EQ(*q.Pop(std::chrono::milliseconds(0))->payload, "tile");
  q.Push({.frame_class = FrameClass::kStatus, .channel = 1, .key = 7, .payload = text("next")});
  EXPECT_EQ(*q.Pop(std::chrono::milliseconds(0))->payload, "next") << "a status sent is never replaced";
}

TEST(SendQueue, RejectsAZeroBound) {
  try {
    SendQueue q(0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "SendQueue: max_bytes 0; expected at least 1 byte");
  }
}

TEST(MessageDataFrame, IsOpcodeSubscriptionTimeThenPayload) {
  const std::string f = MessageDataFrame(0x01020304u, 0x1122334455667788ull, "{}");
  ASSERT_EQ(f.size(), 15u);
  EXPECT_EQ(f[0], 0x01);
  EXPECT_EQ(static_cast<unsigned char>(f[1]), 0x04);
  EXPECT_EQ(static_cast<unsigned char>(f[4]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(f[5]), 0x88);
  EXPECT_EQ(static_cast<unsigned char>(f[12]), 0x11);
  EXPECT_EQ(f.substr(13), "{}");
}

TEST(GatewayCore, NewSessionGetsServerInfoThenAdvertiseThenTheCommandServices) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  auto s = core.OpenSession();
  const auto frames = Drain(*s);
  ASSERT_EQ(frames.size(), 3u);
  const json info = json::parse(*frames[0].payload);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json({"services"}));
  EXPECT_EQ(info["supportedEncodings"], json({"json"}));
  const json services = json::parse(*frames[2].payload);
  EXPECT_EQ(services["op"], "advertiseServices");
  ASSERT_EQ(services["services"].size(), 3u);
  EXPECT_EQ(services["services"][0]["name"], "/swarmtwin/mission/pause");
  EXPECT_NO_THROW(json::parse(services["services"][0]["request"]["schema"].get<std::string>()));
  const json advertise = json::parse(*frames[1].payload);
  EXPECT_EQ(advertise["op"], "advertise");
  ASSERT_EQ(advertise["channels"].size(), 5u);
  for (const auto& c : advertise["channels"]) {
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_NO_THROW(json::parse(c["schema"].get<std::string>()));
  }
}

TEST(GatewayCore, LateJoinerGetsTheCachedPictureOnSubscribe) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  core.OnStatus(twin.status);
  core.OnTile({.tile_id = 3, .version = 2, .certainty = {1, 2, 3}});
  core.OnTile({.tile_id = 3, .version = 1, .certainty = {9}});  // older: ignored
  auto s = core.OpenSession();
  Drain(*s);
  ASSERT_TRUE(core.HandleClientText(*s, R"({"op":"subscribe","subscriptions":[{"id":5,"channelId":4},{"id":6,"channelId":1}]})"));
  const auto frames = Drain(*s);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(json::parse(*frames[0].payload)["certainty"], json({1, 2, 3}));
  EXPECT_EQ(json::parse(*frames[1].payload)["coverage_fraction"], 0.25);
  EXPECT_EQ(s->SubscriptionsFor(4), std::vector<std::uint32_t>{5});
  core.OnStatus(twin.status);
  EXPECT_EQ(Drain(*s).size(), 1u);  // then deltas
}

TEST(GatewayCore, SubscribeToAnUnknownChannelNamesTheChannels) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  auto s = core.OpenSession();
  Drain(*s);
  EXPECT_TRUE(core.HandleClientText(*s, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})"));
  const json status = LastControl(*s);
  EXPECT_EQ(status["op"], "status");
  EXPECT_EQ(status["level"], 2);
  EXPECT_EQ(status["message"],
            "subscribe: unknown channel 99; channels are 1 (swarmtwin/twin/status), 2 (swarmtwin/robot/state), "
            "3 (swarmtwin/twin/source), 4 (swarmtwin/twin/coverage_tile), 7 (swarmtwin/robot/states)");
}

TEST(GatewayCore, MalformedAndUnsupportedMessagesAreAnsweredAndCounted) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  auto s = core.OpenSession();
  Drain(*s);
  EXPECT_TRUE(core.HandleClientText(*s, "{not json"));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("malformed JSON message"), std::string::npos);
  EXPECT_TRUE(core.HandleClientText(*s, R"({"op":"advertise","channels":[]})"));
  EXPECT_EQ(LastControl(*s)["message"],
            "op \"advertise\" is not supported; this server publishes only (subscribe, unsubscribe)");
  EXPECT_FALSE(core.HandleClientText(*s, std::string(70000, ' ')));  // oversized: close
  const std::string metrics = core.MetricsText();
  EXPECT_NE(metrics.find("swarmtwin_gateway_bad_client_messages_total{reason=\"malformed\"} 1"), std::string::npos);
  EXPECT_NE(metrics.find("swarmtwin_gateway_bad_client_messages_total{reason=\"oversized\"} 1"), std::string::npos);
}

TEST(GatewayCore, InvalidUtf8FromAClientIsAnsweredNotThrown) {
  // Found by fuzzing: the parse error quoted the byte 0x99 and dumping it threw type_error 316
  // out of the handler (civetweb's worker thread: the process ended).
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  auto s = core.OpenSession();
  Drain(*s);
  EXPECT_TRUE(core.HandleClientText(*s, "{\"\x99p\": "));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("malformed JSON message"), std::string::npos);
  // Also found by fuzzing: a number too large for a double is nlohmann's out_of_range, not parse_error.
  EXPECT_TRUE(core.HandleClientText(*s, R"({"op": 1E999})"));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("number overflow"), std::string::npos);
  const HttpResponse r = core.HandleHttp(Get("/no\xff-such"));
  EXPECT_EQ(r.status, 404);
  EXPECT_NE(json::parse(r.body)["error"].get<std::string>().find("no resource /no"), std::string::npos);
}

TEST(GatewayCore, RefusesAWebSocketFromAForeignOriginOrWithoutOurSubprotocol) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  std::string why;
  HttpRequest up{.method = "GET", .path = "/", .headers = {{"host", "127.0.0.1:8080"},
                                                          {"sec-websocket-protocol", "foxglove.websocket.v1"}}};
  EXPECT_TRUE(core.AcceptWebSocket(up, &why));
  up.headers["origin"] = "http://127.0.0.1:8080";
  EXPECT_TRUE(core.AcceptWebSocket(up, &why));
  up.headers["origin"] = "http://evil.example";
  EXPECT_FALSE(core.AcceptWebSocket(up, &why));
  EXPECT_EQ(why, "origin http://evil.example is not this gateway's (http://127.0.0.1:8080) nor one allowed by --allow-origin");
  up.headers.erase("origin");
  up.headers["sec-websocket-protocol"] = "chat, foxglove.sdk.v1";
  EXPECT_TRUE(core.AcceptWebSocket(up, &why));
  up.headers["sec-websocket-protocol"] = "chat";
  EXPECT_FALSE(core.AcceptWebSocket(up, &why));
  EXPECT_EQ(why, "subprotocol \"chat\" offered; expected foxglove.websocket.v1 or foxglove.sdk.v1");
}

TEST(GatewayCore, CommandsNeedPostAndTheOperatorToken) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  EXPECT_EQ(core.HandleHttp(Get("/api/command/pause")).status, 405);
  HttpRequest post{.method = "POST", .path = "/api/command/pause", .headers = {{"host", "127.0.0.1:8080"}}};
  const HttpResponse none = core.HandleHttp(post);
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(json::parse(none.body)["error"], "commands need Authorization: Bearer <operator token>");
  post.headers["authorization"] = "Bearer wrong";
  EXPECT_EQ(core.HandleHttp(post).status, 403);
  post.headers["authorization"] = "Bearer " + Options().operator_token;
  post.headers["origin"] = "http://evil.example";
  EXPECT_EQ(core.HandleHttp(post).status, 403);
  EXPECT_TRUE(twin.commands.empty());
  post.headers["origin"] = "http://127.0.0.1:8080";
  const HttpResponse ok = core.HandleHttp(post);
  EXPECT_EQ(ok.status, 200);
  EXPECT_EQ(json::parse(ok.body)["command"], "pause");
  EXPECT_EQ(twin.commands, std::vector<std::string>{"pause"});
  post.path = "/api/command/start";
  const HttpResponse unknown = core.HandleHttp(post);
  EXPECT_EQ(unknown.status, 404);
  EXPECT_EQ(json::parse(unknown.body)["error"], "unknown command \"start\"; expected pause, resume or abort");
}

TEST(GatewayCore, RestReadsAreTheTwinsAnswersAndATimeoutIs504) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  const HttpResponse status = core.HandleHttp(Get("/api/status"));
  EXPECT_EQ(status.status, 200);
  EXPECT_EQ(json::parse(status.body), twin.status);
  twin.up = false;
  const HttpResponse down = core.HandleHttp(Get("/api/status"));
  EXPECT_EQ(down.status, 504);
  EXPECT_EQ(json::parse(down.body)["error"], "no twin answered the STATUS query");
}

TEST(GatewayCore, StaticFilesStayInsideTheirFolders) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  EXPECT_EQ(core.HandleHttp(Get("/app/../../CMakeLists.txt")).status, 404);
  EXPECT_EQ(core.HandleHttp(Get("/vendor/playwright-core/package.json")).status, 404);
  EXPECT_EQ(core.HandleHttp(Get("/vendor/three/../../package.json")).status, 404);
  EXPECT_EQ(core.HandleHttp(Get("/nothing")).status, 404);
  const HttpResponse post = core.HandleHttp({.method = "POST", .path = "/"});
  EXPECT_EQ(post.status, 405);
}

TEST(GatewayCore, MetricsSayTheTwinIsDownWithoutFailing) {
  FixedTwin twin;
  twin.up = false;
  GatewayCore core(Options(), twin);
  const std::string text = core.MetricsText();
  EXPECT_NE(text.find("swarmtwin_twin_up 0"), std::string::npos);
  EXPECT_EQ(text.find("swarmtwin_coverage_fraction"), std::string::npos);
}

TEST(GatewayCore, MetricsPassPromtool) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  core.HandleHttp(Get("/api/status"));
  const auto file = std::filesystem::temp_directory_path() / ("gateway-metrics-" + std::to_string(::getpid()) + ".txt");
  {
    std::ofstream out(file);
    out << core.MetricsText();
  }
  const std::string command = "promtool check metrics < " + file.string() + " > " + file.string() + ".out 2>&1";
  const int rc = std::system(command.c_str());
  std::ifstream lint(file.string() + ".out");
  const std::string said((std::istreambuf_iterator<char>(lint)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 0) << said;
  std::filesystem::remove(file);
  std::filesystem::remove(file.string() + ".out");
}

TEST(FoxgloveScene, Base64FollowsRfc4648) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64("f"), "Zg==");
}

TEST(FoxgloveScene, GridHoldsEveryTileAtItsPlaceAndNaNWithoutACell) {
  std::map<std::uint32_t, TileData> tiles;
  tiles[1] = {.tile_id = 1, .tile_u = 1, .tile_v = 0, .cells_u = 2, .cells_v = 1, .cell_m = 0.1, .certainty = {250, 255}};
  tiles[0] = {.tile_id = 0, .tile_u = 0, .tile_v = 0, .cells_u = 2, .cells_v = 1, .cell_m = 0.1, .certainty = {0, 125}};
  const json grid = GridMessage(tiles, 1'500'000'000ull);
  EXPECT_EQ(grid["column_count"], 4);
  EXPECT_EQ(grid["row_stride"], 16);
  EXPECT_EQ(grid["timestamp"], json({{"sec", 1}, {"nsec", 500'000'000}}));
  EXPECT_EQ(grid["fields"][0]["type"], 7);  // FLOAT32
  EXPECT_EQ(grid["data"].get<std::string>().size(), 24u);  // 16 bytes in base64
}

TEST(FoxgloveScene, ChannelsNeedBothSchemas) {
  try {
    FoxgloveChannels(json{{"Grid", json::object()}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "FoxgloveChannels: no JSON Schema for foxglove.SceneUpdate; expected "
                           "{\"SceneUpdate\": {...}, \"Grid\": {...}} from @foxglove/schemas");
  }
  FixedTwin twin;
  GatewayOptions o = Options();
  o.foxglove_schemas = {{"SceneUpdate", {{"type", "object"}}}, {"Grid", {{"type", "object"}}}};
  o.scene = {{"colour_map", {{"levels", {"#440154", "#fde725"}}}}};
  GatewayCore core(o, twin);
  auto s = core.OpenSession();
  const auto frames = Drain(*s);
  EXPECT_EQ(json::parse(*frames[1].payload)["channels"].size(), 7u);
  core.OnTile({.tile_id = 2, .cells_u = 1, .cells_v = 1, .cell_m = 0.1, .version = 1, .certainty = {250}});
  ASSERT_TRUE(core.HandleClientText(*s, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":5},{"id":2,"channelId":6}]})"));
  const auto snapshot = Drain(*s);
  ASSERT_EQ(snapshot.size(), 2u);
  const json update = json::parse(*snapshot[0].payload);
  EXPECT_EQ(update["entities"][0]["id"], "tile-2");
  EXPECT_EQ(update["entities"][0]["triangles"][0]["points"].size(), 6u);
  EXPECT_EQ(update["entities"][0]["triangles"][0]["colors"][0], json({{"r", 253 / 255.0}, {"g", 231 / 255.0}, {"b", 37 / 255.0}, {"a", 1.0}}));
  EXPECT_EQ(json::parse(*snapshot[1].payload)["column_count"], 1);
}


// ---- the timeline and Foxglove's playback control ---------------------------------------------

class RecordedPlayback : public PlaybackPort {
 public:
  std::pair<std::uint64_t, std::uint64_t> TimeRange() override { return {1'000'000'000'123ull, 1'000'060'000'000ull}; }
  PlaybackState Control(const PlaybackRequest& request) override {
    requests.push_back(request);
    return {.status = request.play ? PlaybackState::Status::kPlaying : PlaybackState::Status::kPaused,
            .current_ns = request.seek_ns.value_or(0), .speed = request.speed, .request_id = request.request_id};
  }
  std::vector<PlaybackRequest> requests;
};

class FixedTimeline : public TimelinePort {
 public:
  json Range() override { return {{"start_s", 0.0}, {"end_s", 100.0}}; }
  json At(double t_s, std::optional<std::int64_t> since) override {
    return {{"time_s", t_s}, {"since", since ? json(*since) : json(nullptr)}};
  }
};

std::string PlaybackRequestBytes(std::uint8_t command, float speed, std::optional<std::uint64_t> seek, const std::string& id) {
  std::string b(1, '\x03');
  b.push_back(static_cast<char>(command));
  std::uint32_t bits = 0;
  std::memcpy(&bits, &speed, 4);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((bits >> (8 * i)) & 0xff));
  b.push_back(seek ? 1 : 0);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((seek.value_or(0) >> (8 * i)) & 0xff));
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((id.size() >> (8 * i)) & 0xff));
  return b + id;
}

TEST(PlaybackStateFrame, IsTheProtocolsLayout) {
  // status, current time u64 LE, speed f32 LE, did_seek, request id length u32 LE, request id.
  const std::string f = PlaybackStateFrame(
      {.status = PlaybackState::Status::kPlaying, .current_ns = 12345, .speed = 1.0f, .did_seek = true});
  const std::string expected("\x05\x00\x39\x30\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x01\x00\x00\x00\x00", 19);
  EXPECT_EQ(f, expected);
  EXPECT_EQ(PlaybackStateFrame({.request_id = "ab"}).substr(15), std::string("\x02\x00\x00\x00" "ab", 6));
  EXPECT_EQ(TimeFrame(0x0102030405060708ull), std::string("\x02\x08\x07\x06\x05\x04\x03\x02\x01", 9));
}

TEST(ParsePlaybackRequest, ReadsASeekThenPlay) {
  const PlaybackRequest r = ParsePlaybackRequest(PlaybackRequestBytes(0, 2.0f, 100'500'000'000ull, "some-id"));
  EXPECT_TRUE(r.play);
  EXPECT_EQ(r.speed, 2.0f);
  ASSERT_TRUE(r.seek_ns.has_value());
  EXPECT_EQ(*r.seek_ns, 100'500'000'000ull);
  EXPECT_EQ(r.request_id, "some-id");
  EXPECT_FALSE(ParsePlaybackRequest(PlaybackRequestBytes(1, 1.0f, std::nullopt, "p")).seek_ns.has_value());
}

TEST(ParsePlaybackRequest, RefusesEachMalformedFieldNamingIt) {
  const auto refused = [](const std::string& bytes, const std::string& names) {
    try {
      ParsePlaybackRequest(bytes);
      ADD_FAILURE() << "accepted; expected a refusal naming " << names;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
    }
  };
  refused(std::string("\x03\x00", 2), "2 bytes; expected opcode 0x03 and at least 19");
  refused(PlaybackRequestBytes(2, 1.0f, std::nullopt, ""), "command 2; expected 0 (play) or 1 (pause)");
  refused(PlaybackRequestBytes(0, std::nanf(""), std::nullopt, ""), "expected 0 < speed <= 1000");
  refused(PlaybackRequestBytes(0, 0.0f, std::nullopt, ""), "expected 0 < speed <= 1000");
  refused(PlaybackRequestBytes(0, 1.0f, std::nullopt, "abc").substr(0, 20), "request id of 3 bytes with 1 left");
  refused(PlaybackRequestBytes(0, 1.0f, std::nullopt, "\xff\xfe"), "not UTF-8");
}

TEST(GatewayCore, OffersPlaybackControlToFoxgloveSdkClientsOnly) {
  FixedTwin twin;
  RecordedPlayback playback;
  GatewayOptions options = Options();
  options.playback = &playback;
  GatewayCore core(options, twin);
  auto sdk = core.OpenSession("foxglove.sdk.v1");
  const json info = json::parse(*Drain(*sdk).front().payload);
  EXPECT_EQ(info["capabilities"], json({"time", "playbackControl"}));
  EXPECT_EQ(info["dataStartTime"], json({{"sec", 1000}, {"nsec", 123}}));
  EXPECT_EQ(info["dataEndTime"], json({{"sec", 1000}, {"nsec", 60'000'000}}));
  auto v1 = core.OpenSession("foxglove.websocket.v1");
  const json v1_info = json::parse(*Drain(*v1).front().payload);
  EXPECT_EQ(v1_info["capabilities"], json({"time"}));
  EXPECT_FALSE(v1_info.contains("dataStartTime"));

  EXPECT_TRUE(core.HandleClientBinary(*sdk, PlaybackRequestBytes(0, 2.0f, 1'000'000'000'500ull, "r1")));
  ASSERT_EQ(playback.requests.size(), 1u);
  EXPECT_EQ(playback.requests[0].request_id, "r1");
  EXPECT_TRUE(core.HandleClientBinary(*v1, PlaybackRequestBytes(0, 2.0f, std::nullopt, "r2")));
  EXPECT_EQ(playback.requests.size(), 1u) << "a foxglove.websocket.v1 client cannot drive the playback";
  EXPECT_NE(LastControl(*v1)["message"].get<std::string>().find("foxglove.sdk.v1"), std::string::npos);
  EXPECT_TRUE(core.HandleClientBinary(*sdk, PlaybackRequestBytes(0, -1.0f, std::nullopt, "r3")));
  EXPECT_EQ(playback.requests.size(), 1u);
  EXPECT_NE(LastControl(*sdk)["message"].get<std::string>().find("speed -1"), std::string::npos);
  EXPECT_NE(core.MetricsText().find("swarmtwin_gateway_bad_client_messages_total{reason=\"playback_request\"} 1"),
            std::string::npos);

  core.BroadcastPlaybackState({.status = PlaybackState::Status::kEnded, .current_ns = 7});
  core.BroadcastTime(7);
  const auto sdk_frames = Drain(*sdk);
  const auto v1_frames = Drain(*v1);
  ASSERT_EQ(sdk_frames.size(), 2u);
  EXPECT_TRUE(sdk_frames[0].binary && sdk_frames[1].binary);
  EXPECT_EQ((*sdk_frames[0].payload)[0], '\x05');
  ASSERT_EQ(v1_frames.size(), 1u) << "PLAYBACK_STATE goes to foxglove.sdk.v1 clients only; TIME to all";
  EXPECT_EQ((*v1_frames[0].payload)[0], '\x02');
  core.CloseSession(*sdk);
  core.CloseSession(*v1);
}

TEST(GatewayCore, RefusesBinaryMessagesWithoutAPlayback) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  auto s = core.OpenSession("foxglove.sdk.v1");
  Drain(*s);
  EXPECT_TRUE(core.HandleClientBinary(*s, PlaybackRequestBytes(0, 1.0f, std::nullopt, "")));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("only service call requests (opcode 2; no clientPublish)"),
            std::string::npos);
  core.CloseSession(*s);
}

std::string ServiceCall(std::uint32_t service, std::uint32_t call, const std::string& encoding, const std::string& payload) {
  std::string bytes(1, '\x02');
  for (const std::uint32_t v : {service, call, static_cast<std::uint32_t>(encoding.size())}) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  return bytes + encoding + payload;
}

TEST(GatewayCore, CommandServicesNeedTheOperatorTokenAndAnswerTheCaller) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  auto s = core.OpenSession();
  Drain(*s);
  core.HandleClientBinary(*s, ServiceCall(1, 7, "json", R"({})"));
  json failure = LastControl(*s);
  EXPECT_EQ(failure["op"], "serviceCallFailure");
  EXPECT_EQ(failure["callId"], 7);
  EXPECT_NE(failure["message"].get<std::string>().find("\"token\""), std::string::npos) << failure;
  core.HandleClientBinary(*s, ServiceCall(1, 8, "json", R"({"token": "wrong"})"));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("does not match"), std::string::npos);
  core.HandleClientBinary(*s, ServiceCall(9, 9, "json", R"({"token": "x"})"));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("service 9 is not advertised"), std::string::npos);
  core.HandleClientBinary(*s, ServiceCall(1, 10, "cdr", ""));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("expected \"json\""), std::string::npos);
  core.HandleClientBinary(*s, std::string("\x02\x01", 2));
  EXPECT_NE(LastControl(*s)["message"].get<std::string>().find("at least 13"), std::string::npos);
  EXPECT_TRUE(twin.commands.empty());

  core.HandleClientBinary(*s, ServiceCall(1, 11, "json", R"({"token": ")" + Options().operator_token + R"("})"));
  EXPECT_EQ(twin.commands, std::vector<std::string>{"pause"});
  const auto frames = Drain(*s);
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_TRUE(frames[0].binary);
  const std::string& f = *frames[0].payload;
  EXPECT_EQ(static_cast<unsigned char>(f[0]), 0x03);
  EXPECT_EQ(static_cast<unsigned char>(f[5]), 11);  // the call id
  EXPECT_EQ(f.substr(13, 4), "json");
  EXPECT_EQ(json::parse(f.substr(17))["command"], "pause");
  core.CloseSession(*s);
}

TEST(GatewayCore, AnswersTheTimelineAndNamesBadQueries) {
  FixedTwin twin;
  GatewayCore without(Options(), twin);
  const HttpResponse none = without.HandleHttp(Get("/api/at"));
  EXPECT_EQ(none.status, 404);
  EXPECT_NE(none.body.find("--history FILE"), std::string::npos);
  const HttpResponse no_timeline = without.HandleHttp(Get("/api/timeline"));
  EXPECT_EQ(no_timeline.status, 200) << "the page asks on every load: none is an answer";
  EXPECT_EQ(json::parse(no_timeline.body)["recording"], false);

  FixedTimeline timeline;
  GatewayOptions options = Options();
  options.timeline = &timeline;
  GatewayCore core(options, twin);
  EXPECT_EQ(json::parse(core.HandleHttp(Get("/api/timeline")).body)["end_s"], 100.0);
  HttpRequest at = Get("/api/at");
  at.query = "t=12.5&since=3";
  const json picture = json::parse(core.HandleHttp(at).body);
  EXPECT_EQ(picture["time_s"], 12.5);
  EXPECT_EQ(picture["since"], 3);
  for (const char* bad : {"", "t=", "t=abc", "t=1e999", "t=5&since=1.5", "t=5&since=-2"}) {
    at.query = bad;
    const HttpResponse r = core.HandleHttp(at);
    EXPECT_EQ(r.status, 400) << bad;
    EXPECT_NE(r.body.find("expected"), std::string::npos) << r.body;
  }
}

TEST(GatewayCore, SendsAllRobotsInOnePacedMessageOnTheRobotStatesChannel) {
  FixedTwin twin;
  GatewayOptions options = Options();
  options.robot_states_period = std::chrono::hours(1);
  GatewayCore core(options, twin);
  core.OnRobot(1, {{"robot_id", 1}, {"state", "RW"}}, 5'000'000);
  for (std::uint32_t id = 2; id <= 50; ++id) core.OnRobot(id, {{"robot_id", id}, {"state", "RW"}});
  auto s = core.OpenSession();
  Drain(*s);
  core.HandleClientText(*s, R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":7}]})");
  const auto snapshot = Drain(*s);
  ASSERT_EQ(snapshot.size(), 1u) << "the snapshot on subscribe: one message for every robot";
  const json first = json::parse(*snapshot[0].payload);
  EXPECT_EQ(first["robots"].size(), 50u);
  EXPECT_EQ(first["seen_unix_ms"][0], 5);
  core.OnRobot(2, {{"robot_id", 2}, {"state", "DW"}});
  const auto frames = Drain(*s);
  ASSERT_EQ(frames.size(), 1u) << "the first change goes out at once";
  EXPECT_EQ(json::parse(*frames[0].payload)["robots"][1]["state"], "DW");
  for (std::uint32_t id = 1; id <= 50; ++id) core.OnRobot(id, {{"robot_id", id}, {"state", "PSO"}});
  EXPECT_TRUE(Drain(*s).empty()) << "within the period nothing more goes out";
  core.CloseSession(*s);
}

TEST(GatewayCore, CountsEachOpenClientsDroppedFrames) {
  FixedTwin twin;
  GatewayOptions options = Options();
  options.client_queue_bytes = 2048;
  GatewayCore core(options, twin);
  auto s = core.OpenSession();
  Drain(*s);
  core.HandleClientText(*s, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4}]})");
  for (std::uint32_t t = 0; t < 40; ++t) {
    core.OnTile({.tile_id = t, .cells_u = 4, .cells_v = 4, .cell_m = 0.1, .version = 1,
                 .certainty = std::vector<std::uint8_t>(16, 7)});
  }
  const std::string metrics = core.MetricsText();
  const std::string client = "client=\"" + std::to_string(s->id()) + "\"";
  const auto line = metrics.find("swarmtwin_gateway_client_frames_dropped_total{class=\"tile\"," + client + "}");
  ASSERT_NE(line, std::string::npos) << metrics;
  EXPECT_NE(metrics.substr(line, 120).find("} "), std::string::npos);
  EXPECT_EQ(metrics.find("swarmtwin_gateway_client_frames_dropped_total{class=\"tile\"," + client + "} 0\n"),
            std::string::npos) << "the slow client's own tiles were dropped";
  core.CloseSession(*s);
}

json Event(std::uint64_t seq, const std::string& severity, const std::string& kind, std::uint16_t shard = 0) {
  return {{"seq", seq}, {"shard", shard}, {"mission_time_s", 1.0 * seq}, {"wall_time_ns", std::to_string(1000 + seq)},
          {"severity", severity}, {"kind", kind}, {"subject", 0}, {"message", kind + " " + std::to_string(seq)}};
}

TEST(GatewayCore, ServesEventsNewestFirstFilteredAndOnceEach) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  core.OnEvent(Event(1, "info", "phase"));
  core.OnEvent(Event(2, "critical", "robot_lost"));
  core.OnEvent(Event(2, "critical", "robot_lost"));  // a replayed history: kept once
  core.OnEvent(Event(1, "warning", "command_refused", 1));  // another shard's seq 1
  const json all = json::parse(core.HandleHttp(Get("/api/events")).body);
  ASSERT_EQ(all["events"].size(), 3U);
  EXPECT_EQ(all["events"][0]["kind"], "command_refused");
  EXPECT_EQ(all["events"][0]["id"], 3);
  EXPECT_EQ(all["last_id"], 3);
  const json severe = json::parse(core.HandleHttp(Get("/api/events", "severity=warning")).body);
  EXPECT_EQ(severe["events"].size(), 2U);
  const json lost = json::parse(core.HandleHttp(Get("/api/events", "kind=robot_lost")).body);
  EXPECT_EQ(lost["events"].size(), 1U);
  const json after = json::parse(core.HandleHttp(Get("/api/events", "after=2")).body);
  ASSERT_EQ(after["events"].size(), 1U);
  EXPECT_EQ(after["events"][0]["id"], 3);
  for (const char* bad : {"after=-1", "limit=0", "limit=x", "severity=loud", "kind=Robot%20Lost"}) {
    const HttpResponse r = core.HandleHttp(Get("/api/events", bad));
    EXPECT_EQ(r.status, 400) << bad;
    EXPECT_NE(json::parse(r.body)["error"].get<std::string>().find("expected"), std::string::npos) << bad;
  }
  const std::string metrics = core.MetricsText();
  EXPECT_NE(metrics.find("swarmtwin_events_total{severity=\"critical\"} 1"), std::string::npos) << metrics;
}

TEST(GatewayCore, ListsAlarmsAndCountsTheActiveOnesForPrometheus) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  core.OnAlarms(0, json::array({{{"alarm_id", 3}, {"kind", "robot_lost"}, {"severity", "critical"}, {"active", true},
                                 {"acknowledged", false}}}),
                0);
  const json listed = json::parse(core.HandleHttp(Get("/api/alarms")).body);
  ASSERT_EQ(listed["alarms"].size(), 1U);
  EXPECT_EQ(listed["alarms"][0]["shard"], 0);
  EXPECT_EQ(listed["unacknowledged"], 1);
  EXPECT_NE(core.MetricsText().find("swarmtwin_alarm_active{kind=\"robot_lost\",severity=\"critical\"} 1"),
            std::string::npos);
  core.OnAlarms(0, json::array(), 0);  // cleared and acknowledged: the series stays, at 0
  EXPECT_NE(core.MetricsText().find("swarmtwin_alarm_active{kind=\"robot_lost\",severity=\"critical\"} 0"),
            std::string::npos);
}

TEST(GatewayCore, ServesEachCommandsLatestProgressNewestFirst) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  core.OnCommandProgress({{"command_id", "5"}, {"shard", 0}, {"outcome", "pending"}});
  core.OnCommandProgress({{"command_id", "6"}, {"shard", 0}, {"outcome", "pending"}});
  core.OnCommandProgress({{"command_id", "5"}, {"shard", 0}, {"outcome", "complete"}});
  const json body = json::parse(core.HandleHttp(Get("/api/commands")).body);
  ASSERT_TRUE(body.is_object()) << body;
  ASSERT_EQ(body["commands"].size(), 2U) << body;
  EXPECT_EQ(body["commands"][0]["command_id"], "6");
  EXPECT_EQ(body["commands"][1]["outcome"], "complete");
}

TEST(GatewayCore, AlarmActionsNeedPostAndTheOperatorTokenAndNameBadRequests) {
  FixedTwin twin;
  GatewayCore core(Options(), twin);
  EXPECT_EQ(core.HandleHttp(Get("/api/alarms/3/ack")).status, 405);
  HttpRequest post{.method = "POST", .path = "/api/alarms/3/ack", .headers = {{"host", "127.0.0.1:8080"}}};
  EXPECT_EQ(core.HandleHttp(post).status, 401);
  post.headers["authorization"] = "Bearer wrong";
  EXPECT_EQ(core.HandleHttp(post).status, 403);
  EXPECT_TRUE(twin.alarm_actions.empty());
  post.headers["authorization"] = "Bearer " + Options().operator_token;
  post.body = R"({"user": "alice"})";
  const HttpResponse ok = core.HandleHttp(post);
  EXPECT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(twin.alarm_actions, std::vector<std::string>{"ack 3 by alice"});
  post.body = R"({"user": 7})";
  EXPECT_EQ(core.HandleHttp(post).status, 400);
  post.body.clear();
  post.path = "/api/alarms/99/ack";
  const HttpResponse missing = core.HandleHttp(post);
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(json::parse(missing.body)["error"], "alarm 99 is not listed; listed alarms: 3");
  post.path = "/api/alarms/3/silence";
  EXPECT_EQ(core.HandleHttp(post).status, 404);
  post.path = "/api/alarms/x/ack";
  EXPECT_EQ(core.HandleHttp(post).status, 404);
  EXPECT_EQ(twin.alarm_actions.size(), 1U);
}

}  // namespace
}  // namespace swarmtwin::gateway
