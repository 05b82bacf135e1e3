// Whole missions over real DDS: the twin and the simulated swarm as separate processes. For several
// seeds, Scenario I and Scenario II reach the coverage threshold and find all three sources within
// a bounded mission time, and the twin agrees. A mission over DDS is the same mission as in process
// for the same seed. A source that only a robot's fit of the swarm's readings found (a fitted
// declaration) is confirmed by the twin too.
#include "services/experiments/scenario_generator.hpp"
#include "services/sim/scenario.hpp"
#include "services/sim/mission.hpp"
#include "services/sim/result_json.hpp"
#include "services/sim/sim_result.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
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

  const swarmtwin::SimResult result = swarmtwin::LoadSimResultFile(dir + "/result.json");
  ASSERT_TRUE(result.time_to_threshold_s.has_value()) << sim.Output();
  EXPECT_LE(*result.time_to_threshold_s, 14400.0);
  ASSERT_EQ(result.sources.size(), 3u);
  for (std::size_t k = 0; k < result.sources.size(); ++k) {
    EXPECT_TRUE(result.sources[k].found) << "source " << k;
    EXPECT_LE(result.sources[k].error_m.value_or(INFINITY), 0.5) << "source " << k;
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
  EXPECT_NEAR(status.time_complete_s(), *result.time_to_threshold_s, 3.0 + 1e-9);
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
}

TEST(DdsFittedSource, TheTwinConfirmsASourceThatOnlyARefinementFitFound) {
  // gen-1-51 under the sweep: source 2 has no peak of its own beside source 1; the robot that
  // declared source 1 declares it from its refinement's fit, naming the robots that sensed it.
  // (With sweep.declare_fitted false, source 2 is not found.)
  nlohmann::json document = swarmtwin::experiments::GenerateScenarioJson(1, 51);
  document.merge_patch({{"controller", {{"strategy", "sweep"}}}});
  const std::string dir = test::MakeTempDir("dds-fitted");
  const std::string scenario = dir + "/gen-1-51.json";
  std::ofstream(scenario) << document.dump(1);
  test::ChildProcess twin({kTwin, "--scenario", scenario, "--state-dir", dir + "/state"}, dir + "/twin.log");
  test::ChildProcess sim({kSim, "--scenario", scenario, "--seed", "1", "--result", dir + "/result.json",
                          "--wait-for-twin", "30"},
                         dir + "/sim.log");
  ASSERT_EQ(sim.WaitExit(180s), 0) << sim.Output();
  const swarmtwin::SimResult result = swarmtwin::LoadSimResultFile(dir + "/result.json");
  ASSERT_EQ(result.sources.size(), 2u);
  const swarmtwin::SimSource& fitted = result.sources[1];
  ASSERT_TRUE(fitted.found) << "source 2 of " << dir << "/result.json";
  EXPECT_LT(fitted.error_m.value_or(INFINITY), 0.05) << "source 2 of " << dir << "/result.json";

  sdds::Participant participant;
  sdds::QueryClient client(participant);
  ASSERT_TRUE(test::WaitUntil([&] { return test::QueryStatus(client).sources_confirmed() >= 2; }, 30s))
      << twin.Output();
  std::vector<msg::ConfirmedSource> sources;
  for (const auto& r : test::Ask(client, msg::QUERY_KIND_SOURCES)) {
    sources.insert(sources.end(), r.sources().begin(), r.sources().end());
  }
  const double u = fitted.truth_uv_S.x();
  const double v = fitted.truth_uv_S.y();
  const auto near = std::find_if(sources.begin(), sources.end(), [&](const msg::ConfirmedSource& s) {
    return std::hypot(s.uv().u_m() - u, s.uv().v_m() - v) < 0.05;
  });
  ASSERT_NE(near, sources.end()) << "no confirmed source within 0.05 m of source 2";
  EXPECT_GE(near->confirmed_by().size(), 2u) << "the robots that sensed it";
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
