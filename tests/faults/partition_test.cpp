// Partition and heal. nftables rules in this test's private network namespace drop every UDP
// datagram to or from one process's sockets (both directions, silently, in the input hook), then
// are deleted.
// 1. The whole simulated swarm (one lockstep process) cut off from the twin for a stretch of
//    mission time: the robots keep sampling (they deliver to themselves in process), and after the
//    heal the samples arrive from the writers' history; the twin's map equals the robots' replica
//    and the replica equals that of an uncut run of the same seed, cell by cell.
// 2. One robot process of a swarm of separate robot processes (swarmtwin-sim --robot-id) cut off
//    from everyone: it keeps sampling; after the heal its samples arrive from its writer's history,
//    and the twin holds every sample every robot reports having sent and the max-merge of all the
//    robots' replicas.
// 3. Past the history: a robot writing faster than its transient-local history (4096 batches per
//    robot) can hold for the partition's length. After the heal the twin counts the gap
//    (sample_gaps) and every sample it did not get is one the writer no longer had; nothing is
//    lost silently. At the paper's rate (one sample per 3 s gait cycle, one batch per robot and
//    tick) 4096 batches cover 4096 x 3 s = 3.4 h of mission time.
#include "services/sim/scenario.hpp"
#include "services/sim/sim_result.hpp"
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <sstream>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1-short");

double PartitionMissionS() {
  const char* env = std::getenv("SWARMTWIN_FAULTS_PARTITION_S");
  return env ? std::atof(env) : 30.0;
}

// Drops every UDP datagram from or to the ports of process `pid`.
void CutOff(pid_t pid) {
  const auto ports = test::UdpPortsOf(pid);
  ASSERT_FALSE(ports.empty()) << "process " << pid << " has no UDP socket";
  std::ostringstream set;
  for (std::size_t i = 0; i < ports.size(); ++i) set << (i ? ", " : "") << ports[i];
  test::Nft("table inet swarmtwin_partition {\n"
            "  chain input { type filter hook input priority 0; policy accept;\n"
            "    iif lo udp sport { " + set.str() + " } counter drop\n"
            "    iif lo udp dport { " + set.str() + " } counter drop\n"
            "  }\n"
            "}");
}

void Heal() { test::Nft("delete table inet swarmtwin_partition"); }

class PartitionTest : public test::TwinFixture {
 protected:
  PartitionTest() : TwinFixture("partition", kScenario) {}
  static void SetUpTestSuite() { setenv("SWARMTWIN_DDS_TEST_LOSS", "0", 1); }  // UDP only, no loss

  std::unique_ptr<test::ChildProcess> StartSim(const std::string& name, double real_time_factor) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kSimExecutable, "--scenario", kScenario, "--seed", "9", "--wait-for-twin",
                                 "30", "--real-time-factor", std::to_string(real_time_factor), "--linger", "120",
                                 "--result", dir_ + "/" + name + ".json", "--replica-out", dir_ + "/" + name + ".ot"},
        dir_ + "/" + name + ".log");
  }
};
}  // namespace

