// The Fast DDS twin ingests a Cyclone DDS robot like one of its own: swarmtwin-cyclone robot feeds
// a running swarmtwin-twin; the status that a Cyclone client and the Fast DDS CLI read back agree,
// and the coverage equals that of a second twin fed the very same samples by a Fast DDS writer of
// the project's runtime (swarmtwin::dds).

#include "services/dds/endpoint.hpp"
#include "services/dds/participant.hpp"
#include "tests/interop/fastdds_json.hpp"
#include "tests/interop/interop_paths.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#ifndef SWARMTWIN_TWIN_EXECUTABLE
#error "SWARMTWIN_TWIN_EXECUTABLE must name swarmtwin-twin"
#endif
#ifndef SWARMTWIN_CLI_EXECUTABLE
#error "SWARMTWIN_CLI_EXECUTABLE must name the swarmtwin CLI"
#endif

namespace swarmtwin::interop {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr std::uint32_t kMissionId = 7;
constexpr std::uint32_t kRobotId = 42;  // not one of the scenario's robots: a foreign one
constexpr std::uint32_t kSampleCount = 60;
constexpr double kRadiusM = 4.0;  // scenario-1's cylinder
constexpr auto kStepTimeout = 90s;
constexpr char kChildTimeout[] = "60";

std::string Scenario() { return std::string(SWARMTWIN_SOURCE_DIR) + "/config/scenarios/scenario-1.json"; }

void RequireExecutable(const std::string& path) {
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is not built; build its target first";
}

// Runs a client to completion and parses its whole stdout as one JSON document.
json RunJsonClient(std::vector<std::string> argv) {
  ChildProcess client(std::move(argv), kReadStdout);
  const auto deadline = Clock::now() + kStepTimeout;
  std::string text;
  for (const auto& line : client.ReadAllLines(deadline)) text += line + "\n";
  const auto code = client.WaitExit(deadline);
  EXPECT_EQ(code, 0) << client.command_line() << " failed (its message is in the log above)";
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    ADD_FAILURE() << client.command_line() << " printed no JSON document (" << e.what()
                  << "): " << text.substr(0, 500);
    return json::object();
  }
}

// The twin's MissionStatus on its status topic once it has accepted `samples` samples.
msg::MissionStatus WaitForAcceptedSamples(dds::Participant& participant, std::uint64_t samples) {
  dds::Reader<msg::MissionStatus> reader(participant);
  const auto deadline = Clock::now() + kStepTimeout;
  msg::MissionStatus last;
  while (Clock::now() < deadline) {
    for (const auto& status : reader.Take()) {
      if (status.mission_id() == kMissionId) last = status;
    }
    if (last.samples_accepted() + last.samples_rejected() + last.samples_duplicate() >= samples) {
      return last;
    }
    reader.WaitForData(200ms);
  }
  ADD_FAILURE() << "the twin did not account for " << samples << " samples within the timeout; last "
                << "status: " << ToJson(last).dump();
  return last;
}

// What swarmtwin-cyclone robot wrote: JSON lines {"topic": ..., "sample": ...}.
struct RobotRun {
  std::vector<msg::VibrationSampleBatch> batches;
  std::vector<msg::RobotState> states;
};

msg::Vec3 Vec3From(const json& j) {
  msg::Vec3 v;
  v.x(j.at("x").get<double>());
  v.y(j.at("y").get<double>());
  v.z(j.at("z").get<double>());
  return v;
}

msg::SurfacePoint PointFrom(const json& j) {
  msg::SurfacePoint p;
  p.u_m(j.at("u_m").get<double>());
  p.v_m(j.at("v_m").get<double>());
  return p;
}

