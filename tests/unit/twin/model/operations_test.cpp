#include "twin/model/operations.hpp"

#include "services/common/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace swarmtwin {
namespace {

using ::testing::HasSubstr;

const SteadyTime kT0 = SteadyTime{} + std::chrono::hours(1);
constexpr std::int64_t kWall0 = 1'800'000'000'000'000'000;

RobotView Robot(std::uint32_t id, double mission_s, Uv uv, bool lost = false,
                ControlState state = ControlState::kRandomWalk, std::uint64_t incarnation = 7) {
  RobotView view;
  view.state.robot_id = RobotId(id);
  view.state.mission_time_s = mission_s;
  view.state.uv_S = uv;
  view.state.control_state = state;
  view.state.incarnation = incarnation;
  view.lost = lost;
  return view;
}

// One picture of the mission, as the twin service gives it to the monitor.
struct Picture {
  MissionStatus status;
  std::vector<RobotView> robots;
  std::vector<ConfirmedSource> sources;
  std::uint64_t checkpoint_failures{0};
  std::string persistence_error;
  std::optional<WatchedShard> watched;

  Picture() {
    status.phase = MissionPhase::kRunning;
    status.completion_coverage = 0.8;
  }
  OperationsInput input() const { return {status, robots, sources, checkpoint_failures, persistence_error, watched}; }
};

std::vector<std::string> Kinds(const OperationsMonitor& monitor) {
  std::vector<std::string> kinds;
  for (const auto& e : monitor.events().Since(0, 1000)) kinds.push_back(e.kind);
  return kinds;
}

bool HasEvent(const OperationsMonitor& monitor, const std::string& kind) {
  const auto kinds = Kinds(monitor);
  return std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
}

TEST(EventLogTest, KeepsTheLatestCapacityEventsAndCountsTheEvicted) {
  EventLog log(3);
  for (int i = 0; i < 5; ++i) log.Append(i, kWall0, Severity::kInfo, "phase", 0, "event " + std::to_string(i));
  EXPECT_EQ(log.last_seq(), 5U);
  EXPECT_EQ(log.evicted(), 2U);
  const auto all = log.Since(0, 10);
  ASSERT_EQ(all.size(), 3U);
  EXPECT_EQ(all.front().seq, 3U);
  EXPECT_EQ(all.back().message, "event 4");
  EXPECT_EQ(log.Since(4, 10).size(), 1U);
  EXPECT_TRUE(log.Since(5, 10).empty());
  EXPECT_EQ(log.Since(0, 2).size(), 2U);
}

TEST(EventLogTest, CutsALongMessageAtTheWireBoundWithoutSplittingACharacter) {
  EventLog log(1);
  std::string text(kMaxEventText - 1, 'a');
  text += "é and more";
  const auto& e = log.Append(0, 0, Severity::kInfo, "x", 0, text);
  EXPECT_LE(e.message.size(), kMaxEventText);
  EXPECT_EQ(e.message, std::string(kMaxEventText - 1, 'a'));
}

TEST(EventLogTest, RefusesACapacityOfZero) {
  EXPECT_THROW(EventLog(0), Error);
}

TEST(OperationsMonitorTest, PhaseChangesAndTheThresholdAreEvents) {
  OperationsMonitor monitor;
  Picture p;
  monitor.Observe(p.input(), kT0, kWall0);
  p.status.phase = MissionPhase::kComplete;
  p.status.time_complete_s = 412.0;
  p.status.elapsed_s = 412.0;
  monitor.Observe(p.input(), kT0, kWall0 + 1);
  const auto events = monitor.events().Since(0, 10);
  ASSERT_EQ(events.size(), 3U);
  EXPECT_EQ(events[0].message, "mission PENDING -> RUNNING");
  EXPECT_EQ(events[1].message, "mission RUNNING -> COMPLETE");
  EXPECT_EQ(events[2].kind, "threshold_reached");
  EXPECT_THAT(events[2].message, HasSubstr("412"));
  EXPECT_EQ(events[2].mission_time_s, 412.0);
  EXPECT_EQ(events[2].wall_time_ns, kWall0 + 1);
}

// Every shard of a sharded twin sees every robot: robot R's events and alarms come from shard
// R mod M only, so the merged view lists each once.
TEST(OperationsMonitorTest, AShardRaisesOnlyTheEventsAndAlarmsOfTheRobotsItOwns) {
  OperationsMonitor shard1(OperationsParams{.shard = {.index = 1, .count = 2}});
  Picture p;
  p.robots = {Robot(1, 10, {1, 1}), Robot(2, 10, {1, 1}), Robot(3, 10, {1, 1})};
  shard1.Observe(p.input(), kT0, kWall0);
  p.robots = {Robot(1, 10, {1, 1}, true), Robot(2, 10, {1, 1}, true), Robot(3, 10, {1, 1}, true)};
  shard1.Observe(p.input(), kT0, kWall0);
  std::vector<std::uint64_t> lost;
  for (const Alarm& alarm : shard1.alarms()) lost.push_back(alarm.subject);
  EXPECT_EQ(lost, (std::vector<std::uint64_t>{1, 3}));
  std::vector<std::uint64_t> lost_events;
  for (const auto& e : shard1.events().Since(0, 100)) {
    if (e.kind == "robot_lost") lost_events.push_back(e.subject);
  }
  EXPECT_EQ(lost_events, (std::vector<std::uint64_t>{1, 3}));
}

TEST(OperationsMonitorTest, OnlyShardZeroReportsThePhaseTheSourcesAndRejectedRecords) {
  OperationsMonitor shard0(OperationsParams{.shard = {.index = 0, .count = 2}});
  OperationsMonitor shard1(OperationsParams{.shard = {.index = 1, .count = 2}});
  Picture p;
  shard0.Observe(p.input(), kT0, kWall0);
  shard1.Observe(p.input(), kT0, kWall0);
  ConfirmedSource source;
  source.id = SourceId(1);
  source.uv_S = Uv(1.0, 2.0);
  p.sources = {source};
  p.status.phase = MissionPhase::kPaused;
  p.status.ingest.rejected_by_reason[0] = 5;
  shard0.Observe(p.input(), kT0 + std::chrono::seconds(20), kWall0);
  shard1.Observe(p.input(), kT0 + std::chrono::seconds(20), kWall0);
  EXPECT_EQ(Kinds(shard0), (std::vector<std::string>{"phase", "phase", "source_confirmed", "records_rejected"}));
  EXPECT_TRUE(Kinds(shard1).empty()) << Kinds(shard1).size();
}

TEST(OperationsMonitorTest, RefusesAShardOutsideItsCount) {
  EXPECT_THROW(OperationsMonitor(OperationsParams{.shard = {.index = 2, .count = 2}}), Error);
}

TEST(OperationsMonitorTest, ALostRobotRaisesACriticalAlarmThatStaysUntilAcknowledgedAndCleared) {
  OperationsMonitor monitor;
  Picture p;
  p.robots = {Robot(4, 10, {1, 1})};
  monitor.Observe(p.input(), kT0, kWall0);
  p.robots = {Robot(4, 10, {1, 1}, /*lost=*/true)};
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(HasEvent(monitor, "robot_lost"));
  ASSERT_EQ(monitor.alarms().size(), 1U);
  const Alarm lost = monitor.alarms().front();
  EXPECT_EQ(lost.kind, AlarmKind::kRobotLost);
  EXPECT_EQ(lost.severity, Severity::kCritical);
  EXPECT_EQ(lost.subject, 4U);
  EXPECT_EQ(monitor.active_count(AlarmKind::kRobotLost), 1U);

  // Heard again: cleared, but listed until someone acknowledges it.
  p.robots = {Robot(4, 11, {1, 1})};
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(HasEvent(monitor, "robot_returned"));
  ASSERT_EQ(monitor.alarms().size(), 1U);
  EXPECT_FALSE(monitor.alarms().front().active);
  EXPECT_EQ(monitor.active_count(AlarmKind::kRobotLost), 0U);

  const Alarm acked = monitor.Act(lost.id, AlarmAction::kAcknowledge, "alice", 11, kWall0);
  EXPECT_TRUE(acked.acknowledged);
  EXPECT_EQ(acked.acknowledged_by, "alice");
  EXPECT_TRUE(monitor.alarms().empty());
  const auto last = monitor.events().Since(monitor.events().last_seq() - 1, 1);
  EXPECT_THAT(last.front().message, HasSubstr("acknowledged by alice"));
}

TEST(OperationsMonitorTest, AnAcknowledgedAlarmStaysWhileItsConditionHolds) {
  OperationsMonitor monitor;
  Picture p;
  p.robots = {Robot(2, 1, {1, 1}, true)};
  monitor.Observe(p.input(), kT0, kWall0);
  const std::uint64_t id = monitor.alarms().front().id;
  monitor.Act(id, AlarmAction::kAcknowledge, "bob", 1, kWall0);
  monitor.Observe(p.input(), kT0, kWall0);
  ASSERT_EQ(monitor.alarms().size(), 1U);
  EXPECT_TRUE(monitor.alarms().front().acknowledged);
  p.robots = {Robot(2, 2, {1, 1})};
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(monitor.alarms().empty());
}

TEST(OperationsMonitorTest, ARobotNotMovingWhileItShouldIsStuckButNotWhenPaused) {
  OperationsParams params;
  params.stuck_s = 30;
  OperationsMonitor monitor(params);
  Picture p;
  p.robots = {Robot(1, 0, {2, 2}), Robot(2, 0, {3, 3}, false, ControlState::kPaused)};
  monitor.Observe(p.input(), kT0, kWall0);
  p.robots = {Robot(1, 29, {2.005, 2}), Robot(2, 29, {3, 3}, false, ControlState::kPaused)};
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(monitor.alarms().empty());
  p.robots = {Robot(1, 31, {2.005, 2}), Robot(2, 31, {3, 3}, false, ControlState::kPaused)};
  monitor.Observe(p.input(), kT0, kWall0);
  ASSERT_EQ(monitor.alarms().size(), 1U);
  EXPECT_EQ(monitor.alarms().front().kind, AlarmKind::kRobotStuck);
  EXPECT_EQ(monitor.alarms().front().subject, 1U);
  p.robots = {Robot(1, 32, {2.5, 2}), Robot(2, 32, {3, 3}, false, ControlState::kPaused)};
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_FALSE(monitor.alarms().front().active);
}

TEST(OperationsMonitorTest, CoverageFlatForTheStallTimeRaisesAWatchAlarm) {
  OperationsParams params;
  params.stall_s = 100;
  OperationsMonitor monitor(params);
  Picture p;
  p.status.coverage_fraction = 0.3;
  p.status.elapsed_s = 50;
  monitor.Observe(p.input(), kT0, kWall0);
  p.status.elapsed_s = 149;
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(monitor.alarms().empty());
  p.status.elapsed_s = 150;
  monitor.Observe(p.input(), kT0, kWall0);
  ASSERT_EQ(monitor.alarms().size(), 1U);
  EXPECT_EQ(monitor.alarms().front().severity, Severity::kWatch);
  p.status.coverage_fraction = 0.31;
  p.status.elapsed_s = 151;
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_FALSE(monitor.alarms().front().active);
}

TEST(OperationsMonitorTest, ACompleteMissionIsNotStalled) {
  OperationsParams params;
  params.stall_s = 10;
  OperationsMonitor monitor(params);
  Picture p;
  p.status.phase = MissionPhase::kComplete;
  p.status.elapsed_s = 0;
  monitor.Observe(p.input(), kT0, kWall0);
  p.status.elapsed_s = 100;
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(monitor.alarms().empty());
}

TEST(OperationsMonitorTest, ABurstOfRejectionsIsOneEventPerReasonPerIntervalAndARateAlarm) {
  OperationsParams params;
  params.rejection_rate_per_s = 5;
  params.rejection_window_s = 10;
  params.rejection_event_interval_s = 10;
  OperationsMonitor monitor(params);
  Picture p;
  monitor.Observe(p.input(), kT0, kWall0);
  const auto reason = static_cast<std::size_t>(RejectReason::kNotFinite);
  for (int s = 1; s <= 9; ++s) {
    p.status.ingest.rejected_by_reason[reason] = 100U * static_cast<unsigned>(s);
    monitor.Observe(p.input(), kT0 + std::chrono::seconds(s), kWall0);
  }
  const auto kinds = Kinds(monitor);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), "records_rejected"), 1);
  ASSERT_EQ(monitor.alarms().size(), 1U);
  EXPECT_EQ(monitor.alarms().front().kind, AlarmKind::kRejectionRate);
  // The next interval summarizes what came since.
  p.status.ingest.rejected_by_reason[reason] = 1000;
  monitor.Observe(p.input(), kT0 + std::chrono::seconds(12), kWall0);
  const auto events = monitor.events().Since(0, 100);
  const auto& last = events.back();
  EXPECT_EQ(last.kind, "records_rejected");
  EXPECT_THAT(last.message, HasSubstr("900 records rejected (not_finite), 1000 in all"));
  // No more rejections: the rate falls and the alarm clears.
  monitor.Observe(p.input(), kT0 + std::chrono::seconds(30), kWall0);
  EXPECT_EQ(monitor.active_count(AlarmKind::kRejectionRate), 0U);
}