TEST_F(PartitionTest, SwarmCutOffFromTheTwinCatchesUpFromTheWritersHistoryAfterTheHeal) {
  // The uncut run of the seed.
  double end_s = 0.0;
  {
    const auto twin = StartTwin({"--lease", "600"}, "twin-ref.log");
    auto sim = StartSim("reference", 0.0);
    ASSERT_TRUE(test::WaitUntil([&] { return sim->Output().find("finished at") != std::string::npos; }, 120s));
    ASSERT_TRUE(test::WaitUntil([&] { return !test::ReadFileBytes(dir_ + "/reference.json").empty(); }, 10s));
    end_s = swarmtwin::LoadSimResultFile(dir_ + "/reference.json").end_time_s;
  }
  const double partition_s = PartitionMissionS();
  const double real_time_factor = 40.0;  // 30 s of mission time: 0.75 s of wall time
  const double wall_s = end_s / real_time_factor;
  ASSERT_GT(wall_s, partition_s / real_time_factor + 4.0) << "the mission is too short to cut it off mid-way";

  const auto twin = StartTwin({"--lease", "600"}, "twin.log");
  auto sim = StartSim("cut", real_time_factor);
  sdds::Participant participant;
  sdds::QueryClient client(participant);
  const auto before = test::WaitForStatus(
      client, [](const auto& s) { return s.coverage_fraction() > 0.2; }, 120s, "20 % coverage");
  CutOff(sim->pid());
  const auto cut_at = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(partition_s / real_time_factor));
  const auto during = test::QueryStatus(client);
  Heal();
  const auto healed_at = Clock::now();
  // While cut off, the twin heard nothing new.
  EXPECT_LE(during.samples_accepted(), before.samples_accepted() + 8 * 2);
  // Caught up: the twin holds at least the samples written during the partition (one per robot
  // and 3 s gait cycle).
  const auto robots = static_cast<std::uint64_t>(scenario_.config.mission.robot_count);
  const std::uint64_t written = robots * static_cast<std::uint64_t>(partition_s / 3.0);
  test::WaitForStatus(
      client, [&](const auto& s) { return s.samples_accepted() >= before.samples_accepted() + written; }, 60s,
      "the samples written during the partition");
  const double catch_up_s = std::chrono::duration<double>(Clock::now() - healed_at).count();
  ASSERT_TRUE(test::WaitUntil([&] { return sim->Output().find("finished at") != std::string::npos; }, 300s))
      << sim->Output();
  ASSERT_TRUE(test::WaitUntil([&] { return !test::ReadFileBytes(dir_ + "/cut.ot").empty(); }, 10s));
  const std::string replica_ot = test::ReadFileBytes(dir_ + "/cut.ot");
  EXPECT_EQ(replica_ot, test::ReadFileBytes(dir_ + "/reference.ot")) << "the swarm's mission changed";
  const auto replica = test::MapFromOt(*surface_, scenario_.config.coverage, replica_ot);
  const auto caught_up = test::WaitForStatus(
      client, [&](const auto& s) { return s.covered_cells() == replica.covered_cells(); }, 60s,
      "the twin to hold the replica's covered cells");
  const auto map = test::MapFromOt(*surface_, scenario_.config.coverage, test::ExportMap(client, 30s));
  EXPECT_EQ(test::DifferingCells(map, replica, 1e-6), 0u);
  EXPECT_EQ(caught_up.sample_gaps(), 0u);
  std::printf("| swarm cut off from the twin | %.0f s of mission time (%.2f s wall) | samples accepted while cut: %llu | gaps %llu | caught up %.2f s after the heal |\n",
              partition_s, std::chrono::duration<double>(healed_at - cut_at).count(),
              static_cast<unsigned long long>(during.samples_accepted() - before.samples_accepted()),
              static_cast<unsigned long long>(caught_up.sample_gaps()),
              catch_up_s);
  sim->Signal(SIGTERM);
  ExpectCleanStop(*twin);
}

TEST_F(PartitionTest, PartitionLongerThanTheWritersHistoryIsACountedGap) {
  test::ChildProcess twin({test::kTwinExecutable, "--scenario", test::ScenarioPath("scenario-1"), "--lease", "600"},
                          dir_ + "/twin.log");
  // One robot, 2000 batches of 10 samples per second for 8 s: a 4 s partition is ~8000 batches,
  // twice the 4096 the writer keeps.
  test::ChildProcess loadgen(
      {test::kLoadgenExecutable, "--scenario", test::ScenarioPath("scenario-1"), "--robots", "1", "--batch", "10",
       "--rate", "20000", "--duration", "8", "--wait", "30", "--monitor-ms", "200", "--drain-timeout", "30"},
      dir_ + "/loadgen.log");
  sdds::Participant participant;
  sdds::QueryClient client(participant);
  const auto flowing = test::WaitForStatus(
      client, [](const auto& s) { return s.samples_accepted() > 10000; }, 60s, "samples to flow");
  CutOff(loadgen.pid());
  std::this_thread::sleep_for(4s);
  Heal();
  ASSERT_EQ(loadgen.WaitExit(120s), 0) << loadgen.Output();
  std::istringstream lines(loadgen.Output());
  std::string line;
  nlohmann::json result;
  while (std::getline(lines, line)) {
    if (line.starts_with("{")) result = nlohmann::json::parse(line);
  }
  ASSERT_FALSE(result.is_null()) << loadgen.Output();
  const std::uint64_t sent = result.at("sent_samples").get<std::uint64_t>();
  const auto end = test::WaitForSettledStatus(client, 1s, 30s, "the twin to take what the writer still had");
  const std::uint64_t lost = sent - end.samples_accepted();
  EXPECT_GT(lost, 0u) << "the partition was meant to outlast the writer's history";
  EXPECT_GE(end.sample_gaps(), 1u) << "samples the twin never got were not counted as a gap";
  EXPECT_EQ(end.samples_rejected(), 0u);
  // What is gone is what the writer's history had dropped: at most the partition's batches
  // beyond the 4096 kept.
  EXPECT_LE(lost, 2000u * 10u * 5u);
  std::printf("| partition past the history (4 s at 2000 batches/s, 1 robot) | sent %llu | accepted %llu | not delivered %llu (%.0f batches) | gap events %llu |\n",
              static_cast<unsigned long long>(sent), static_cast<unsigned long long>(end.samples_accepted()),
              static_cast<unsigned long long>(lost), static_cast<double>(lost) / 10.0,
              static_cast<unsigned long long>(end.sample_gaps()));
  (void)flowing;
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
}

