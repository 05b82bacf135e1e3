#include "services/controller/sweep.hpp"

#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

// Whether a step along d_S from uv_S heads towards a wall or obstacle nearer than range_m.
bool TowardsBoundary(const Surface& surface, const Uv& uv_S, const Uv& d_S, double range_m) {
  const auto towards = [&](const Uv& point_S) {
    const Uv to_S = surface.Displacement(uv_S, point_S);
    return to_S.norm() < range_m && d_S.dot(to_S) > 0.0;
  };
  if (towards(surface.NearestWallPoint(uv_S))) return true;
  for (const RectUv& obstacle : surface.obstacles()) {
    if (towards(obstacle.NearestPoint(uv_S))) return true;
  }
  return false;
}

}  // namespace

RightOfWayOutcome ApplyRightOfWay(const Surface& surface, const Uv& uv_S, const Uv& velocity_S,
                                  const std::vector<NearbyRobot>& robots, int waited_steps,
                                  const RightOfWayParams& params) {
  RightOfWayOutcome outcome{velocity_S, false, false};
  const double speed = velocity_S.norm();
  if (!(speed > 0.0)) return outcome;
  const double cos_cone = std::cos(params.cone_rad);
  for (const NearbyRobot& robot : robots) {
    const Uv d_S = surface.Displacement(uv_S, robot.uv_S);
    const double distance = d_S.norm();
    if (distance >= params.distance_m || distance == 0.0) continue;
    const Uv e_S = d_S / distance;
    const Uv& v_S = outcome.velocity_S;
    const double along = v_S.dot(e_S);
    if (along <= v_S.norm() * cos_cone) continue;  // not heading towards it
    if (robot.has_priority && waited_steps < params.max_wait_steps) {
      return RightOfWayOutcome{Uv::Zero(), true, true};
    }
    Uv slide_S = v_S - along * e_S;
    // Head-on, nothing is left of the step: keep to the right (both robots do, so they pass).
    if (slide_S.norm() < 0.3 * speed) slide_S = speed * Uv(e_S.y(), -e_S.x());
    // A wall or obstacle on that side: pass on the other. Sliding into it, the body stood still
    // beside a robot parked at a wall until that one moved.
    if (TowardsBoundary(surface, uv_S, slide_S, params.distance_m)) slide_S = -slide_S;
    outcome.velocity_S = slide_S;
    outcome.acted = true;
  }
  return outcome;
}

Sweeper::Sweeper(RobotId id, const Surface& surface, const SweepParams& params)
    : id_(id),
      surface_(surface),
      params_(params),
      plan_(surface, params.plan),
      planner_(surface, PathPlannerParams{}) {
}

bool Sweeper::Covered(std::size_t point, const CoverageMap& replica) const {
  if (visited_[point]) return true;
  const std::optional<double> certainty = replica.CertaintyAtUv(plan_.points()[point].uv_S);
  return !certainty || *certainty >= replica.params().covered_threshold;
}

void Sweeper::Rank(const Uv& uv_S, const std::map<RobotId, PeerState>& /*peers*/) {
  std::vector<std::tuple<double, std::uint32_t, RobotId>> keys;
  keys.emplace_back(plan_.points()[plan_.NearestPoint(*first_uv_S_)].s_m, id_.value(), id_);
  for (const auto& [peer_id, first_S] : first_seen_S_) {
    keys.emplace_back(plan_.points()[plan_.NearestPoint(first_S)].s_m, peer_id.value(), peer_id);
  }
  std::sort(keys.begin(), keys.end());
  ranking_.clear();
  for (const auto& key : keys) ranking_.push_back(std::get<2>(key));
  shares_ = plan_.Partition(static_cast<int>(ranking_.size()));
  const std::size_t rank = static_cast<std::size_t>(
      std::find(ranking_.begin(), ranking_.end(), id_) - ranking_.begin());
  share_ = shares_[rank];
  work_.clear();
  for (std::size_t i = share_.first; i < share_.second; ++i) work_.push_back(i);
  if (!work_.empty() && surface_.Distance(uv_S, plan_.points()[work_.front()].uv_S) >
                            surface_.Distance(uv_S, plan_.points()[work_.back()].uv_S)) {
    std::reverse(work_.begin(), work_.end());
  }
  cursor_ = 0;
  steps_on_point_ = 0;
  helping_ = false;
}

