#include "twin/model/robot_registry.hpp"

#include "services/common/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace swarmtwin {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using ::testing::HasSubstr;

// A fixed wall-clock origin: the registry only compares time points.
const SteadyTime kT0 = SteadyTime{} + std::chrono::hours(1);

RobotStateRecord State(std::uint32_t robot, std::uint64_t seq, ControlState control_state,
                       SecondsPerState seconds_in_state = {}) {
  RobotStateRecord s;
  s.robot_id = RobotId(robot);
  s.seq = seq;
  s.mission_time_s = static_cast<double>(seq);
  s.control_state = control_state;
  s.seconds_in_state = seconds_in_state;
  return s;
}

std::size_t Index(ControlState state) { return static_cast<std::size_t>(state); }

TEST(RobotRegistryTest, NewRobotIsAlive) {
  RobotRegistry registry;
  EXPECT_TRUE(registry.Update(State(3, 1, ControlState::kRandomWalk), kT0));
  EXPECT_EQ(registry.size(), 1U);
  EXPECT_EQ(registry.alive_count(), 1U);
  EXPECT_EQ(registry.lost_count(), 0U);
  ASSERT_NE(registry.Find(RobotId(3)), nullptr);
  EXPECT_EQ(registry.Find(RobotId(3))->states_received, 1U);
  EXPECT_EQ(registry.Find(RobotId(4)), nullptr);
}

TEST(RobotRegistryTest, RobotSilentBeyondItsLeaseIsLostAndReturnsWhenHeard) {
  RobotRegistry registry;  // 5 s lease
  registry.Update(State(1, 1, ControlState::kPso), kT0);
  EXPECT_FALSE(registry.ExpireLeases(kT0 + seconds(5)));  // exactly the lease: still alive
  EXPECT_EQ(registry.alive_count(), 1U);
  EXPECT_TRUE(registry.ExpireLeases(kT0 + seconds(5) + milliseconds(1)));
  EXPECT_EQ(registry.lost_count(), 1U);
  EXPECT_TRUE(registry.Find(RobotId(1))->lost);
  EXPECT_FALSE(registry.ExpireLeases(kT0 + seconds(9)));  // already lost: no change
  EXPECT_TRUE(registry.Update(State(1, 2, ControlState::kPso), kT0 + seconds(10)));
  EXPECT_EQ(registry.alive_count(), 1U);
  EXPECT_FALSE(registry.Find(RobotId(1))->lost);
}

TEST(RobotRegistryTest, AnyRecordOfAKnownRobotRenewsItsLease) {
  RobotRegistry registry;
  registry.Update(State(1, 1, ControlState::kRandomWalk), kT0);
  EXPECT_FALSE(registry.Heard(RobotId(1), kT0 + seconds(4)));  // a sample, say
  EXPECT_FALSE(registry.ExpireLeases(kT0 + seconds(8)));
  EXPECT_TRUE(registry.ExpireLeases(kT0 + seconds(10)));
  EXPECT_TRUE(registry.Heard(RobotId(1), kT0 + seconds(11)));  // back from LOST
  EXPECT_EQ(registry.alive_count(), 1U);
}

TEST(RobotRegistryTest, HeardDoesNotRegisterAnUnknownRobot) {
  RobotRegistry registry;
  EXPECT_FALSE(registry.Heard(RobotId(9), kT0));
  EXPECT_EQ(registry.size(), 0U);
}

TEST(RobotRegistryTest, LeaseIsAParameter) {
  RobotRegistry registry(RobotRegistryParams{.lease = milliseconds(500)});
  registry.Update(State(1, 1, ControlState::kRandomWalk), kT0);
  EXPECT_TRUE(registry.ExpireLeases(kT0 + milliseconds(501)));
}

