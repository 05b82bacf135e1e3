#include "twin/model/operations.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <cmath>
#include <set>

namespace swarmtwin {

namespace {

void RequirePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    ThrowInvalidArgument(std::string("OperationsMonitor: OperationsParams.") + field + " = " + FormatNumber(value) +
                         " is not valid; expected a finite number > 0");
  }
}

OperationsParams Validated(OperationsParams params) {
  if (params.event_capacity == 0) {
    ThrowInvalidArgument("OperationsMonitor: OperationsParams.event_capacity = 0 is not valid; expected at least 1");
  }
  if (params.max_alarms == 0) {
    ThrowInvalidArgument("OperationsMonitor: OperationsParams.max_alarms = 0 is not valid; expected at least 1");
  }
  RequirePositive("stuck_s", params.stuck_s);
  RequirePositive("stuck_distance_m", params.stuck_distance_m);
  RequirePositive("stall_s", params.stall_s);
  RequirePositive("stall_rise", params.stall_rise);
  RequirePositive("rejection_rate_per_s", params.rejection_rate_per_s);
  RequirePositive("rejection_window_s", params.rejection_window_s);
  RequirePositive("rejection_event_interval_s", params.rejection_event_interval_s);
  RequirePositive("shelve_s", params.shelve_s);
  RequirePositive("shard_grace_s", params.shard_grace_s);
  ValidateShard(params.shard, "OperationsMonitor: OperationsParams.shard");
  return params;
}

std::chrono::steady_clock::duration Seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

std::string Robot(std::uint64_t id) { return "robot " + std::to_string(id); }

std::string_view CommandName(MissionCommandKind kind) {
  switch (kind) {
    case MissionCommandKind::kStart: return "start";
    case MissionCommandKind::kPause: return "pause";
    case MissionCommandKind::kResume: return "resume";
    case MissionCommandKind::kAbort: return "abort";
  }
  return "unknown";
}

// A robot is expected to move unless it is held, finished, or the mission does not run.
bool ShouldMove(const RobotView& robot, MissionPhase phase) {
  const ControlState state = robot.state.control_state;
  return phase == MissionPhase::kRunning && state != ControlState::kPaused && state != ControlState::kDone;
}

}  // namespace

std::string_view ToString(AlarmKind kind) {
  switch (kind) {
    case AlarmKind::kRobotLost: return "robot_lost";
    case AlarmKind::kRobotStuck: return "robot_stuck";
    case AlarmKind::kCoverageStalled: return "coverage_stalled";
    case AlarmKind::kRejectionRate: return "rejection_rate";
    case AlarmKind::kCheckpointFailing: return "checkpoint_failing";
    case AlarmKind::kShardNotHeard: return "shard_not_heard";
  }
  return "unknown";
}

Severity SeverityOf(AlarmKind kind) {
  switch (kind) {
    case AlarmKind::kRobotLost: return Severity::kCritical;
    case AlarmKind::kRobotStuck: return Severity::kWarning;
    case AlarmKind::kCoverageStalled: return Severity::kWatch;
    case AlarmKind::kRejectionRate: return Severity::kWarning;
    case AlarmKind::kCheckpointFailing: return Severity::kCritical;
    case AlarmKind::kShardNotHeard: return Severity::kCritical;
  }
  return Severity::kCritical;
}

std::string_view ToString(AlarmAction action) {
  switch (action) {
    case AlarmAction::kAcknowledge: return "acknowledge";
    case AlarmAction::kShelve: return "shelve";
    case AlarmAction::kUnshelve: return "unshelve";
  }
  return "unknown";
}

OperationsMonitor::OperationsMonitor(OperationsParams params)
    : params_(Validated(params)),
      events_(params_.event_capacity),
      commands_(params_.commands),
      next_alarm_id_(params_.first_alarm_id) {}

void OperationsMonitor::Emit(Severity severity, std::string kind, std::uint64_t subject, std::string message) {
  events_.Append(mission_s_, wall_ns_, severity, std::move(kind), subject, std::move(message));
}

