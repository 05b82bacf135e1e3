// The one reader of the simulator's result file: it reads what result_json.hpp writes, ignores
// extra keys, and names the JSON path (and the file) of what it cannot read.
#include "services/sim/result_json.hpp"
#include "services/sim/sim_result.hpp"

#include "services/common/error.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace swarmtwin {
namespace {

using nlohmann::json;

TEST(SimResult, ReadsWhatTheSimulatorWrites) {
  MissionResult written{.seed = 7, .ticks = 1200, .end_time_s = 3600.5, .time_to_threshold_s = 3000.25,
                        .final_covered_fraction = 0.8125};
  written.sources.push_back({.truth_uv_S = Uv(2.0, 3.0), .found = true, .found_uv_S = Uv(2.1, 2.9),
                             .error_m = 0.125, .time_found_s = 40.0, .declared_by = RobotId(2),
                             .niche_members = {RobotId(2), RobotId(3)}});
  written.sources.push_back({.truth_uv_S = Uv(1.0, 1.0)});
  RobotOutcome robot{.robot_id = RobotId(2)};
  robot.seconds_in_state[1] = 12.5;
  robot.track = {{.time_s = 0.0, .uv_S = Uv(0.5, 0.5), .state = ControlState::kRandomWalk},
                 {.time_s = 3.0, .uv_S = Uv(0.55, 0.5), .state = ControlState::kPso}};
  written.robots.push_back(robot);
  written.coverage = {{0.0, 0.0}, {30.0, 0.01}};

  const SimResult read = ParseSimResult(json::parse(sim::ToJson(written).dump(1)));
  EXPECT_EQ(read.seed, 7u);
  EXPECT_EQ(read.ticks, 1200);
  EXPECT_EQ(read.end_time_s, 3600.5);
  EXPECT_EQ(read.time_to_threshold_s, 3000.25);
  EXPECT_EQ(read.final_covered_fraction, 0.8125);
  ASSERT_EQ(read.sources.size(), 2u);
  EXPECT_EQ(read.sources[0].truth_uv_S, Uv(2.0, 3.0));
  EXPECT_EQ(read.sources[0].found_uv_S, Uv(2.1, 2.9));
  EXPECT_EQ(read.sources[0].error_m, 0.125);
  EXPECT_EQ(read.sources[0].time_found_s, 40.0);
  EXPECT_FALSE(read.sources[1].found);
  EXPECT_FALSE(read.sources[1].found_uv_S.has_value());
  ASSERT_EQ(read.robots.size(), 1u);
  EXPECT_EQ(read.robots[0].robot_id, 2u);
  EXPECT_EQ(read.robots[0].seconds_in_state, robot.seconds_in_state);
  ASSERT_EQ(read.robots[0].track.size(), 2u);
  EXPECT_EQ(read.robots[0].track[1].uv_S, Uv(0.55, 0.5));
  EXPECT_EQ(read.robots[0].track[1].state, ControlState::kPso);
  ASSERT_EQ(read.coverage.size(), 2u);
  EXPECT_EQ(read.coverage[1], std::make_pair(30.0, 0.01));
}

TEST(SimResult, ParsesTheSimulatorsResultAndIgnoresExtraKeys) {
  const json doc = json::parse(R"({"seed": 3, "ticks": 100, "end_time_s": 300.0, "time_to_threshold_s": 250.5,
    "final_covered_fraction": 0.81,
    "sources": [{"truth_uv": [2, 3], "found": true, "found_uv": [2.1, 3.0], "error_m": 0.1, "time_found_s": 40},
                {"truth_uv": [1, 1], "found": false, "found_uv": [0, 0], "error_m": 0, "time_found_s": 0}],
    "robots": [{"robot_id": 1, "seconds_per_state": {"RW": 200, "PSO": 100},
                "track": [[0, 1, 1, "RW"], [3, 1.05, 1, 1]]}],
    "coverage": [[0, 0], [300, 0.81]], "extra": "ignored"})");
  const SimResult r = ParseSimResult(doc);
  EXPECT_EQ(r.seed, 3u);
  EXPECT_EQ(r.ticks, 100);
  EXPECT_EQ(r.time_to_threshold_s, 250.5);
  ASSERT_EQ(r.sources.size(), 2u);
  EXPECT_TRUE(r.sources[0].found);
  EXPECT_EQ(*r.sources[0].found_uv_S, Uv(2.1, 3.0));
  EXPECT_FALSE(r.sources[1].found_uv_S.has_value());
  ASSERT_EQ(r.robots.size(), 1u);
  EXPECT_EQ(r.robots[0].seconds_in_state[0], 200.0);
  EXPECT_EQ(r.robots[0].seconds_in_state[2], 0.0);
  ASSERT_EQ(r.robots[0].track.size(), 2u);
  EXPECT_EQ(r.robots[0].track[1].state, ControlState::kPso);
  EXPECT_EQ(r.coverage.size(), 2u);
}

TEST(SimResult, RejectsAMissingKeyAndAnUnknownStateNamingThePath) {
  try {
    ParseSimResult(json::parse(R"({"seed": 3})"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/ticks: expected a value (required key), got nothing");
  }
  try {
    ParseSimResult(json::parse(R"({"seed": 3, "ticks": 1, "end_time_s": 1, "final_covered_fraction": 0,
      "sources": [], "robots": [{"robot_id": 1, "seconds_per_state": {}, "track": [[0, 1, 1, "FLY"]]}]})"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "/robots/0/track/0/3: expected a control state (0..6 or RW, PSO, DW, CA, NICHE, PAUSED, DONE), got \"FLY\"");
  }
}

TEST(SimResult, AFileThatIsMissingOrNotJsonIsNamedInTheError) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("swarmtwin_sim_result_" + std::to_string(::getpid()) + ".json"))
          .string();
  std::remove(path.c_str());
  try {
    LoadSimResultFile(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_EQ(std::string(e.what()), path + ": cannot read the simulator result file");
  }
  std::ofstream(path) << "{\"seed\": ";
  try {
    LoadSimResultFile(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_EQ(std::string(e.what()).rfind(path + ": not JSON: ", 0), 0u) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace swarmtwin