TEST_F(PartitionTest, OneRobotCutOffFromEveryoneDeliversItsSamplesAfterTheHeal) {
  constexpr int kRobots = 4;
  constexpr double kRealTimeFactor = 60.0;
  const double partition_s = PartitionMissionS();
  const auto twin = StartTwin({"--lease", "600"}, "twin.log");
  std::vector<std::unique_ptr<test::ChildProcess>> robots;
  for (int id = 1; id <= kRobots; ++id) {
    const std::string name = "robot-" + std::to_string(id);
    robots.push_back(std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kSimExecutable, "--scenario", kScenario, "--robot-id", std::to_string(id),
                                 "--wait-for-twin", "30", "--real-time-factor", std::to_string(kRealTimeFactor),
                                 "--linger", "10", "--time-limit", "2400", "--replica-out", dir_ + "/" + name + ".ot"},
        dir_ + "/" + name + ".log"));
  }
  sdds::Participant participant;
  sdds::QueryClient client(participant);
  const auto before = test::WaitForStatus(
      client, [](const auto& s) { return s.robots_alive() == kRobots && s.coverage_fraction() > 0.2; }, 120s,
      "all robots alive and 20 % coverage");
  CutOff(robots[1]->pid());
  const auto cut_at = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(partition_s / kRealTimeFactor));
  Heal();
  const double cut_s = std::chrono::duration<double>(Clock::now() - cut_at).count();
  // A robot may end at the time limit (2400 s, 40 s wall) instead of the threshold: see RELIABILITY.md.
  for (auto& robot : robots) EXPECT_EQ(robot->WaitExit(300s), 0) << robot->Output();

  // Every cell any robot's replica holds (each replica has its own robot's every sample), and no
  // hole in any robot's sample seqs.
  auto merged = test::MapFromOt(*surface_, scenario_.config.coverage, test::ReadFileBytes(dir_ + "/robot-1.ot"));
  for (int id = 2; id <= kRobots; ++id) {
    std::istringstream in(test::ReadFileBytes(dir_ + "/robot-" + std::to_string(id) + ".ot"));
    merged.RaiseFromOt(in);
  }
  const auto end = test::WaitForStatus(
      client, [&](const auto& s) { return s.covered_cells() >= merged.covered_cells(); }, 60s,
      "the twin to hold the " + std::to_string(merged.covered_cells()) + " covered cells of the robots' replicas");
  EXPECT_EQ(end.sample_gaps(), 0u);
  // Every sample the robots report having sent: each robot's last state counts what it wrote.
  std::uint64_t reported = 0;
  int robots_heard = 0;
  for (const auto& reply : test::Ask(client, msg::QUERY_KIND_ROBOTS)) {
    for (const auto& robot : reply.robots()) {
      reported += robot.samples_sent();
      ++robots_heard;
    }
  }
  ASSERT_EQ(robots_heard, kRobots);
  const auto held = test::WaitForStatus(
      client, [&](const auto& s) { return s.samples_accepted() >= reported; }, 30s,
      "the twin to hold the " + std::to_string(reported) + " samples the robots report having sent");
  EXPECT_EQ(held.samples_accepted(), reported);
  const auto map = test::MapFromOt(*surface_, scenario_.config.coverage, test::ExportMap(client, 30s));
  EXPECT_EQ(test::DifferingCells(map, merged, 1e-6), 0u);
  std::printf("| robot 2 of 4 cut off from everyone | %.0f s of mission time (%.2f s wall) | twin: %llu samples accepted of %llu the robots sent, gaps %llu, map = max of the 4 replicas (%zu covered cells) |\n",
              partition_s, cut_s, static_cast<unsigned long long>(held.samples_accepted()),
              static_cast<unsigned long long>(reported),
              static_cast<unsigned long long>(end.sample_gaps()), merged.covered_cells());
  (void)before;
  ExpectCleanStop(*twin);
}
