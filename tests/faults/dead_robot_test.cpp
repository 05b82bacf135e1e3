// Dead robots: one robot process of a swarm of separate robot processes (swarmtwin-sim
// --robot-id) is SIGKILLed mid-mission. The twin marks it LOST within 1.5x its lease, the other
// robots do not wait for it and complete the mission. A restarted process of the same robot must
// rejoin without being counted twice, and its samples must count: that test is disabled because
// it fails today (the ingest gate ignores a restarted robot's records as duplicates: its seqs
// start again at 0; twin/model/ingest.hpp "Known limit"); run it with
// --gtest_also_run_disabled_tests.
#include "services/sim/scenario.hpp"
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1-short");
constexpr double kLeaseS = 2.0;
constexpr int kRobots = 4;
constexpr std::uint32_t kVictim = 3;

class DeadRobotTest : public test::TwinFixture {
 protected:
  DeadRobotTest() : TwinFixture("dead-robot", kScenario) {}

  std::unique_ptr<test::ChildProcess> StartRobot(std::uint32_t id, const std::string& log) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kSimExecutable, "--scenario", kScenario, "--robot-id", std::to_string(id),
                                 "--wait-for-twin", "30", "--real-time-factor", "60", "--linger", "5",
                                 "--result", dir_ + "/" + log + ".json"},
        dir_ + "/" + log + ".log");
  }

  // Starts the twin and the robots; returns once all are alive and coverage passed 20 %; then
  // kills robot kVictim and measures how long until the twin marks it LOST.
  void StartAndKillTheVictim() {
    twin_ = StartTwin({"--lease", std::to_string(kLeaseS)}, "twin.log");
    for (std::uint32_t id = 1; id <= kRobots; ++id) robots_.push_back(StartRobot(id, "robot-" + std::to_string(id)));
    test::WaitForStatus(
        client_, [](const auto& s) { return s.robots_alive() == kRobots && s.coverage_fraction() > 0.2; }, 120s,
        "all robots alive and 20 % coverage");
    auto& victim = robots_[kVictim - 1];
    victim->Signal(SIGKILL);
    const auto killed_at = Clock::now();
    ASSERT_EQ(victim->WaitExit(10s), 128 + SIGKILL);
    lost_ = test::WaitForStatus(
        client_, [](const auto& s) { return s.robots_lost() == 1; }, 10s, "robot 3 to be LOST");
    lost_after_s_ = std::chrono::duration<double>(Clock::now() - killed_at).count();
    EXPECT_LE(lost_after_s_, 1.5 * kLeaseS) << "robot LOST " << lost_after_s_ << " s after the kill, lease " << kLeaseS;
    EXPECT_EQ(lost_.robots_alive(), static_cast<std::uint32_t>(kRobots - 1));
  }

  // The robots other than the victim finish, and the twin completes the mission.
  msg::MissionStatus ExpectTheOthersComplete() {
    for (std::uint32_t id = 1; id <= kRobots; ++id) {
      if (id == kVictim) continue;
      EXPECT_EQ(robots_[id - 1]->WaitExit(300s), 0) << robots_[id - 1]->Output();
      EXPECT_NE(robots_[id - 1]->Output().find("finished at"), std::string::npos) << robots_[id - 1]->Output();
    }
    const auto end = test::WaitForStatus(
        client_, [](const auto& s) { return s.phase() == msg::MISSION_PHASE_COMPLETE; }, 30s,
        "the mission to complete on the twin");
    EXPECT_GE(end.coverage_fraction(), 0.8);
    EXPECT_GE(end.sources_confirmed(), 1u);
    return end;
  }

  void TearDown() override {
    for (auto& robot : robots_) robot->Signal(SIGTERM);
    if (twin_) ExpectCleanStop(*twin_);
  }

  sdds::Participant participant_;
  sdds::QueryClient client_{participant_};
  std::unique_ptr<test::ChildProcess> twin_;
  std::vector<std::unique_ptr<test::ChildProcess>> robots_;
  msg::MissionStatus lost_;
  double lost_after_s_{0.0};
};
}  // namespace

TEST_F(DeadRobotTest, KilledRobotIsLostWithinOneAndAHalfLeasesAndTheRestCompleteTheMission) {
  StartAndKillTheVictim();
  const double coverage_at_loss = lost_.coverage_fraction();
  const auto end = ExpectTheOthersComplete();
  EXPECT_EQ(end.robots_alive() + end.robots_lost(), static_cast<std::uint32_t>(kRobots));
  std::printf("| robot 3 of 4 SIGKILLed at coverage %.2f | LOST after %.2f s (lease %.1f s) | the other 3 complete the mission: coverage %.2f, %u sources, time to threshold %.0f s |\n",
              coverage_at_loss, lost_after_s_, kLeaseS, end.coverage_fraction(), end.sources_confirmed(),
              end.time_complete_s());
}

TEST_F(DeadRobotTest, RestartedRobotRejoinsOnceAndItsSamplesCount) {
  StartAndKillTheVictim();
  const auto before = test::QueryStatus(client_);
  robots_[kVictim - 1] = StartRobot(kVictim, "robot-3-restarted");
  const auto rejoined_at = Clock::now();
  const auto back = test::WaitForStatus(
      client_, [](const auto& s) { return s.robots_lost() == 0 && s.robots_alive() == kRobots; }, 20s,
      "the restarted robot 3 to be alive again");
  const double rejoin_s = std::chrono::duration<double>(Clock::now() - rejoined_at).count();
  EXPECT_EQ(back.robots_alive() + back.robots_lost(), static_cast<std::uint32_t>(kRobots));
  // Until the new incarnation reports 30 samples sent: enough that duplicates, had its samples
  // been taken for its predecessor's, would show.
  const auto deadline = Clock::now() + 30s;
  std::uint64_t victim_sent = 0;
  while (victim_sent < 30 && Clock::now() < deadline) {
    for (const auto& reply : test::Ask(client_, msg::QUERY_KIND_ROBOTS)) {
      for (const auto& robot : reply.robots()) {
        if (robot.robot_id() == kVictim) victim_sent = robot.samples_sent();
      }
    }
    if (victim_sent < 30) std::this_thread::sleep_for(100ms);
  }
  ASSERT_GE(victim_sent, 30u) << "the restarted robot 3 reported " << victim_sent << " samples sent in 30 s";
  const auto later = test::WaitForStatus(
      client_, [&](const auto& s) { return s.samples_accepted() >= before.samples_accepted() + victim_sent; }, 30s,
      "the twin to accept the restarted robot's samples");
  std::printf("| robot 3 restarted | alive again after %.2f s | samples duplicate since the restart: %llu, accepted %llu |\n",
              rejoin_s, static_cast<unsigned long long>(later.samples_duplicate() - before.samples_duplicate()),
              static_cast<unsigned long long>(later.samples_accepted() - before.samples_accepted()));
  EXPECT_EQ(later.samples_duplicate(), before.samples_duplicate())
      << "the restarted robot's samples were ignored as duplicates of its previous incarnation";
  EXPECT_GT(later.samples_accepted(), before.samples_accepted());
  EXPECT_EQ(later.robot_restarts(), 1u);  // one new incarnation, the same robot id
  EXPECT_EQ(later.records_old_incarnation(), 0u);
  ExpectTheOthersComplete();
}