TEST(OperationsMonitorTest, ACheckpointFailureIsAnEventAndAnAlarmUntilCheckpointsSucceed) {
  OperationsMonitor monitor;
  Picture p;
  monitor.Observe(p.input(), kT0, kWall0);
  p.checkpoint_failures = 1;
  p.persistence_error = "write state/ckpt: No space left on device";
  monitor.Observe(p.input(), kT0, kWall0);
  p.checkpoint_failures = 2;
  monitor.Observe(p.input(), kT0, kWall0);
  const auto kinds = Kinds(monitor);
  EXPECT_EQ(std::count(kinds.begin(), kinds.end(), "checkpoint_failed"), 1);
  EXPECT_EQ(monitor.active_count(AlarmKind::kCheckpointFailing), 1U);
  EXPECT_THAT(monitor.alarms().front().text, HasSubstr("No space left"));
  p.persistence_error.clear();
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(HasEvent(monitor, "checkpoint_recovered"));
  EXPECT_EQ(monitor.active_count(AlarmKind::kCheckpointFailing), 0U);
}

TEST(OperationsMonitorTest, SourcesConfirmedAndRefinedAreEvents) {
  OperationsMonitor monitor;
  Picture p;
  monitor.Observe(p.input(), kT0, kWall0);
  ConfirmedSource source;
  source.id = SourceId(3);
  source.uv_S = {1.0, 2.0};
  p.sources = {source};
  monitor.Observe(p.input(), kT0, kWall0);
  p.sources.front().uv_S = {1.0, 2.5};
  monitor.Observe(p.input(), kT0, kWall0);
  const auto events = monitor.events().Since(1, 10);  // after the phase event
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].kind, "source_confirmed");
  EXPECT_EQ(events[0].subject, 3U);
  EXPECT_EQ(events[1].kind, "source_refined");
  EXPECT_THAT(events[1].message, HasSubstr("moved 0.5 m"));
}