bool Sweeper::Help(const Uv& uv_S, const std::map<RobotId, PeerState>& peers,
                   const CoverageMap& replica) {
  std::optional<std::size_t> best_share;
  double best_score = 0.0;
  std::vector<std::size_t> best_points;
  for (std::size_t r = 0; r < shares_.size(); ++r) {
    std::vector<std::size_t> uncovered;
    for (std::size_t i = shares_[r].first; i < shares_[r].second; ++i) {
      if (!Covered(i, replica)) uncovered.push_back(i);
    }
    if (uncovered.empty()) continue;
    // Robots other than the owner already working in this share are helpers.
    int helpers = 0;
    for (const auto& [peer_id, peer] : peers) {
      if (peer_id == ranking_[r]) continue;
      const std::size_t nearest = plan_.NearestPoint(peer.uv_S);
      if (nearest >= shares_[r].first && nearest < shares_[r].second &&
          surface_.Distance(peer.uv_S, plan_.points()[nearest].uv_S) < 0.3) {
        ++helpers;
      }
    }
    const double score = static_cast<double>(uncovered.size()) / (1.0 + helpers);
    if (score > best_score) {
      best_score = score;
      best_share = r;
      best_points = std::move(uncovered);
    }
  }
  if (!best_share) return false;
  const RobotId owner = ranking_[*best_share];
  work_.clear();
  if (owner == id_ || best_points.size() < 4) {
    work_ = best_points;
  } else {
    // Take the half of the remaining points farther from the owner, from its far end inwards.
    const auto peer = peers.find(owner);
    const Uv owner_S = peer != peers.end() ? peer->second.uv_S : uv_S;
    const std::size_t mid = best_points.size() / 2;
    const bool owner_at_front =
        surface_.Distance(owner_S, plan_.points()[best_points.front()].uv_S) <=
        surface_.Distance(owner_S, plan_.points()[best_points.back()].uv_S);
    if (owner_at_front) {
      work_.assign(best_points.begin() + static_cast<std::ptrdiff_t>(mid), best_points.end());
      std::reverse(work_.begin(), work_.end());
    } else {
      work_.assign(best_points.begin(), best_points.begin() + static_cast<std::ptrdiff_t>(mid));
    }
  }
  if (!work_.empty() && surface_.Distance(uv_S, plan_.points()[work_.front()].uv_S) >
                            surface_.Distance(uv_S, plan_.points()[work_.back()].uv_S) + 1.0) {
    // Much nearer the other end: start there (the half is still swept once).
    std::reverse(work_.begin(), work_.end());
  }
  cursor_ = 0;
  steps_on_point_ = 0;
  helping_ = true;
  return true;
}

std::optional<Uv> Sweeper::Aim(const Uv& uv_S, const std::map<RobotId, PeerState>& peers,
                               const CoverageMap& replica) {
  if (plan_.points().empty()) {
    exhausted_ = true;
    return std::nullopt;
  }
  if (visited_.empty()) visited_.assign(plan_.points().size(), false);
  if (!first_uv_S_) first_uv_S_ = uv_S;
  bool new_peer = false;
  for (const auto& [peer_id, peer] : peers) {
    if (first_seen_S_.emplace(peer_id, peer.uv_S).second) new_peer = true;
  }
  if (ranking_.empty() || new_peer) Rank(uv_S, peers);
  while (true) {
    while (cursor_ < work_.size() && Covered(work_[cursor_], replica)) {
      ++cursor_;
      steps_on_point_ = 0;
    }
    if (cursor_ >= work_.size()) {
      if (!Help(uv_S, peers, replica)) {
        exhausted_ = true;
        return std::nullopt;
      }
      continue;
    }
    const std::size_t point = work_[cursor_];
    const Uv& target_S = plan_.points()[point].uv_S;
    if (surface_.Distance(uv_S, target_S) <= params_.arrival_radius_m ||
        steps_on_point_ >= params_.point_timeout_steps) {
      visited_[point] = true;
      ++cursor_;
      steps_on_point_ = 0;
      continue;
    }
    ++steps_on_point_;
    if (surface_.Distance(uv_S, target_S) <= params_.direct_m) return target_S;
    if (!planner_goal_S_ || *planner_goal_S_ != target_S) {
      planner_goal_S_ = target_S;
      if (!planner_.SetGoal(target_S)) {
        visited_[point] = true;
        continue;
      }
    }
    if (!planner_.PathLength(uv_S)) {  // not connected to the robot (walled off)
      visited_[point] = true;
      continue;
    }
    return planner_.NextWaypoint(uv_S).value_or(target_S);
  }
}

}  // namespace swarmtwin