void OperationsMonitor::Note(Severity severity, std::string kind, std::uint64_t subject, std::string message,
                             double mission_time_s, std::int64_t wall_ns) {
  mission_s_ = mission_time_s;
  wall_ns_ = wall_ns;
  Emit(severity, std::move(kind), subject, std::move(message));
}

void OperationsMonitor::Observe(const OperationsInput& input, SteadyTime now, std::int64_t wall_ns) {
  mission_s_ = input.status.elapsed_s;
  wall_ns_ = wall_ns;
  if (OwnsMission()) ObservePhase(input.status);
  ObserveRobots(input);
  if (OwnsMission()) ObserveSources(input.sources);
  ObservePersistence(input);
  if (OwnsMission()) ObserveRejections(input.status, now);
  ObserveCoverage(input.status);
  ObserveShard(input.watched, now);
  for (const CommandProgress& p : commands_.Observe(input.robots, now, mission_s_, wall_ns)) CommandFinished(p);
  // Shelving ends by itself.
  for (auto& [id, alarm] : alarms_) {
    if (alarm.shelved_until_ns != 0 && wall_ns >= alarm.shelved_until_ns) {
      alarm.shelved_until_ns = 0;
      ++alarms_version_;
      Emit(alarm.severity, "alarm_unshelved", id, "alarm " + std::to_string(id) + " (" + std::string(ToString(alarm.kind)) +
                                                      ") unshelved: the shelving time ran out");
    }
  }
  first_ = false;
}

void OperationsMonitor::ObservePhase(const MissionStatus& status) {
  if (status.phase != phase_) {
    const Severity severity = status.phase == MissionPhase::kAborted ? Severity::kWarning : Severity::kInfo;
    Emit(severity, "phase", 0,
         "mission " + std::string(ToString(phase_)) + " -> " + std::string(ToString(status.phase)));
    phase_ = status.phase;
  }
  if (status.time_complete_s && !threshold_reached_) {
    threshold_reached_ = true;
    Emit(Severity::kInfo, "threshold_reached", 0,
         "coverage reached " + FormatNumber(100.0 * status.completion_coverage) + " % at mission time " +
             FormatNumber(*status.time_complete_s) + " s");
  }
}

void OperationsMonitor::ObserveRobots(const OperationsInput& input) {
  for (const RobotView& robot : input.robots) {
    const std::uint64_t id = robot.state.robot_id.value();
    if (!OwnsRobot(id)) continue;
    auto [it, is_new] = robots_.try_emplace(id);
    RobotTrack& track = it->second;
    if (is_new) {
      track = {.lost = robot.lost,
               .incarnation = robot.state.incarnation,
               .moved_from = robot.state.uv_S,
               .moved_at_s = robot.state.mission_time_s};
      // A twin restored from a checkpoint knows its robots before hearing them: not news.
      if (!first_) Emit(Severity::kInfo, "robot_joined", id, Robot(id) + " joined the mission");
    } else {
      if (robot.lost && !track.lost) {
        Emit(Severity::kCritical, "robot_lost", id, Robot(id) + " LOST: not heard within the lease");
      } else if (!robot.lost && track.lost) {
        Emit(Severity::kInfo, "robot_returned", id, Robot(id) + " heard again");
      }
      if (robot.state.incarnation != track.incarnation && track.incarnation != 0) {
        Emit(Severity::kWarning, "robot_restarted", id, Robot(id) + " restarted (a new process)");
      }
      track.lost = robot.lost;
      track.incarnation = robot.state.incarnation;
      if ((robot.state.uv_S - track.moved_from).norm() >= params_.stuck_distance_m ||
          !ShouldMove(robot, input.status.phase)) {
        track.moved_from = robot.state.uv_S;
        track.moved_at_s = robot.state.mission_time_s;
      }
    }
    Condition(AlarmKind::kRobotLost, id, robot.lost, Robot(id) + " is LOST: not heard within the lease");
    const double still_s = robot.state.mission_time_s - track.moved_at_s;
    Condition(AlarmKind::kRobotStuck, id, !robot.lost && ShouldMove(robot, input.status.phase) && still_s >= params_.stuck_s,
              Robot(id) + " stuck: moved less than " + FormatNumber(100.0 * params_.stuck_distance_m) + " cm in " +
                  FormatNumber(still_s) + " s of mission time");
  }
}