TEST(RobotRegistryTest, SecondsPerStateSurviveADroppedStateMessage) {
  RobotRegistry registry;
  SecondsPerState first{};
  first[Index(ControlState::kRandomWalk)] = 30.0;
  registry.Update(State(1, 1, ControlState::kPso, first), kT0);
  // Message 2 (PSO for 12 s) is lost; message 3 carries the cumulative counters.
  SecondsPerState third = first;
  third[Index(ControlState::kPso)] = 12.0;
  third[Index(ControlState::kDirectedWalk)] = 6.0;
  registry.Update(State(1, 3, ControlState::kDirectedWalk, third), kT0 + seconds(6));
  const SecondsPerState total = registry.seconds_by_state();
  EXPECT_DOUBLE_EQ(total[Index(ControlState::kRandomWalk)], 30.0);
  EXPECT_DOUBLE_EQ(total[Index(ControlState::kPso)], 12.0);
  EXPECT_DOUBLE_EQ(total[Index(ControlState::kDirectedWalk)], 6.0);
  EXPECT_EQ(registry.Find(RobotId(1))->states_received, 2U);
}

TEST(RobotRegistryTest, SecondsPerStateSumOverRobotsIncludingLostOnes) {
  RobotRegistry registry;
  SecondsPerState a{};
  a[Index(ControlState::kCollisionAvoidance)] = 2.0;
  SecondsPerState b{};
  b[Index(ControlState::kCollisionAvoidance)] = 3.0;
  registry.Update(State(1, 1, ControlState::kRandomWalk, a), kT0);
  registry.Update(State(2, 1, ControlState::kRandomWalk, b), kT0 + seconds(8));
  registry.ExpireLeases(kT0 + seconds(9));  // robot 1 lost
  EXPECT_DOUBLE_EQ(registry.seconds_by_state()[Index(ControlState::kCollisionAvoidance)], 5.0);
}

TEST(RobotRegistryTest, CountsByStateCountAliveRobotsOnly) {
  RobotRegistry registry;
  registry.Update(State(1, 1, ControlState::kPso), kT0);
  registry.Update(State(2, 1, ControlState::kPso), kT0 + seconds(8));
  registry.Update(State(3, 1, ControlState::kRandomWalk), kT0 + seconds(8));
  registry.ExpireLeases(kT0 + seconds(9));
  const auto counts = registry.alive_by_state();
  EXPECT_EQ(counts[Index(ControlState::kPso)], 1U);
  EXPECT_EQ(counts[Index(ControlState::kRandomWalk)], 1U);
  EXPECT_EQ(registry.alive_count(), 2U);
  EXPECT_EQ(registry.lost_count(), 1U);
}

TEST(RobotRegistryTest, RobotsAreListedById) {
  RobotRegistry registry;
  for (const std::uint32_t id : {5U, 2U, 9U}) registry.Update(State(id, 1, ControlState::kRandomWalk), kT0);
  const std::vector<RobotView> robots = registry.robots();
  ASSERT_EQ(robots.size(), 3U);
  EXPECT_EQ(robots[0].state.robot_id, RobotId(2));
  EXPECT_EQ(robots[2].state.robot_id, RobotId(9));
}

TEST(RobotRegistryTest, RestoredRobotsAreLostUntilHeard) {
  RobotRegistry registry;
  registry.Update(State(1, 4, ControlState::kDirectedWalk), kT0);
  RobotRegistry restored;
  restored.Restore(registry.state());
  EXPECT_EQ(restored.lost_count(), 1U);
  EXPECT_EQ(restored.Find(RobotId(1))->state.seq, 4U);
  EXPECT_EQ(restored.Find(RobotId(1))->states_received, 1U);
  EXPECT_TRUE(restored.Heard(RobotId(1), kT0 + seconds(100)));
  EXPECT_EQ(restored.alive_count(), 1U);
}

TEST(RobotRegistryTest, NonPositiveLeaseThrows) {
  try {
    RobotRegistry registry(RobotRegistryParams{.lease = seconds(0)});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("RobotRegistryParams.lease = 0 ms is not valid; expected > 0"));
  }
}

}  // namespace
}  // namespace swarmtwin
