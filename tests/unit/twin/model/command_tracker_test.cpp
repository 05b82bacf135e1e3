#include "twin/model/command_tracker.hpp"

#include "services/common/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace swarmtwin {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using std::chrono::seconds;

const SteadyTime kT0 = SteadyTime{} + std::chrono::hours(1);

RobotView Robot(std::uint32_t id, ControlState state, SteadyTime heard, bool lost = false) {
  RobotView view;
  view.state.robot_id = RobotId(id);
  view.state.control_state = state;
  view.last_heard = heard;
  view.lost = lost;
  return view;
}

MissionCommandRecord Command(MissionCommandKind kind, std::uint64_t id) {
  MissionCommandRecord command;
  command.kind = kind;
  command.seq = id;
  return command;
}

const CommandResult kApplied{.applied = true, .phase = MissionPhase::kPaused, .message = "RUNNING -> PAUSED"};

TEST(CommandTrackerTest, APauseCompletesWhenEveryLiveRobotShowsPausedAfterIt) {
  CommandTracker tracker;
  std::vector<RobotView> robots{Robot(1, ControlState::kRandomWalk, kT0), Robot(2, ControlState::kPso, kT0),
                                Robot(3, ControlState::kRandomWalk, kT0, /*lost=*/true)};
  const CommandProgress* p =
      tracker.Handled(Command(MissionCommandKind::kPause, 7), "alice", std::nullopt, kApplied, robots, kT0, 10.0, 1000);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->outcome, CommandOutcome::kPending);
  EXPECT_THAT(p->expected, ElementsAre(1U, 2U));  // robot 3 is LOST: not expected
  EXPECT_TRUE(p->reached(CommandStage::kApplied));
  EXPECT_FALSE(p->reached(CommandStage::kAcknowledged));

  robots[0] = Robot(1, ControlState::kPaused, kT0 + seconds(1));
  EXPECT_TRUE(tracker.Observe(robots, kT0 + seconds(1), 11.0, 2000).empty());
  EXPECT_THAT(tracker.Find(7)->waiting, ElementsAre(2U));
  robots[1] = Robot(2, ControlState::kPaused, kT0 + seconds(2));
  const auto done = tracker.Observe(robots, kT0 + seconds(2), 12.0, 3000);
  ASSERT_EQ(done.size(), 1U);
  EXPECT_EQ(done[0].outcome, CommandOutcome::kComplete);
  EXPECT_EQ(done[0].stage_wall_ns[static_cast<std::size_t>(CommandStage::kComplete)], 3000);
  EXPECT_EQ(done[0].stage_mission_s[static_cast<std::size_t>(CommandStage::kAcknowledged)], 12.0);
}

TEST(CommandTrackerTest, AStateFromBeforeTheCommandIsNoAcknowledgement) {
  CommandTracker tracker;
  std::vector<RobotView> robots{Robot(1, ControlState::kPaused, kT0 - seconds(1))};
  tracker.Handled(Command(MissionCommandKind::kPause, 1), "alice", std::nullopt, kApplied, robots, kT0, 0, 1);
  EXPECT_EQ(tracker.Find(1)->outcome, CommandOutcome::kPending);
}

TEST(CommandTrackerTest, ASilentRobotTimesTheAcknowledgementOutNamingIt) {
  CommandTracker tracker({.acknowledge_timeout_s = 5});
  std::vector<RobotView> robots{Robot(1, ControlState::kRandomWalk, kT0), Robot(2, ControlState::kRandomWalk, kT0)};
  tracker.Handled(Command(MissionCommandKind::kPause, 9), "bob", std::nullopt, kApplied, robots, kT0, 0, 1);
  robots = {Robot(1, ControlState::kPaused, kT0 + seconds(1)), Robot(2, ControlState::kRandomWalk, kT0, true)};
  EXPECT_TRUE(tracker.Observe(robots, kT0 + seconds(4), 0, 2).empty());
  const auto out = tracker.Observe(robots, kT0 + seconds(5), 0, 3);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].outcome, CommandOutcome::kTimedOut);
  EXPECT_EQ(out[0].failed_stage, CommandStage::kAcknowledged);
  EXPECT_EQ(out[0].reason, "robot(s) 2 did not acknowledge within 5 s (LOST: 2)");
}

