// A mission across three hosts of the multi-host test bed (tests/multihost/testbed.sh): the twin on
// host 0, the simulated swarm on host 1, the operator CLI on host 2, each in its own network
// namespace with its own /dev/shm, so that everything between them crosses the bed's UDP network.
// Once with simple discovery (unicast initial peers), once with the Discovery Server (server on
// host 0, backup on host 1; SWARMTWIN_DISCOVERY=ds for every program). The view the CLI gets from
// host 2 is the mission: the twin's exported map equals the robots' replica cell by cell, the
// mission is complete, every robot is listed, and the confirmed sources are the ones the swarm found.
#include "services/sim/scenario.hpp"
#include "tests/multihost/bed.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1-short");
using test::bed::Env;
using test::bed::kCli;
using test::bed::On;
using test::bed::ReadFile;

class MultiHostMission : public test::bed::BedTest {
 protected:
  void SetUp() override { SetUpMission(kScenario, "multihost-mission"); }
  void TearDown() override { ::unsetenv("SWARMTWIN_DISCOVERY"); }

  // A Discovery Server of the bed (`fastdds discovery` runs this same executable), working in its
  // own directory (a BACKUP server keeps its database there).
  std::unique_ptr<test::ChildProcess> StartServer(int host, const std::string& profile) {
    const std::string work = dir_ + "/server-" + std::to_string(host);
    std::filesystem::create_directories(work);
    const std::string xml = Env("MULTIHOST_DIR") + "/h" + std::to_string(host) + "/fastdds.xml";
    return std::make_unique<test::ChildProcess>(
        On(host, {"sh", "-c", "cd \"$0\" && exec fast-discovery-server -x \"$1\"", work, profile + "@" + xml}),
        work + ".log");
  }
  // Runs the mission, checks the view from host 2, and returns the twin, still running.
  std::unique_ptr<test::ChildProcess> RunMission() {
    auto twin = std::make_unique<test::ChildProcess>(
        On(0, {test::kTwinExecutable, "--scenario", kScenario, "--state-dir", dir_ + "/state", "--no-restore"}),
        dir_ + "/twin.log");
    auto sim = std::make_unique<test::ChildProcess>(
        On(1, {test::kSimExecutable, "--scenario", kScenario, "--wait-for-twin", "30", "--replica-out",
               dir_ + "/replica.ot", "--result", dir_ + "/result.json"}),
        dir_ + "/sim.log");
    EXPECT_EQ(sim->WaitExit(150s), 0) << sim->Output() << "\n--- twin:\n" << twin->Output();
    const auto replica = test::MapFromOt(*surface_, scenario_.config.coverage, ReadFile(dir_ + "/replica.ot"));
    EXPECT_GE(replica.covered_fraction(), 0.8);

    // The CLI on the third host sees the twin catch up with the robots' replica.
    const nlohmann::json status = WaitForStatusOf(replica);
    if (!status.is_object()) return twin;
    EXPECT_EQ(status.at("samples_rejected"), 0) << status.dump();

    // map export from host 2: a real .ot file, equal to the replica cell by cell.
    const std::string ot = dir_ + "/twin.ot";
    const auto [code, output] = test::RunCommand(On(2, {kCli, "map", "export", ot}), 30s);
    EXPECT_EQ(code, 0) << output;
    EXPECT_EQ(test::DifferingCells(test::MapFromOt(*surface_, scenario_.config.coverage, ReadFile(ot)), replica, 1e-6),
              0u);

    const nlohmann::json robots = CliJson({"robots"});
    EXPECT_TRUE(robots.is_array()) << last_cli_;
    EXPECT_EQ(robots.size(), static_cast<std::size_t>(scenario_.config.mission.robot_count)) << robots.dump();

    // The confirmed sources are the swarm's finds: as many, each at a position the swarm declared.
    EXPECT_GE(ExpectSourcesAreTheSwarmsFinds(dir_ + "/result.json"), 1u);
    return twin;
  }
  static void Stop(test::ChildProcess& twin) {
    twin.Signal(SIGTERM);
    EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
  }

};
}  // namespace

TEST_F(MultiHostMission, TwinSwarmAndCliOnThreeHostsWithSimpleDiscovery) {
  auto twin = RunMission();
  Stop(*twin);
}

TEST_F(MultiHostMission, TwinSwarmAndCliOnThreeHostsWithTheDiscoveryServer) {
  ::setenv("SWARMTWIN_DISCOVERY", "ds", 1);
  auto server = StartServer(0, "swarmtwin_ds_server");
  auto backup = StartServer(1, "swarmtwin_ds_backup");
  ASSERT_TRUE(test::WaitUntil([&] { return server->Output().find("Server is running") != std::string::npos; }, 20s))
      << server->Output();
  ASSERT_TRUE(test::WaitUntil([&] { return backup->Output().find("Server is running") != std::string::npos; }, 20s))
      << backup->Output();
  auto twin = RunMission();
  // With both servers gone a new client finds no twin, although the twin still runs: the programs
  // really discovered each other through the servers.
  server->Signal(SIGTERM);
  backup->Signal(SIGTERM);
  EXPECT_TRUE(server->WaitExit(10s).has_value());
  EXPECT_TRUE(backup->WaitExit(10s).has_value());
  const auto [code, output] = test::RunCommand(On(2, {kCli, "status", "--timeout", "3"}), 30s);
  EXPECT_EQ(code, 3) << output;
  Stop(*twin);
}