TEST(OperationsMonitorTest, ARestartedRobotIsAnEvent) {
  OperationsMonitor monitor;
  Picture p;
  p.robots = {Robot(5, 1, {1, 1}, false, ControlState::kRandomWalk, 100)};
  monitor.Observe(p.input(), kT0, kWall0);
  p.robots = {Robot(5, 2, {1, 1}, false, ControlState::kRandomWalk, 200)};
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(HasEvent(monitor, "robot_restarted"));
}

TEST(OperationsMonitorTest, CommandsAreReceivedThenAppliedOrRefusedWithTheReason) {
  OperationsMonitor monitor;
  MissionCommandRecord command;
  command.kind = MissionCommandKind::kPause;
  command.seq = 42;
  const std::vector<RobotView> none;
  monitor.CommandHandled(command, "operator-1", std::nullopt,
                         {.applied = true, .phase = MissionPhase::kPaused, .message = "RUNNING -> PAUSED"}, none, kT0, 10,
                         kWall0);
  command.seq = 43;
  monitor.CommandHandled(command, "operator-1", std::nullopt,
                         {.applied = false, .phase = MissionPhase::kPaused, .message = "pause: the mission is PAUSED"}, none,
                         kT0, 11, kWall0);
  const auto events = monitor.events().Since(0, 10);
  // No robot live: the applied command is complete at once.
  ASSERT_EQ(events.size(), 5U);
  EXPECT_EQ(events[0].kind, "command_received");
  EXPECT_THAT(events[0].message, HasSubstr("from operator-1"));
  EXPECT_EQ(events[1].kind, "command_applied");
  EXPECT_EQ(events[2].kind, "command_complete");
  EXPECT_EQ(events[4].kind, "command_refused");
  EXPECT_EQ(events[4].severity, Severity::kWarning);
  EXPECT_THAT(events[4].message, HasSubstr("the mission is PAUSED"));
  EXPECT_EQ(events[4].subject, 43U);
  EXPECT_EQ(monitor.commands().Find(43)->failed_stage, CommandStage::kApplied);
}

