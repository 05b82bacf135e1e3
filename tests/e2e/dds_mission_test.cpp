// Whole missions over real DDS: the twin and the simulated swarm as separate processes. For several
// seeds, Scenario I and Scenario II reach the coverage threshold and find all three sources within
// a bounded mission time, and the twin agrees. A mission over DDS is the same mission as in process
// for the same seed.
#include "services/sim/scenario.hpp"
#include "services/sim/mission.hpp"
#include "services/sim/result_json.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <fstream>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
const std::string& kTwin = test::kTwinExecutable;
const std::string& kSim = test::kSimExecutable;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

struct Case {
  std::string scenario;
  std::uint64_t seed;
};

class DdsMission : public ::testing::TestWithParam<Case> {};

TEST_P(DdsMission, ReachesTheThresholdAndFindsEverySourceAndTheTwinAgrees) {
  const Case c = GetParam();
  const std::string scenario = test::ScenarioPath(c.scenario);
  const std::string dir = test::MakeTempDir("dds-mission");
  test::ChildProcess twin({kTwin, "--scenario", scenario, "--state-dir", dir + "/state"}, dir + "/twin.log");
  test::ChildProcess sim({kSim, "--scenario", scenario, "--seed", std::to_string(c.seed), "--result",
                          dir + "/result.json", "--wait-for-twin", "30"},
                         dir + "/sim.log");
  ASSERT_EQ(sim.WaitExit(180s), 0) << sim.Output();

  const nlohmann::json result = ReadJson(dir + "/result.json");
  ASSERT_FALSE(result["time_to_threshold_s"].is_null()) << sim.Output();
  EXPECT_LE(result["time_to_threshold_s"].get<double>(), 14400.0);
  ASSERT_EQ(result["sources"].size(), 3u);
  for (const auto& source : result["sources"]) {
    EXPECT_TRUE(source["found"].get<bool>()) << source.dump();
    EXPECT_LE(source["error_m"].get<double>(), 0.5) << source.dump();
  }

  sdds::Participant participant;
  sdds::QueryClient client(participant);
  msg::MissionStatus status;
  ASSERT_TRUE(test::WaitUntil(
      [&] {
        status = test::QueryStatus(client);
        return status.phase() == msg::MISSION_PHASE_COMPLETE && status.sources_confirmed() >= 3;
      },
      30s))
      << "phase " << status.phase() << ", " << status.sources_confirmed() << " sources";
  EXPECT_EQ(status.samples_rejected(), 0u);
  EXPECT_NEAR(status.time_complete_s(), result["time_to_threshold_s"].get<double>(), 3.0 + 1e-9);
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
}

INSTANTIATE_TEST_SUITE_P(Paper, DdsMission,
                         ::testing::Values(Case{"scenario-1", 1}, Case{"scenario-1", 2},
                                           Case{"scenario-1", 3}, Case{"scenario-2", 1},
                                           Case{"scenario-2", 2}, Case{"scenario-2", 3}),
                         [](const auto& param_info) {
                           return "Scenario" + std::string(param_info.param.scenario == "scenario-1" ? "I" : "II") +
                                  "Seed" + std::to_string(param_info.param.seed);
                         });

TEST(DdsMissionDeterminism, SameSeedGivesTheSameMissionOverDdsAndInProcess) {
  const std::string scenario = test::ScenarioPath("scenario-2");
  const std::string dir = test::MakeTempDir("determinism");
  for (const char* run : {"a", "b"}) {
    const auto [code, output] = test::RunCommand(
        {kSim, "--scenario", scenario, "--seed", "7", "--result", dir + "/" + run + ".json"}, 180s);
    ASSERT_EQ(code, 0) << output;
  }
  const nlohmann::json a = ReadJson(dir + "/a.json");
  EXPECT_EQ(a, ReadJson(dir + "/b.json"));

  const swarmtwin::Scenario loaded = swarmtwin::LoadScenarioFile(scenario);
  const auto surface = swarmtwin::BuildSurface(loaded.site);
  const auto field = swarmtwin::BuildField(loaded, *surface);
  swarmtwin::MissionConfig config = loaded.config;
  config.mission.seed = 7;
  swarmtwin::Mission mission(*surface, *field, config);
  const nlohmann::json in_process = swarmtwin::sim::ToJson(mission.Run());
  EXPECT_EQ(in_process, a);
}
}  // namespace