RobotRun RunCycloneRobot() {
  ChildProcess robot({CycloneClient(), "robot", "--id", std::to_string(kRobotId), "--mission",
                      std::to_string(kMissionId), "--samples", std::to_string(kSampleCount),
                      "--uv", "0.5,0.5", "3.5,0.5", "3.5,3.5", "--radius", "4", "--timeout",
                      kChildTimeout},
                     kReadStdout);
  const auto deadline = Clock::now() + kStepTimeout;
  RobotRun run;
  for (const auto& line : robot.ReadAllLines(deadline)) {
    const json j = ParseLine(line, robot.command_line());
    const json& s = j.at("sample");
    if (j.at("topic") == "swarmtwin/robot/samples") {
      msg::VibrationSampleBatch batch;
      batch.robot_id(s.at("robot_id").get<std::uint32_t>());
      batch.mission_id(s.at("mission_id").get<std::uint32_t>());
      batch.batch_seq(s.at("batch_seq").get<std::uint64_t>());
      for (const json& v : s.at("samples")) {
        msg::VibrationSample sample;
        sample.seq(v.at("seq").get<std::uint64_t>());
        sample.mission_time_s(v.at("mission_time_s").get<double>());
        sample.p_W(Vec3From(v.at("p_W")));
        sample.uv(PointFrom(v.at("uv")));
        sample.amplitude_mps2(v.at("amplitude_mps2").get<double>());
        batch.samples().push_back(sample);
      }
      run.batches.push_back(batch);
    } else {
      msg::RobotState state;
      state.robot_id(s.at("robot_id").get<std::uint32_t>());
      state.mission_id(s.at("mission_id").get<std::uint32_t>());
      state.seq(s.at("seq").get<std::uint64_t>());
      state.mission_time_s(s.at("mission_time_s").get<double>());
      state.p_W(Vec3From(s.at("p_W")));
      state.uv(PointFrom(s.at("uv")));
      state.heading_rad(s.at("heading_rad").get<double>());
      state.state(static_cast<msg::ControlState>(s.at("state").get<int>()));
      state.niche_partner(s.at("niche_partner").get<std::int32_t>());
      for (std::size_t i = 0; i < msg::CONTROL_STATE_COUNT; ++i) {
        state.seconds_in_state()[i] = s.at("seconds_in_state").at(i).get<double>();
      }
      state.samples_sent(s.at("samples_sent").get<std::uint64_t>());
      run.states.push_back(state);
    }
  }
  EXPECT_EQ(robot.WaitExit(deadline), 0)
      << robot.command_line() << " failed (its message is in the log above)";
  return run;
}

std::size_t SampleCount(const RobotRun& run) {
  std::size_t n = 0;
  for (const auto& batch : run.batches) n += batch.samples().size();
  return n;
}

class Twin {
 public:
  Twin()
      : process_({SWARMTWIN_TWIN_EXECUTABLE, "--scenario", Scenario(), "--mission-id",
                  std::to_string(kMissionId)},
                 kReadStdout) {}
  ~Twin() {
    process_.Terminate();
    const auto code = process_.WaitExit(Clock::now() + 30s);
    EXPECT_EQ(code, 0) << process_.command_line() << " did not stop cleanly on SIGTERM";
  }

 private:
  ChildProcess process_;
};

// The members of a MissionStatus that stay put while no robot writes: what two clients that
// query one after the other must agree on (elapsed time and robot liveness may move between).
constexpr const char* kStableMembers[] = {
    "mission_id",         "coverage_fraction", "mean_certainty",    "covered_cells",
    "total_cells",        "coverage_threshold", "sources_confirmed", "samples_accepted",
    "samples_duplicate",  "samples_rejected",  "sample_gaps"};

TEST(TwinIngestTest, CycloneRobotSamplesCoverTheMapExactlyLikeTheSameSamplesFromFastDds) {
  RequireExecutable(SWARMTWIN_TWIN_EXECUTABLE);
  if (HasFatalFailure()) return;

  // Run 1: a Cyclone DDS robot.
  RobotRun run;
  json cyclone_view;
  {
    dds::Participant participant;
    Twin twin;
    run = RunCycloneRobot();
    ASSERT_EQ(SampleCount(run), kSampleCount);
    for (const auto& batch : run.batches) {
      for (const auto& s : batch.samples()) {
        // The robot's positions are the cylinder embedding of its surface coordinates.
        EXPECT_NEAR(s.p_W().x(), kRadiusM * std::cos(s.uv().u_m() / kRadiusM), 1e-12);
        EXPECT_NEAR(s.p_W().y(), kRadiusM * std::sin(s.uv().u_m() / kRadiusM), 1e-12);
        EXPECT_EQ(s.p_W().z(), s.uv().v_m());
      }
    }
    const msg::MissionStatus status = WaitForAcceptedSamples(participant, kSampleCount);
    EXPECT_EQ(status.samples_accepted(), kSampleCount) << ToJson(status).dump();
    EXPECT_EQ(status.samples_rejected(), 0u);
    EXPECT_EQ(status.sample_gaps(), 0u);
    EXPECT_GT(status.covered_cells(), 0u);
    cyclone_view = RunJsonClient({CycloneClient(), "status", "--json", "--timeout", kChildTimeout});
    for (const char* member : kStableMembers) {
      EXPECT_EQ(cyclone_view.value(member, json()), ToJson(status).at(member))
          << "swarmtwin-cyclone status and the twin's status topic disagree on " << member;
    }
  }

  // Run 2: a fresh twin, the same samples from a Fast DDS writer.
  {
    dds::Participant participant;
    Twin twin;
    dds::Writer<msg::VibrationSampleBatch> samples(participant);
    dds::Writer<msg::RobotState> states(participant);
    ASSERT_TRUE(samples.WaitForMatch(1, kStepTimeout));
    ASSERT_TRUE(states.WaitForMatch(1, kStepTimeout));
    for (std::size_t i = 0; i < run.batches.size(); ++i) {
      samples.Write(run.batches[i]);
      if (i < run.states.size()) states.Write(run.states[i]);
    }
    ASSERT_TRUE(samples.WaitForAcknowledgments(kStepTimeout));
    const msg::MissionStatus status = WaitForAcceptedSamples(participant, kSampleCount);
    const json fastdds_view = ToJson(status);
    EXPECT_EQ(status.samples_accepted(), kSampleCount);
    EXPECT_EQ(fastdds_view.at("covered_cells"), cyclone_view.at("covered_cells"));
    EXPECT_EQ(fastdds_view.at("total_cells"), cyclone_view.at("total_cells"));
    EXPECT_DOUBLE_EQ(status.coverage_fraction(), cyclone_view.at("coverage_fraction").get<double>());
    EXPECT_DOUBLE_EQ(status.mean_certainty(), cyclone_view.at("mean_certainty").get<double>());
  }
}