TEST(OperationsMonitorTest, ActingOnAnUnknownAlarmNamesTheListedOnesAndChangesNothing) {
  OperationsMonitor monitor;
  Picture p;
  p.robots = {Robot(1, 1, {1, 1}, true)};
  monitor.Observe(p.input(), kT0, kWall0);
  const std::uint64_t seq = monitor.events().last_seq();
  try {
    monitor.Act(99, AlarmAction::kAcknowledge, "alice", 1, kWall0);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_THAT(e.what(), HasSubstr("alarm 99 is not listed; listed alarms: 1"));
  }
  EXPECT_THROW(monitor.Act(1, AlarmAction::kUnshelve, "alice", 1, kWall0), Error);
  EXPECT_THROW(monitor.Act(1, AlarmAction::kAcknowledge, "", 1, kWall0), Error);
  EXPECT_EQ(monitor.events().last_seq(), seq);
  EXPECT_FALSE(monitor.alarms().front().acknowledged);
}

TEST(OperationsMonitorTest, AShelvedAlarmUnshelvesItselfWhenTheTimeRunsOut) {
  OperationsParams params;
  params.shelve_s = 60;
  OperationsMonitor monitor(params);
  Picture p;
  p.robots = {Robot(1, 1, {1, 1}, true)};
  monitor.Observe(p.input(), kT0, kWall0);
  const Alarm shelved = monitor.Act(1, AlarmAction::kShelve, "carol", 1, kWall0);
  EXPECT_EQ(shelved.shelved_until_ns, kWall0 + 60'000'000'000);
  monitor.Observe(p.input(), kT0, kWall0 + 59'000'000'000);
  EXPECT_NE(monitor.alarms().front().shelved_until_ns, 0);
  monitor.Observe(p.input(), kT0, kWall0 + 60'000'000'000);
  EXPECT_EQ(monitor.alarms().front().shelved_until_ns, 0);
  EXPECT_TRUE(HasEvent(monitor, "alarm_unshelved"));
}

TEST(OperationsMonitorTest, AnAlarmStormIsBoundedAndCounted) {
  OperationsParams params;
  params.max_alarms = 3;
  OperationsMonitor monitor(params);
  Picture p;
  for (std::uint32_t id = 1; id <= 10; ++id) p.robots.push_back(Robot(id, 1, {1, 1}, true));
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_EQ(monitor.alarms().size(), 3U);
  EXPECT_EQ(monitor.alarms_suppressed(), 7U);
}

std::vector<MissionEvent> EventsOfKind(const OperationsMonitor& monitor, const std::string& kind) {
  std::vector<MissionEvent> out;
  for (const auto& e : monitor.events().Since(0, 1000)) {
    if (e.kind == kind) out.push_back(e);
  }
  return out;
}

TEST(OperationsMonitorTest, AWatchedShardWhoseWriterDiesIsMissingOnceAndBackOnceWithOneCriticalAlarm) {
  OperationsMonitor monitor;
  Picture p;
  p.watched = WatchedShard{.index = 1, .count = 2, .heard = true, .alive = true};
  monitor.Observe(p.input(), kT0, kWall0);
  EXPECT_TRUE(monitor.alarms().empty());

  p.watched->alive = false;
  for (int i = 0; i < 3; ++i) monitor.Observe(p.input(), kT0 + std::chrono::seconds(i), kWall0);
  const auto missing = EventsOfKind(monitor, "shard_missing");
  ASSERT_EQ(missing.size(), 1U);
  EXPECT_EQ(missing.front().severity, Severity::kCritical);
  EXPECT_EQ(missing.front().subject, 1U);
  EXPECT_THAT(missing.front().message, HasSubstr("shard 1 of 2 missing: its status writer is not alive"));
  ASSERT_EQ(monitor.alarms().size(), 1U);
  const Alarm alarm = monitor.alarms().front();
  EXPECT_EQ(alarm.kind, AlarmKind::kShardNotHeard);
  EXPECT_EQ(ToString(alarm.kind), "shard_not_heard");
  EXPECT_EQ(alarm.severity, Severity::kCritical);
  EXPECT_EQ(alarm.subject, 1U);
  EXPECT_THAT(alarm.text, HasSubstr("shard 1 of 2 not heard"));
  EXPECT_EQ(monitor.active_count(AlarmKind::kShardNotHeard), 1U);

  // Its restarted process writes again: back, and the alarm clears (listed until acknowledged).
  p.watched->alive = true;
  monitor.Observe(p.input(), kT0 + std::chrono::seconds(5), kWall0);
  monitor.Observe(p.input(), kT0 + std::chrono::seconds(6), kWall0);
  const auto back = EventsOfKind(monitor, "shard_back");
  ASSERT_EQ(back.size(), 1U);
  EXPECT_EQ(back.front().subject, 1U);
  EXPECT_EQ(back.front().severity, Severity::kInfo);
  EXPECT_EQ(EventsOfKind(monitor, "shard_missing").size(), 1U);
  ASSERT_EQ(monitor.alarms().size(), 1U);
  EXPECT_FALSE(monitor.alarms().front().active);
  EXPECT_EQ(monitor.active_count(AlarmKind::kShardNotHeard), 0U);
  monitor.Act(alarm.id, AlarmAction::kAcknowledge, "alice", 6, kWall0);
  EXPECT_TRUE(monitor.alarms().empty());
}

TEST(OperationsMonitorTest, AWatchedShardNeverHeardIsMissingOnlyAfterTheGraceTime) {
  OperationsParams params;
  params.shard_grace_s = 10.0;
  OperationsMonitor monitor(params);
  Picture p;
  p.watched = WatchedShard{.index = 0, .count = 3, .heard = false, .alive = false};
  monitor.Observe(p.input(), kT0, kWall0);
  monitor.Observe(p.input(), kT0 + std::chrono::milliseconds(9900), kWall0);
  EXPECT_FALSE(HasEvent(monitor, "shard_missing"));
  EXPECT_TRUE(monitor.alarms().empty());
  monitor.Observe(p.input(), kT0 + std::chrono::seconds(10), kWall0);
  const auto missing = EventsOfKind(monitor, "shard_missing");
  ASSERT_EQ(missing.size(), 1U);
  EXPECT_EQ(missing.front().subject, 0U);
  EXPECT_THAT(missing.front().message, HasSubstr("shard 0 of 3 missing: no status of it within 10 s"));
  EXPECT_EQ(monitor.active_count(AlarmKind::kShardNotHeard), 1U);
}

TEST(OperationsMonitorTest, AWatchedShardHeardWithinTheGraceTimeIsNotNews) {
  OperationsMonitor monitor;
  Picture p;
  p.watched = WatchedShard{.index = 1, .count = 2, .heard = false, .alive = false};
  monitor.Observe(p.input(), kT0, kWall0);
  p.watched = WatchedShard{.index = 1, .count = 2, .heard = true, .alive = true};
  monitor.Observe(p.input(), kT0 + std::chrono::seconds(2), kWall0);
  monitor.Observe(p.input(), kT0 + std::chrono::seconds(60), kWall0);
  EXPECT_FALSE(HasEvent(monitor, "shard_missing"));
  EXPECT_FALSE(HasEvent(monitor, "shard_back"));
  EXPECT_TRUE(monitor.alarms().empty());
}

TEST(OperationsMonitorTest, ATwinThatIsNotShardedWatchesNoShard) {
  OperationsMonitor monitor;
  Picture p;
  monitor.Observe(p.input(), kT0, kWall0);
  monitor.Observe(p.input(), kT0 + std::chrono::hours(1), kWall0);
  EXPECT_FALSE(HasEvent(monitor, "shard_missing"));
  EXPECT_EQ(monitor.active_count(AlarmKind::kShardNotHeard), 0U);
}

TEST(OperationsMonitorTest, AShardGoneTwiceRaisesASecondAlarmWithANewId) {
  OperationsMonitor monitor(OperationsParams{.first_alarm_id = 1'000'000'001});
  Picture p;
  p.watched = WatchedShard{.index = 0, .count = 2, .heard = true, .alive = true};
  std::vector<std::uint64_t> ids;
  for (int round = 0; round < 2; ++round) {
    p.watched->alive = false;
    monitor.Observe(p.input(), kT0, kWall0);
    ids.push_back(monitor.alarms().back().id);
    p.watched->alive = true;
    monitor.Observe(p.input(), kT0, kWall0);
    monitor.Act(ids.back(), AlarmAction::kAcknowledge, "bob", 1, kWall0);
  }
  EXPECT_EQ(ids, (std::vector<std::uint64_t>{1'000'000'001, 1'000'000'002}));
  EXPECT_EQ(EventsOfKind(monitor, "shard_missing").size(), 2U);
  EXPECT_EQ(EventsOfKind(monitor, "shard_back").size(), 2U);
}

TEST(OperationsMonitorTest, RefusesAParameterOutOfRangeNamingIt) {
  OperationsParams params;
  params.stall_s = -1;
  try {
    OperationsMonitor monitor(params);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("OperationsParams.stall_s = -1 is not valid; expected a finite number > 0"));
  }
  params = {};
  params.shard_grace_s = 0;
  try {
    OperationsMonitor monitor(params);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("OperationsParams.shard_grace_s = 0 is not valid; expected a finite number > 0"));
  }
}

}  // namespace
}  // namespace swarmtwin