void OperationsMonitor::ObserveSources(const std::vector<ConfirmedSource>& sources) {
  for (const ConfirmedSource& source : sources) {
    const std::uint64_t id = source.id.value();
    auto [it, is_new] = sources_.try_emplace(id, SourceTrack{source.uv_S});
    if (is_new) {
      if (!first_) {
        Emit(Severity::kInfo, "source_confirmed", id,
             "source " + std::to_string(id) + " confirmed at (" + FormatNumber(source.uv_S.x()) + ", " +
                 FormatNumber(source.uv_S.y()) + ") m, ±" + FormatNumber(source.uncertainty_m) + " m");
      }
    } else if (it->second.uv_S != source.uv_S) {
      Emit(Severity::kInfo, "source_refined", id,
           "source " + std::to_string(id) + " refined to (" + FormatNumber(source.uv_S.x()) + ", " +
               FormatNumber(source.uv_S.y()) + ") m, moved " + FormatNumber((source.uv_S - it->second.uv_S).norm()) +
               " m");
      it->second.uv_S = source.uv_S;
    }
  }
}

void OperationsMonitor::ObservePersistence(const OperationsInput& input) {
  const bool failing = !input.persistence_error.empty();
  if (failing && input.checkpoint_failures > checkpoint_failures_ && !persistence_failing_) {
    Emit(Severity::kCritical, "checkpoint_failed", 0, "checkpoint failed: " + std::string(input.persistence_error));
  } else if (!failing && persistence_failing_) {
    Emit(Severity::kInfo, "checkpoint_recovered", 0, "checkpoints succeed again");
  }
  persistence_failing_ = failing;
  checkpoint_failures_ = input.checkpoint_failures;
  Condition(AlarmKind::kCheckpointFailing, 0, failing, "checkpoints failing: " + std::string(input.persistence_error));
}

void OperationsMonitor::ObserveRejections(const MissionStatus& status, SteadyTime now) {
  // One summary event per reason per interval, however many records were rejected.
  for (std::size_t r = 0; r < kRejectReasonCount; ++r) {
    const std::uint64_t total = status.ingest.rejected_by_reason[r];
    if (total <= rejected_seen_[r]) continue;
    if (!first_ && now - rejected_event_at_[r] < Seconds(params_.rejection_event_interval_s)) continue;
    Emit(Severity::kWarning, "records_rejected", r,
         std::to_string(total - rejected_seen_[r]) + " records rejected (" +
             std::string(ToString(static_cast<RejectReason>(r))) + "), " + std::to_string(total) + " in all");
    rejected_seen_[r] = total;
    rejected_event_at_[r] = now;
  }
  const std::uint64_t total = status.ingest.rejected_total();
  rejected_window_.emplace_back(now, total);
  while (rejected_window_.size() > 1 && now - rejected_window_.front().first > Seconds(params_.rejection_window_s)) {
    rejected_window_.pop_front();
  }
  const double span_s = std::chrono::duration<double>(now - rejected_window_.front().first).count();
  const double rate = static_cast<double>(total - rejected_window_.front().second) / params_.rejection_window_s;
  // Judged on a full window only: a start-up burst of ten records is not a rate.
  Condition(AlarmKind::kRejectionRate, 0, span_s >= 0.5 * params_.rejection_window_s && rate > params_.rejection_rate_per_s,
            "records rejected at " + FormatNumber(rate) + "/s over " + FormatNumber(params_.rejection_window_s) +
                " s (limit " + FormatNumber(params_.rejection_rate_per_s) + "/s)");
}

void OperationsMonitor::ObserveCoverage(const MissionStatus& status) {
  if (status.coverage_fraction >= coverage_best_ + params_.stall_rise || status.phase != MissionPhase::kRunning) {
    coverage_best_ = std::max(coverage_best_, status.coverage_fraction);
    coverage_rose_at_s_ = status.elapsed_s;
  }
  const double flat_s = status.elapsed_s - coverage_rose_at_s_;
  Condition(AlarmKind::kCoverageStalled, 0, status.phase == MissionPhase::kRunning && flat_s >= params_.stall_s,
            "coverage not rising: " + FormatNumber(100.0 * status.coverage_fraction) + " % for " + FormatNumber(flat_s) +
                " s of mission time");
}

