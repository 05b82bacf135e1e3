#pragma once
/// Mission operations on the twin: the events of a mission and its alarms, derived from what the
/// twin model already knows. The twin service calls Observe with the model's picture after every
/// change and at least once a second; Observe compares it with the previous picture and appends
/// events (phase changes, the threshold, robots lost / back / restarted, sources confirmed /
/// refined, checkpoints failing / recovered, bursts of rejected records, the watched shard of a
/// sharded twin missing / back) and evaluates the alarm conditions. Commands and operators' alarm actions are reported by the service as they happen.
///
/// Alarms (Yamcs's model): a condition raises an alarm with a severity and a text; the alarm stays
/// listed until its condition has cleared AND an operator has acknowledged it, so a robot lost for
/// a moment is still seen by the next shift. Raising, clearing, acknowledging and shelving are
/// events; acknowledging and shelving name who did them. A shelved alarm is listed as shelved and
/// unshelves itself after AlarmParams::shelve_s. One alarm per condition and subject at a time:
/// a condition that holds again after its alarm closed raises a new alarm with a new id.
///
/// Times: mission times in seconds (MissionStatus::elapsed_s, the robots' mission_time_s); `now`
/// is the steady clock (rates), `wall_ns` the system clock in ns since the Unix epoch (stamps).
/// Thread-compatible, not thread-safe: the service serializes calls.

#include "services/coverage/region_shards.hpp"
#include "twin/model/command_tracker.hpp"
#include "twin/model/mission_events.hpp"
#include "twin/model/robot_registry.hpp"
#include "twin/model/source_registry.hpp"
#include "twin/model/twin_model.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmtwin {

/// Alarm conditions, each with a stable name (ToString) used on the wire and in /metrics.
enum class AlarmKind : int {
  kRobotLost = 0,         ///< critical: a robot not heard within the lease
  kRobotStuck = 1,        ///< warning: a robot not moving while it should
  kCoverageStalled = 2,   ///< watch: coverage not rising while the mission runs
  kRejectionRate = 3,     ///< warning: records rejected faster than a rate
  kCheckpointFailing = 4, ///< critical: the latest checkpoint write failed
  kShardNotHeard = 5,     ///< critical: the shard this shard watches is not alive (WatchedShard)
};
inline constexpr std::size_t kAlarmKindCount = 6;
std::string_view ToString(AlarmKind kind);  ///< "robot_lost", "robot_stuck", ...
Severity SeverityOf(AlarmKind kind);

struct OperationsParams {
  std::size_t event_capacity{1024};     ///< events kept (the latest)
  std::size_t max_alarms{128};          ///< alarms listed at once; beyond, raising is counted only
  double stuck_s{60.0};                 ///< robot mission seconds without moving stuck_distance_m
  double stuck_distance_m{0.02};
  double stall_s{120.0};                ///< mission seconds without coverage rising by stall_rise
  double stall_rise{1e-4};              ///< a rise of the covered fraction that counts
  double rejection_rate_per_s{10.0};    ///< rejected records per wall second, over the window
  double rejection_window_s{10.0};
  double rejection_event_interval_s{10.0};  ///< at most one "records_rejected" event per reason per interval
  double shelve_s{600.0};               ///< how long a shelved alarm stays shelved
  double shard_grace_s{10.0};           ///< wall seconds a watched shard may take to be heard first
  std::uint64_t first_alarm_id{1};      ///< ids count up from it (shards of a twin number apart)
  /// Of a twin sharded by region, this shard (K of M). Every shard takes every robot state, source
  /// report and rejected record (SCALE.md §7), so each shard raising what they show would list it
  /// M times in the mission's merged view. Each is raised by one shard instead: robot R's events
  /// and alarms (joined, lost, returned, restarted; robot_lost, robot_stuck) by shard R mod M,
  /// the mission's phase changes, its sources' events and its rejected records (events and the
  /// rejection-rate alarm) by shard 0. What is a shard's own stays with it: its coverage (the
  /// threshold, coverage_stalled), its checkpoints and the shard it watches.
  ShardId shard{};
  CommandTrackerParams commands;
};

struct Alarm {
  std::uint64_t id{0};
  AlarmKind kind{AlarmKind::kRobotLost};
  Severity severity{Severity::kCritical};
  std::uint64_t subject{0};             ///< the robot id for robot alarms, the shard index for shard_not_heard, else 0
  std::string text;                     ///< what is wrong, in a sentence
  double raised_mission_s{0.0};
  std::int64_t raised_wall_ns{0};
  bool active{true};                    ///< the condition still holds
  std::optional<double> cleared_mission_s;
  bool acknowledged{false};
  std::string acknowledged_by;
  std::int64_t shelved_until_ns{0};     ///< 0: not shelved
};

enum class AlarmAction : int { kAcknowledge = 0, kShelve = 1, kUnshelve = 2 };
std::string_view ToString(AlarmAction action);  ///< "acknowledge", "shelve", "unshelve"

/// What one shard of a twin sharded by region (K of M) sees of the one other shard it watches.
/// Who watches whom is the service's choice, not the monitor's: twin/service has shard K watch
/// (K+1) mod M, so that every shard is watched by exactly one other and its missing / back events
/// and its shard_not_heard alarm appear once in the mission's merged view, raised by a shard that
/// is up while it is down. (Two neighbours down at once: the second is not reported until the
/// first is back; the merged status still names both missing.)
///
/// The monitor's rule: a shard heard before is missing while its status writer is not alive; a
/// shard never heard is missing once OperationsParams::shard_grace_s passed since the monitor
/// first watched it (a twin starting beside its shards must not report them missing while they
/// start and discover each other).
struct WatchedShard {
  int index{0};       ///< the watched shard, 0..count-1
  int count{1};       ///< M
  bool heard{false};  ///< a status of it arrived since this shard started
  bool alive{false};  ///< its status writer is alive now (false if never heard)
};

