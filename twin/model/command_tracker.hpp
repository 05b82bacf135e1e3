#pragma once
/// Verified commands (as Yamcs verifies them): every operator command the twin reads gets a
/// progress record whose stages are stamped as they pass —
///   received -> authorized -> applied -> acknowledged -> complete
/// — or that fails at a stage with the reason (not an operator; the phase does not allow it), or
/// times out at "acknowledged" naming the robots that did not show the command in their state.
/// "Acknowledged" means every robot that was live (not LOST, not DONE) when the command was applied
/// sent a state, after that moment, that shows it: PAUSED for pause, running again (neither PAUSED
/// nor DONE) for resume and start, DONE for abort. A robot going LOST meanwhile still counts as
/// missing: the operator learns which robot did not stop.
///
/// Times: `now` is the steady clock (the timeout; robots' last_heard), `wall_ns` the system
/// clock in ns since the Unix epoch and `mission_s` the mission time (the stamps). The command id
/// is the issuer's (MissionCommand.command_id); a command read twice (a replayed history) is
/// tracked once. Thread-compatible, not thread-safe.

#include "twin/model/robot_registry.hpp"
#include "twin/model/twin_model.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin {

enum class CommandStage : int { kReceived = 0, kAuthorized = 1, kApplied = 2, kAcknowledged = 3, kComplete = 4 };
inline constexpr std::size_t kCommandStageCount = 5;
std::string_view ToString(CommandStage stage);  ///< "received", "authorized", ...

enum class CommandOutcome : int { kPending = 0, kComplete = 1, kFailed = 2, kTimedOut = 3 };
std::string_view ToString(CommandOutcome outcome);  ///< "pending", "complete", "failed", "timed_out"

struct CommandProgress {
  std::uint64_t id{0};
  MissionCommandKind kind{MissionCommandKind::kStart};
  std::string issued_by;
  CommandOutcome outcome{CommandOutcome::kPending};
  std::array<std::int64_t, kCommandStageCount> stage_wall_ns{};  ///< 0: not reached
  std::array<double, kCommandStageCount> stage_mission_s{};
  CommandStage failed_stage{CommandStage::kReceived};  ///< of a failed or timed-out command
  std::string reason;                                   ///< why it failed or timed out
  std::vector<std::uint64_t> expected;                  ///< robots live when applied, by id
  std::vector<std::uint64_t> waiting;                   ///< of expected, not acknowledged yet
  std::uint64_t version{0};                             ///< the tracker's version of its last change
  SteadyTime applied_at{};

  bool reached(CommandStage stage) const { return stage_wall_ns[static_cast<std::size_t>(stage)] != 0; }
};

struct CommandTrackerParams {
  double acknowledge_timeout_s{15.0};  ///< wall seconds the robots have to show a command
  std::size_t history{256};            ///< commands kept (the latest)
};

class CommandTracker {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) naming the field for a timeout <= 0 or a history of 0.
  explicit CommandTracker(CommandTrackerParams params = {});

  /// A command the twin read and the model's answer (`result`), or the authorization's refusal
  /// (`refused`; then `result` is ignored). Returns the progress, or nullptr for a command id
  /// already tracked (nothing changes then).
  const CommandProgress* Handled(const MissionCommandRecord& command, std::string_view issued_by,
                                 const std::optional<std::string>& refused, const CommandResult& result,
                                 const std::vector<RobotView>& robots, SteadyTime now, double mission_s,
                                 std::int64_t wall_ns);
  /// Advances the pending commands by the robots' states; returns those whose outcome changed.
  std::vector<CommandProgress> Observe(const std::vector<RobotView>& robots, SteadyTime now, double mission_s,
                                       std::int64_t wall_ns);

  /// The kept commands, newest first, at most `max`.
  std::vector<CommandProgress> Recent(std::size_t max) const;
  const CommandProgress* Find(std::uint64_t id) const;
  /// Commands that changed after `version`, oldest change first (for publishing).
  std::vector<CommandProgress> ChangedSince(std::uint64_t version) const;
  std::uint64_t version() const { return version_; }

 private:
  CommandProgress* Mutable(std::uint64_t id);
  void Stamp(CommandProgress& progress, CommandStage stage, double mission_s, std::int64_t wall_ns);

  CommandTrackerParams params_;
  std::deque<CommandProgress> commands_;  // oldest first
  std::uint64_t version_{0};
};

}  // namespace swarmtwin