void OperationsMonitor::ObserveShard(const std::optional<WatchedShard>& watched, SteadyTime now) {
  if (!watched) return;
  if (!shard_watched_since_) shard_watched_since_ = now;
  const bool missing = watched->heard ? !watched->alive : now - *shard_watched_since_ >= Seconds(params_.shard_grace_s);
  const std::uint64_t subject = static_cast<std::uint64_t>(watched->index);
  const std::string name = "shard " + std::to_string(watched->index) + " of " + std::to_string(watched->count);
  const std::string why = watched->heard ? "its status writer is not alive (its process or host stopped, or it "
                                           "wrote no status within its lease)"
                                         : "no status of it within " + FormatNumber(params_.shard_grace_s) +
                                               " s of this shard's start";
  if (missing && !shard_missing_) {
    Emit(Severity::kCritical, "shard_missing", subject,
         name + " missing: " + why + "; its cells are not in the mission's totals");
  } else if (!missing && shard_missing_) {
    Emit(Severity::kInfo, "shard_back", subject, name + " back: its status is heard again");
  }
  shard_missing_ = missing;
  Condition(AlarmKind::kShardNotHeard, subject, missing, name + " not heard: " + why);
}

void OperationsMonitor::Condition(AlarmKind kind, std::uint64_t subject, bool holds, const std::string& text) {
  const AlarmKey key{kind, subject};
  const auto open = open_.find(key);
  if (holds && open == open_.end()) {
    if (alarms_.size() >= params_.max_alarms) {
      ++alarms_suppressed_;
      return;
    }
    const std::uint64_t id = next_alarm_id_++;
    Alarm alarm{.id = id,
                .kind = kind,
                .severity = SeverityOf(kind),
                .subject = subject,
                .text = text.substr(0, kMaxEventText),
                .raised_mission_s = mission_s_,
                .raised_wall_ns = wall_ns_};
    alarms_.emplace(id, alarm);
    open_.emplace(key, id);
    ++alarms_version_;
    Emit(alarm.severity, "alarm_raised", id, "alarm " + std::to_string(id) + " raised (" + std::string(ToString(kind)) + "): " + text);
  } else if (!holds && open != open_.end()) {
    Alarm& alarm = alarms_.at(open->second);
    alarm.active = false;
    alarm.cleared_mission_s = mission_s_;
    open_.erase(open);
    ++alarms_version_;
    Emit(Severity::kInfo, "alarm_cleared", alarm.id,
         "alarm " + std::to_string(alarm.id) + " (" + std::string(ToString(kind)) + ") cleared" +
             (alarm.acknowledged ? "" : "; it stays listed until acknowledged"));
    CloseFinished();
  }
}

void OperationsMonitor::CloseFinished() {
  for (auto it = alarms_.begin(); it != alarms_.end();) {
    if (!it->second.active && it->second.acknowledged) {
      it = alarms_.erase(it);
      ++alarms_version_;
    } else {
      ++it;
    }
  }
}

void OperationsMonitor::CommandHandled(const MissionCommandRecord& command, std::string_view issued_by,
                                       const std::optional<std::string>& refused, const CommandResult& result,
                                       const std::vector<RobotView>& robots, SteadyTime now, double mission_time_s,
                                       std::int64_t wall_ns) {
  mission_s_ = mission_time_s;
  wall_ns_ = wall_ns;
  const std::string name(CommandName(command.kind));
  const std::string who = issued_by.empty() ? std::string("an unnamed operator") : std::string(issued_by);
  const CommandProgress* progress = commands_.Handled(command, who, refused, result, robots, now, mission_time_s, wall_ns);
  if (progress == nullptr) return;  // read before (a replayed history)
  Emit(Severity::kInfo, "command_received", command.seq, name + " command " + std::to_string(command.seq) + " from " + who);
  if (refused) {
    Emit(Severity::kWarning, "command_refused", command.seq,
         name + " command " + std::to_string(command.seq) + " refused: " + *refused);
  } else if (result.applied) {
    Emit(Severity::kInfo, "command_applied", command.seq, name + " command " + std::to_string(command.seq) + " applied: " + result.message);
  } else {
    Emit(Severity::kWarning, "command_refused", command.seq,
         name + " command " + std::to_string(command.seq) + " refused: " + result.message);
  }
  if (progress->outcome != CommandOutcome::kPending) CommandFinished(*progress);
}

