// The twin and the simulated swarm as real processes over real Fast DDS: the twin's map equals
// the robots' replica cell by cell, a twin started late catches up from the robots' history, and
// a twin killed with SIGKILL and restarted from its checkpoints ends with the same map.
#include "services/sim/scenario.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
const std::string& kSim = test::kSimExecutable;
const std::string kScenario = test::ScenarioPath("scenario-1-short");

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TwinSimTest : public test::TwinFixture {
 protected:
  TwinSimTest() : TwinFixture("twin-sim", kScenario) {}

  std::unique_ptr<test::ChildProcess> StartTwin(const std::string& log, bool restore = true) {
    std::vector<std::string> flags{"--state-dir", dir_ + "/state", "--checkpoint-period", "0.2"};
    if (!restore) flags.push_back("--no-restore");
    return TwinFixture::StartTwin(flags, log);
  }

  std::unique_ptr<test::ChildProcess> StartSim(std::vector<std::string> extra) {
    std::vector<std::string> argv{kSim, "--scenario", kScenario, "--replica-out", replica_path(),
                                  "--result", dir_ + "/result.json"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<test::ChildProcess>(argv, dir_ + "/sim.log");
  }

  std::string replica_path() const { return dir_ + "/replica.ot"; }

  std::set<std::string> Checkpoints() const {
    std::set<std::string> names;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir_ + "/state", ec)) {
      if (entry.path().extension() == ".ckpt") names.insert(entry.path().filename());
    }
    return names;
  }

  swarmtwin::CoverageMap Replica() const {
    return test::MapFromOt(*surface_, scenario_.config.coverage, ReadFile(replica_path()));
  }

  // Waits until the twin's covered cell count equals the replica's; returns the twin's map.
  swarmtwin::CoverageMap WaitForTwinToMatch(const swarmtwin::CoverageMap& replica) {
    sdds::QueryClient client(participant_);
    msg::MissionStatus status;
    EXPECT_TRUE(test::WaitUntil(
        [&] {
          try {
            status = test::QueryStatus(client, 2s);
          } catch (const swarmtwin::Error&) {
            return false;
          }
          return status.covered_cells() == replica.covered_cells();
        },
        60s))
        << "twin covered " << status.covered_cells() << " cells, replica " << replica.covered_cells();
    return test::MapFromOt(*surface_, scenario_.config.coverage, test::ExportMap(client));
  }

  sdds::Participant participant_;
};
}  // namespace

TEST_F(TwinSimTest, TwinMapEqualsTheRobotsReplicaCellByCell) {
  auto twin = StartTwin("twin.log", /*restore=*/false);
  auto sim = StartSim({"--wait-for-twin", "30"});
  ASSERT_EQ(sim->WaitExit(120s), 0) << sim->Output();
  const auto replica = Replica();
  const auto twin_map = WaitForTwinToMatch(replica);
  EXPECT_EQ(test::DifferingCells(twin_map, replica, 1e-6), 0u);
  EXPECT_GE(replica.covered_fraction(), 0.8);

  sdds::QueryClient client(participant_);
  const auto status = test::QueryStatus(client);
  EXPECT_EQ(status.phase(), msg::MISSION_PHASE_COMPLETE);
  EXPECT_GE(status.sources_confirmed(), 1u);
  EXPECT_EQ(status.samples_rejected(), 0u);

  // The exported map is a real OctoMap file: OctoMap's own tools read it.
  const std::string ot = dir_ + "/twin.ot";
  std::ofstream(ot, std::ios::binary) << test::ExportMap(client);
  const auto [code, output] = test::RunCommand({"/usr/bin/convert_octree", ot, dir_ + "/copy.ot"}, 30s);
  EXPECT_EQ(code, 0) << output;
  EXPECT_EQ(test::DifferingCells(
                test::MapFromOt(*surface_, scenario_.config.coverage, ReadFile(dir_ + "/copy.ot")),
                replica, 1e-6),
            0u);
  twin->Signal(SIGTERM);
  EXPECT_EQ(twin->WaitExit(20s), 0) << twin->Output();
}