/// What the operations monitor looks at, besides the model (the service's persistence health;
/// of a sharded twin, the shard it watches).
struct OperationsInput {
  const MissionStatus& status;
  const std::vector<RobotView>& robots;
  const std::vector<ConfirmedSource>& sources;
  std::uint64_t checkpoint_failures{0};
  std::string_view persistence_error;  ///< empty once a checkpoint succeeds
  std::optional<WatchedShard> watched{};  ///< none: a twin that is not sharded
};

class OperationsMonitor {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) naming the field for a parameter out of range.
  explicit OperationsMonitor(OperationsParams params = {});

  /// Derives events from the change since the previous call and evaluates the alarms.
  void Observe(const OperationsInput& input, SteadyTime now, std::int64_t wall_ns);
  /// An operator command as the twin received it, and what the model did with it (`result`), or
  /// why its writer may not command (`refused`): events, and the command's verification.
  void CommandHandled(const MissionCommandRecord& command, std::string_view issued_by,
                      const std::optional<std::string>& refused, const CommandResult& result,
                      const std::vector<RobotView>& robots, SteadyTime now, double mission_time_s, std::int64_t wall_ns);
  /// An operator's action on an alarm. Returns the alarm after it.
  /// @throws swarmtwin::Error (kNotFound) naming the listed ids for an id that is not listed, or
  /// (kInvalidArgument) for an empty `who` or an action that does not apply (unshelving an alarm
  /// that is not shelved); nothing changes then.
  Alarm Act(std::uint64_t alarm_id, AlarmAction action, std::string_view who, double mission_time_s,
            std::int64_t wall_ns);
  /// A free-form event from the service (e.g. a middleware fault), appended as is.
  void Note(Severity severity, std::string kind, std::uint64_t subject, std::string message, double mission_time_s,
            std::int64_t wall_ns);

  const EventLog& events() const { return events_; }
  const CommandTracker& commands() const { return commands_; }
  /// The listed alarms, by id.
  std::vector<Alarm> alarms() const;
  /// Listed alarms whose condition holds, per kind and severity (for /metrics).
  std::size_t active_count(AlarmKind kind) const;
  /// Grows on every change of the alarm list (raise, clear, act, close).
  std::uint64_t alarms_version() const { return alarms_version_; }
  /// Alarms not listed because max_alarms were listed already.
  std::uint64_t alarms_suppressed() const { return alarms_suppressed_; }
  const OperationsParams& params() const { return params_; }

 private:
  using AlarmKey = std::pair<AlarmKind, std::uint64_t>;  // one alarm per condition and subject
  struct RobotTrack {
    bool lost{false};
    std::uint64_t incarnation{0};
    Uv moved_from{Uv::Zero()};
    double moved_at_s{0.0};
  };
  struct SourceTrack {
    Uv uv_S{Uv::Zero()};
  };

  void Emit(Severity severity, std::string kind, std::uint64_t subject, std::string message);
  void ObservePhase(const MissionStatus& status);
  void ObserveRobots(const OperationsInput& input);
  void ObserveSources(const std::vector<ConfirmedSource>& sources);
  void ObservePersistence(const OperationsInput& input);
  void ObserveRejections(const MissionStatus& status, SteadyTime now);
  void ObserveCoverage(const MissionStatus& status);
  void ObserveShard(const std::optional<WatchedShard>& watched, SteadyTime now);
  /// Raises (if `holds` and no alarm is listed for the key) or clears (if it does not hold).
  void Condition(AlarmKind kind, std::uint64_t subject, bool holds, const std::string& text);
  /// OperationsParams::shard's rule: whether this shard raises robot `id`'s events and alarms,
  /// and the mission-wide ones.
  bool OwnsRobot(std::uint64_t id) const { return id % static_cast<std::uint64_t>(params_.shard.count) ==
                                                 static_cast<std::uint64_t>(params_.shard.index); }
  bool OwnsMission() const { return params_.shard.index == 0; }
  void CloseFinished();
  void CommandFinished(const CommandProgress& progress);

  OperationsParams params_;
  EventLog events_;
  CommandTracker commands_;
  // The current evaluation's clocks, for Emit.
  double mission_s_{0.0};
  std::int64_t wall_ns_{0};

  bool first_{true};
  MissionPhase phase_{MissionPhase::kPending};
  bool threshold_reached_{false};
  std::map<std::uint64_t, RobotTrack> robots_;
  std::map<std::uint64_t, SourceTrack> sources_;
  std::uint64_t checkpoint_failures_{0};
  bool persistence_failing_{false};
  std::array<std::uint64_t, kRejectReasonCount> rejected_seen_{};      // totals at the last event
  std::array<SteadyTime, kRejectReasonCount> rejected_event_at_{};
  std::deque<std::pair<SteadyTime, std::uint64_t>> rejected_window_;  // (time, total rejected)
  double coverage_best_{0.0};
  double coverage_rose_at_s_{0.0};
  std::optional<SteadyTime> shard_watched_since_;  // the first Observe with a watched shard
  bool shard_missing_{false};

  std::map<std::uint64_t, Alarm> alarms_;      // listed, by id
  std::map<AlarmKey, std::uint64_t> open_;     // condition + subject -> its listed alarm
  std::uint64_t next_alarm_id_{1};
  std::uint64_t alarms_version_{0};
  std::uint64_t alarms_suppressed_{0};
};

}  // namespace swarmtwin
