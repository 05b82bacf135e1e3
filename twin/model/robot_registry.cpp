#include "twin/model/robot_registry.hpp"

#include "services/common/error.hpp"

#include <string>

namespace swarmtwin {

RobotRegistry::RobotRegistry(RobotRegistryParams params) : params_(params) {
  if (params_.lease <= std::chrono::steady_clock::duration::zero()) {
    throw Error(ErrorCode::kInvalidArgument,
                "RobotRegistry: RobotRegistryParams.lease = " +
                    std::to_string(
                        std::chrono::duration_cast<std::chrono::milliseconds>(params_.lease)
                            .count()) +
                    " ms is not valid; expected > 0");
  }
}

bool RobotRegistry::Update(const RobotStateRecord& state, SteadyTime now) {
  auto [it, inserted] = robots_.try_emplace(state.robot_id);
  RobotView& view = it->second;
  const bool returned = inserted || view.lost;
  view.state = state;
  view.lost = false;
  view.last_heard = now;
  ++view.states_received;
  return returned;
}

bool RobotRegistry::Heard(RobotId robot_id, SteadyTime now) {
  const auto it = robots_.find(robot_id);
  if (it == robots_.end()) return false;
  const bool returned = it->second.lost;
  it->second.lost = false;
  if (now > it->second.last_heard) it->second.last_heard = now;
  return returned;
}

bool RobotRegistry::ExpireLeases(SteadyTime now) {
  bool any = false;
  for (auto& [robot_id, view] : robots_) {
    if (!view.lost && now - view.last_heard > params_.lease) {
      view.lost = true;
      any = true;
    }
  }
  return any;
}

std::vector<RobotView> RobotRegistry::robots() const {
  std::vector<RobotView> out;
  out.reserve(robots_.size());
  for (const auto& [robot_id, view] : robots_) out.push_back(view);
  return out;
}

const RobotView* RobotRegistry::Find(RobotId robot_id) const {
  const auto it = robots_.find(robot_id);
  return it == robots_.end() ? nullptr : &it->second;
}

std::size_t RobotRegistry::alive_count() const { return robots_.size() - lost_count(); }

std::size_t RobotRegistry::lost_count() const {
  std::size_t lost = 0;
  for (const auto& [robot_id, view] : robots_) lost += view.lost ? 1 : 0;
  return lost;
}

std::array<std::size_t, kControlStateCount> RobotRegistry::alive_by_state() const {
  std::array<std::size_t, kControlStateCount> counts{};
  for (const auto& [robot_id, view] : robots_) {
    if (!view.lost) ++counts[static_cast<std::size_t>(view.state.control_state)];
  }
  return counts;
}

SecondsPerState RobotRegistry::seconds_by_state() const {
  SecondsPerState total{};
  for (const auto& [robot_id, view] : robots_) {
    for (std::size_t i = 0; i < kControlStateCount; ++i) total[i] += view.state.seconds_in_state[i];
  }
  return total;
}

std::vector<RobotRegistry::RobotState> RobotRegistry::state() const {
  std::vector<RobotState> out;
  out.reserve(robots_.size());
  for (const auto& [robot_id, view] : robots_) out.push_back({view.state, view.states_received});
  return out;
}

void RobotRegistry::Restore(const std::vector<RobotState>& robots) {
  std::map<RobotId, RobotView> restored;
  for (const RobotState& robot : robots) {
    RobotView view;
    view.state = robot.state;
    view.lost = true;
    view.states_received = robot.states_received;
    if (!restored.emplace(robot.state.robot_id, view).second) {
      throw Error(ErrorCode::kInvalidArgument,
                  "RobotRegistry::Restore: robot " + std::to_string(robot.state.robot_id.value()) +
                      " appears twice; expected each robot once");
    }
  }
  robots_ = std::move(restored);
}

}  // namespace swarmtwin