TEST_F(TwinSimTest, TwinStartedAfterTheMissionCatchesUpFromTheRobotsHistory) {
  auto sim = StartSim({"--linger", "60"});
  ASSERT_TRUE(test::WaitUntil([&] { return sim->Output().find("finished at") != std::string::npos; }, 120s))
      << sim->Output();
  ASSERT_TRUE(test::WaitUntil([&] { return !ReadFile(replica_path()).empty(); }, 10s));
  auto twin = StartTwin("twin.log", /*restore=*/false);
  const auto replica = Replica();
  const auto twin_map = WaitForTwinToMatch(replica);
  EXPECT_EQ(test::DifferingCells(twin_map, replica, 1e-6), 0u);
  sim->Signal(SIGTERM);
  EXPECT_EQ(sim->WaitExit(20s), 0);
}

TEST_F(TwinSimTest, TwinKilledMidMissionAndRestartedEndsWithTheSameMap) {
  auto twin = StartTwin("twin-1.log", /*restore=*/false);
  // Slow enough to kill the twin in the middle of the mission.
  auto sim = StartSim({"--wait-for-twin", "30", "--real-time-factor", "300", "--linger", "60"});
  sdds::QueryClient client(participant_);
  ASSERT_TRUE(test::WaitUntil(
      [&] {
        try {
          return test::QueryStatus(client, 1s).coverage_fraction() > 0.3;
        } catch (const swarmtwin::Error&) {
          return false;
        }
      },
      120s));
  // Let a checkpoint with that coverage land, then kill without warning.
  const auto checkpoints_now = Checkpoints();
  ASSERT_TRUE(test::WaitUntil([&] { return Checkpoints() != checkpoints_now; }, 10s));
  twin->Signal(SIGKILL);
  ASSERT_EQ(twin->WaitExit(10s), 128 + SIGKILL);

  auto restarted = StartTwin("twin-2.log");
  ASSERT_TRUE(test::WaitUntil([&] { return sim->Output().find("finished at") != std::string::npos; }, 180s))
      << sim->Output();
  ASSERT_TRUE(test::WaitUntil([&] { return !ReadFile(replica_path()).empty(); }, 10s));
  const auto replica = Replica();
  const auto twin_map = WaitForTwinToMatch(replica);
  EXPECT_EQ(test::DifferingCells(twin_map, replica, 1e-6), 0u);
  EXPECT_NE(restarted->Output().find("resumed from"), std::string::npos) << restarted->Output();
  sim->Signal(SIGTERM);
  restarted->Signal(SIGTERM);
  EXPECT_EQ(restarted->WaitExit(20s), 0);
}

TEST_F(TwinSimTest, RobotsInSeparateProcessesCompleteTheMissionTogether) {
  auto twin = StartTwin("twin.log", /*restore=*/false);
  std::vector<std::unique_ptr<test::ChildProcess>> robots;
  for (const auto& ids : std::vector<std::vector<std::string>>{{"1", "2"}, {"3"}, {"4"}}) {
    std::vector<std::string> argv{kSim, "--scenario", kScenario, "--wait-for-twin", "30",
                                  "--real-time-factor", "400", "--linger", "5"};
    for (const auto& id : ids) argv.insert(argv.end(), {"--robot-id", id});
    robots.push_back(std::make_unique<test::ChildProcess>(argv, dir_ + "/sim-" + ids.front() + ".log"));
  }
  for (auto& robot : robots) EXPECT_EQ(robot->WaitExit(180s), 0) << robot->Output();
  sdds::QueryClient client(participant_);
  const auto status = test::QueryStatus(client);
  EXPECT_EQ(status.phase(), msg::MISSION_PHASE_COMPLETE);
  EXPECT_GE(status.coverage_fraction(), 0.8);
  EXPECT_EQ(status.robots_alive() + status.robots_lost(), 4u);
  // Every process saw the others' samples: each stopped at the threshold, not at the time limit.
  for (auto& robot : robots) EXPECT_NE(robot->Output().find("coverage 8"), std::string::npos) << robot->Output();
}
