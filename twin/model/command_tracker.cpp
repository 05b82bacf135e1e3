#include "twin/model/command_tracker.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>

namespace swarmtwin {

namespace {
// Whether a robot's latest state shows the command.
bool Shows(MissionCommandKind kind, ControlState state) {
  switch (kind) {
    case MissionCommandKind::kPause: return state == ControlState::kPaused;
    case MissionCommandKind::kAbort: return state == ControlState::kDone;
    case MissionCommandKind::kStart:
    case MissionCommandKind::kResume: return state != ControlState::kPaused && state != ControlState::kDone;
  }
  return false;
}

std::string RobotList(const std::vector<std::uint64_t>& ids) {
  std::string out;
  for (const auto id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}
}  // namespace

std::string_view ToString(CommandStage stage) {
  switch (stage) {
    case CommandStage::kReceived: return "received";
    case CommandStage::kAuthorized: return "authorized";
    case CommandStage::kApplied: return "applied";
    case CommandStage::kAcknowledged: return "acknowledged";
    case CommandStage::kComplete: return "complete";
  }
  return "unknown";
}

std::string_view ToString(CommandOutcome outcome) {
  switch (outcome) {
    case CommandOutcome::kPending: return "pending";
    case CommandOutcome::kComplete: return "complete";
    case CommandOutcome::kFailed: return "failed";
    case CommandOutcome::kTimedOut: return "timed_out";
  }
  return "unknown";
}

CommandTracker::CommandTracker(CommandTrackerParams params) : params_(params) {
  if (!std::isfinite(params_.acknowledge_timeout_s) || params_.acknowledge_timeout_s <= 0) {
    ThrowInvalidArgument("CommandTracker: CommandTrackerParams.acknowledge_timeout_s = " +
                         FormatNumber(params_.acknowledge_timeout_s) + " is not valid; expected a finite number > 0");
  }
  if (params_.history == 0) {
    ThrowInvalidArgument("CommandTracker: CommandTrackerParams.history = 0 is not valid; expected at least 1");
  }
}

void CommandTracker::Stamp(CommandProgress& progress, CommandStage stage, double mission_s, std::int64_t wall_ns) {
  const auto i = static_cast<std::size_t>(stage);
  progress.stage_wall_ns[i] = wall_ns == 0 ? 1 : wall_ns;  // 0 means "not reached"
  progress.stage_mission_s[i] = mission_s;
}

const CommandProgress* CommandTracker::Handled(const MissionCommandRecord& command, std::string_view issued_by,
                                               const std::optional<std::string>& refused, const CommandResult& result,
                                               const std::vector<RobotView>& robots, SteadyTime now, double mission_s,
                                               std::int64_t wall_ns) {
  if (Find(command.seq) != nullptr) return nullptr;
  CommandProgress p;
  p.id = command.seq;
  p.kind = command.kind;
  p.issued_by = std::string(issued_by);
  Stamp(p, CommandStage::kReceived, mission_s, wall_ns);
  if (refused) {
    p.outcome = CommandOutcome::kFailed;
    p.failed_stage = CommandStage::kAuthorized;
    p.reason = *refused;
  } else {
    Stamp(p, CommandStage::kAuthorized, mission_s, wall_ns);
    if (!result.applied) {
      p.outcome = CommandOutcome::kFailed;
      p.failed_stage = CommandStage::kApplied;
      p.reason = result.message;
    } else {
      Stamp(p, CommandStage::kApplied, mission_s, wall_ns);
      p.applied_at = now;
      for (const RobotView& robot : robots) {
        if (!robot.lost && robot.state.control_state != ControlState::kDone) p.expected.push_back(robot.state.robot_id.value());
      }
      p.waiting = p.expected;
    }
  }
  p.version = ++version_;
  commands_.push_back(std::move(p));
  if (commands_.size() > params_.history) commands_.pop_front();
  // A command no robot has to show (none live) is complete at once.
  Observe(robots, now, mission_s, wall_ns);
  return &commands_.back();
}

std::vector<CommandProgress> CommandTracker::Observe(const std::vector<RobotView>& robots, SteadyTime now,
                                                     double mission_s, std::int64_t wall_ns) {
  std::vector<CommandProgress> changed;
  for (CommandProgress& p : commands_) {
    if (p.outcome != CommandOutcome::kPending) continue;
    const std::size_t before = p.waiting.size();
    std::erase_if(p.waiting, [&](std::uint64_t id) {
      const auto robot = std::find_if(robots.begin(), robots.end(),
                                      [&](const RobotView& r) { return r.state.robot_id.value() == id; });
      return robot != robots.end() && robot->last_heard >= p.applied_at && Shows(p.kind, robot->state.control_state);
    });
    if (p.waiting.empty()) {
      Stamp(p, CommandStage::kAcknowledged, mission_s, wall_ns);
      Stamp(p, CommandStage::kComplete, mission_s, wall_ns);
      p.outcome = CommandOutcome::kComplete;
    } else if (std::chrono::duration<double>(now - p.applied_at).count() >= params_.acknowledge_timeout_s) {
      p.outcome = CommandOutcome::kTimedOut;
      p.failed_stage = CommandStage::kAcknowledged;
      std::vector<std::uint64_t> lost;
      for (const auto id : p.waiting) {
        const auto robot = std::find_if(robots.begin(), robots.end(),
                                        [&](const RobotView& r) { return r.state.robot_id.value() == id; });
        if (robot == robots.end() || robot->lost) lost.push_back(id);
      }
      p.reason = "robot(s) " + RobotList(p.waiting) + " did not acknowledge within " +
                 FormatNumber(params_.acknowledge_timeout_s) + " s" +
                 (lost.empty() ? std::string() : " (LOST: " + RobotList(lost) + ")");
    } else if (p.waiting.size() == before) {
      continue;
    }
    p.version = ++version_;
    if (p.outcome != CommandOutcome::kPending) changed.push_back(p);
  }
  return changed;
}

std::vector<CommandProgress> CommandTracker::Recent(std::size_t max) const {
  std::vector<CommandProgress> out;
  for (auto it = commands_.rbegin(); it != commands_.rend() && out.size() < max; ++it) out.push_back(*it);
  return out;
}

const CommandProgress* CommandTracker::Find(std::uint64_t id) const {
  for (const auto& p : commands_) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

std::vector<CommandProgress> CommandTracker::ChangedSince(std::uint64_t version) const {
  std::vector<CommandProgress> out;
  for (const auto& p : commands_) {
    if (p.version > version) out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.version < b.version; });
  return out;
}

}  // namespace swarmtwin