TEST(TwinIngestTest, CycloneClientAndFastDdsCliReportTheSameStatus) {
  RequireExecutable(SWARMTWIN_TWIN_EXECUTABLE);
  RequireExecutable(SWARMTWIN_CLI_EXECUTABLE);
  if (HasFatalFailure()) return;

  dds::Participant participant;
  Twin twin;
  const RobotRun run = RunCycloneRobot();
  ASSERT_EQ(SampleCount(run), kSampleCount);
  WaitForAcceptedSamples(participant, kSampleCount);

  const json cyclone_view =
      RunJsonClient({CycloneClient(), "status", "--json", "--timeout", kChildTimeout});
  const json cli_view = RunJsonClient({SWARMTWIN_CLI_EXECUTABLE, "status", "--json"});
  EXPECT_EQ(cyclone_view.value("samples_accepted", json()), kSampleCount);
  for (const char* member : kStableMembers) {
    ASSERT_TRUE(cli_view.contains(member)) << "swarmtwin status --json lacks " << member << ": "
                                           << cli_view.dump();
    EXPECT_EQ(cyclone_view.value(member, json()), cli_view.at(member))
        << "swarmtwin-cyclone status and swarmtwin status disagree on " << member;
  }
  // The phase: an integer (the wire value) from swarmtwin-cyclone, its name from the CLI.
  constexpr const char* kPhases[] = {"PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"};
  const int phase = cyclone_view.value("phase", -1);
  ASSERT_GE(phase, 0);
  ASSERT_LT(phase, 5);
  EXPECT_EQ(cli_view.value("phase", json()), kPhases[phase]);
}

TEST(TwinIngestTest, AWriterOfferingOnlyXcdr2NeverMatchesAndTheTwinCountsIt) {
  RequireExecutable(SWARMTWIN_TWIN_EXECUTABLE);
  if (HasFatalFailure()) return;
  dds::Participant participant;
  Twin twin;
  ChildProcess robot({CycloneClient(), "robot", "--id", std::to_string(kRobotId), "--mission",
                      std::to_string(kMissionId), "--samples", "4", "--xcdr2", "--quiet", "--timeout", "5"},
                     kReadStdout);
  EXPECT_EQ(robot.WaitExit(Clock::now() + kStepTimeout), 3)
      << robot.command_line() << ": a writer offering only XCDR2 must not match the twin";
  // Both writers (samples, state) are counted, and nothing they could have sent is.
  dds::Reader<msg::MissionStatus> reader(participant);
  const auto deadline = Clock::now() + kStepTimeout;
  msg::MissionStatus last;
  while (Clock::now() < deadline && last.dds_incompatible_writers() < 2) {
    for (const auto& status : reader.Take()) {
      if (status.mission_id() == kMissionId) last = status;
    }
    reader.WaitForData(200ms);
  }
  EXPECT_EQ(last.dds_incompatible_writers(), 2u) << ToJson(last).dump();
  EXPECT_EQ(last.samples_accepted(), 0u);
}

}  // namespace
}  // namespace swarmtwin::interop
