#pragma once
/// The mission's event log: what an operations team reads to learn what happened and when (phase
/// changes, robots lost and back, sources confirmed, commands, persistence trouble, alarms).
/// An event carries the mission time (the twin's latest heard, seconds) and the wall time of the
/// twin's host (ns since the Unix epoch, std::chrono::system_clock), a severity, a kind (a stable
/// lower-case name such as "robot_lost") and a one-line message. Events are numbered 1, 2, 3, ...
/// in the order they happened; the log keeps the latest `capacity` of them, so a storm of events
/// costs bounded memory (the evicted ones are counted). Thread-compatible, not thread-safe.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin {

/// How urgent an event or alarm is, lowest first (the levels of Open MCT's and Yamcs's alarms).
enum class Severity : int { kInfo = 0, kWatch = 1, kWarning = 2, kCritical = 3 };
inline constexpr std::size_t kSeverityCount = 4;
std::string_view ToString(Severity severity);  ///< "info", "watch", "warning", "critical"
/// The severity named `name` (as ToString spells it), or nullopt.
std::optional<Severity> SeverityNamed(std::string_view name);

/// The longest event message or alarm text kept, in bytes (the wire bound, idl/twin.idl, less 1).
inline constexpr std::size_t kMaxEventText = 255;

struct MissionEvent {
  std::uint64_t seq{0};             ///< 1, 2, 3, ... in the order the twin saw them
  double mission_time_s{0.0};
  std::int64_t wall_time_ns{0};
  Severity severity{Severity::kInfo};
  std::string kind;                 ///< e.g. "phase", "robot_lost", "command_refused"
  std::uint64_t subject{0};         ///< the robot, source, command or alarm id it is about; 0 none
  std::string message;              ///< at most kMaxEventText bytes
};

class EventLog {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) for a capacity of 0.
  explicit EventLog(std::size_t capacity);

  /// Appends an event (the message is cut to kMaxEventText bytes) and returns it.
  const MissionEvent& Append(double mission_time_s, std::int64_t wall_time_ns, Severity severity,
                             std::string kind, std::uint64_t subject, std::string message);
  /// The kept events with seq > `after_seq`, oldest first, at most `max` of them.
  std::vector<MissionEvent> Since(std::uint64_t after_seq, std::size_t max) const;
  /// The seq of the newest event (0 before the first).
  std::uint64_t last_seq() const { return next_seq_ - 1; }
  /// Events no longer kept because the log was full.
  std::uint64_t evicted() const { return evicted_; }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::deque<MissionEvent> events_;
  std::uint64_t next_seq_{1};
  std::uint64_t evicted_{0};
};

}  // namespace swarmtwin