void OperationsMonitor::CommandFinished(const CommandProgress& p) {
  const std::string head = std::string(CommandName(p.kind)) + " command " + std::to_string(p.id) + " ";
  switch (p.outcome) {
    case CommandOutcome::kComplete:
      Emit(Severity::kInfo, "command_complete", p.id,
           head + "complete: acknowledged by " + std::to_string(p.expected.size()) + " robot(s)");
      break;
    case CommandOutcome::kTimedOut:
      Emit(Severity::kWarning, "command_timed_out", p.id, head + "timed out: " + p.reason);
      break;
    case CommandOutcome::kFailed:
    case CommandOutcome::kPending:
      break;  // a refusal is its own event (command_refused)
  }
}

Alarm OperationsMonitor::Act(std::uint64_t alarm_id, AlarmAction action, std::string_view who, double mission_time_s,
                             std::int64_t wall_ns) {
  const auto it = alarms_.find(alarm_id);
  if (it == alarms_.end()) {
    std::string listed;
    for (const auto& [id, alarm] : alarms_) listed += (listed.empty() ? "" : ", ") + std::to_string(id);
    throw Error(ErrorCode::kNotFound, "alarm " + std::to_string(alarm_id) + " is not listed; listed alarms: " +
                                          (listed.empty() ? std::string("none") : listed));
  }
  if (who.empty()) {
    ThrowInvalidArgument("alarm " + std::to_string(alarm_id) + ": " + std::string(ToString(action)) +
                         " needs the operator's name; expected a non-empty name");
  }
  Alarm& alarm = it->second;
  if (action == AlarmAction::kUnshelve && alarm.shelved_until_ns == 0) {
    ThrowInvalidArgument("alarm " + std::to_string(alarm_id) + " is not shelved; unshelve applies to a shelved alarm");
  }
  mission_s_ = mission_time_s;
  wall_ns_ = wall_ns;
  const std::string head = "alarm " + std::to_string(alarm_id) + " (" + std::string(ToString(alarm.kind)) + ") ";
  switch (action) {
    case AlarmAction::kAcknowledge:
      alarm.acknowledged = true;
      alarm.acknowledged_by = std::string(who).substr(0, 63);
      Emit(Severity::kInfo, "alarm_acknowledged", alarm_id, head + "acknowledged by " + alarm.acknowledged_by);
      break;
    case AlarmAction::kShelve:
      alarm.shelved_until_ns = wall_ns + static_cast<std::int64_t>(params_.shelve_s * 1e9);
      Emit(Severity::kInfo, "alarm_shelved", alarm_id,
           head + "shelved for " + FormatNumber(params_.shelve_s) + " s by " + std::string(who));
      break;
    case AlarmAction::kUnshelve:
      alarm.shelved_until_ns = 0;
      Emit(Severity::kInfo, "alarm_unshelved", alarm_id, head + "unshelved by " + std::string(who));
      break;
  }
  ++alarms_version_;
  const Alarm after = alarm;
  CloseFinished();
  return after;
}

std::vector<Alarm> OperationsMonitor::alarms() const {
  std::vector<Alarm> out;
  out.reserve(alarms_.size());
  for (const auto& [id, alarm] : alarms_) out.push_back(alarm);
  return out;
}

std::size_t OperationsMonitor::active_count(AlarmKind kind) const {
  std::size_t n = 0;
  for (const auto& [id, alarm] : alarms_) n += alarm.kind == kind && alarm.active ? 1 : 0;
  return n;
}

}  // namespace swarmtwin