TEST(CommandTrackerTest, ARefusalFailsAtItsStageWithTheReason) {
  CommandTracker tracker;
  const std::vector<RobotView> robots;
  const auto* unauthorized = tracker.Handled(Command(MissionCommandKind::kAbort, 1), "monitor-1",
                                             std::string("a monitor may not command"), kApplied, robots, kT0, 0, 1);
  EXPECT_EQ(unauthorized->outcome, CommandOutcome::kFailed);
  EXPECT_EQ(unauthorized->failed_stage, CommandStage::kAuthorized);
  EXPECT_FALSE(unauthorized->reached(CommandStage::kAuthorized));
  const auto* refused = tracker.Handled(Command(MissionCommandKind::kResume, 2), "alice", std::nullopt,
                                        {.applied = false, .message = "resume: the mission is RUNNING"}, robots, kT0, 0, 1);
  EXPECT_EQ(refused->failed_stage, CommandStage::kApplied);
  EXPECT_EQ(refused->reason, "resume: the mission is RUNNING");
  EXPECT_TRUE(refused->reached(CommandStage::kAuthorized));
}

TEST(CommandTrackerTest, AbortIsAcknowledgedByDoneAndResumeByRunningAgain) {
  CommandTracker tracker;
  std::vector<RobotView> robots{Robot(1, ControlState::kPaused, kT0)};
  tracker.Handled(Command(MissionCommandKind::kResume, 1), "a", std::nullopt, kApplied, robots, kT0, 0, 1);
  robots = {Robot(1, ControlState::kPso, kT0 + seconds(1))};
  tracker.Observe(robots, kT0 + seconds(1), 0, 2);
  EXPECT_EQ(tracker.Find(1)->outcome, CommandOutcome::kComplete);
  tracker.Handled(Command(MissionCommandKind::kAbort, 2), "a", std::nullopt, kApplied, robots, kT0 + seconds(2), 0, 3);
  robots = {Robot(1, ControlState::kDone, kT0 + seconds(3))};
  tracker.Observe(robots, kT0 + seconds(3), 0, 4);
  EXPECT_EQ(tracker.Find(2)->outcome, CommandOutcome::kComplete);
}

TEST(CommandTrackerTest, ACommandReadTwiceIsTrackedOnceAndTheHistoryIsBounded) {
  CommandTracker tracker({.acknowledge_timeout_s = 1, .history = 2});
  const std::vector<RobotView> robots;
  EXPECT_NE(tracker.Handled(Command(MissionCommandKind::kPause, 1), "a", std::nullopt, kApplied, robots, kT0, 0, 1), nullptr);
  EXPECT_EQ(tracker.Handled(Command(MissionCommandKind::kPause, 1), "a", std::nullopt, kApplied, robots, kT0, 0, 1), nullptr);
  tracker.Handled(Command(MissionCommandKind::kPause, 2), "a", std::nullopt, kApplied, robots, kT0, 0, 1);
  tracker.Handled(Command(MissionCommandKind::kPause, 3), "a", std::nullopt, kApplied, robots, kT0, 0, 1);
  const auto recent = tracker.Recent(10);
  ASSERT_EQ(recent.size(), 2U);
  EXPECT_EQ(recent[0].id, 3U);
  EXPECT_EQ(tracker.Find(1), nullptr);
  EXPECT_EQ(tracker.ChangedSince(0).size(), 2U);
}

TEST(CommandTrackerTest, RefusesATimeoutOfZero) {
  EXPECT_THROW(CommandTracker({.acknowledge_timeout_s = 0}), Error);
}

}  // namespace
}  // namespace swarmtwin
