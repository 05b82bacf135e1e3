#include "services/controller/path_planner.hpp"

#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kSearchRadiusM = 0.5;

}  // namespace

WavefrontPlanner::WavefrontPlanner(const Surface& surface, const PathPlannerParams& params)
    : surface_(surface), params_(params) {
  nu_ = std::max(1, static_cast<int>(std::ceil(surface_.u_length_m() / params_.cell_m)));
  nv_ = std::max(1, static_cast<int>(std::ceil(surface_.v_length_m() / params_.cell_m)));
  free_.assign(static_cast<std::size_t>(nu_) * nv_, false);
  for (int iv = 0; iv < nv_; ++iv) {
    for (int iu = 0; iu < nu_; ++iu)
      free_[Index(iu, iv)] = ClearanceAt(Centre(iu, iv)) >= params_.clearance_m;
  }
  distance_.assign(free_.size(), kInfinity);
}

Uv WavefrontPlanner::Centre(int iu, int iv) const {
  return Uv(std::min((iu + 0.5) * params_.cell_m, surface_.u_length_m()),
            std::min((iv + 0.5) * params_.cell_m, surface_.v_length_m()));
}

double WavefrontPlanner::ClearanceAt(const Uv& uv_S) const {
  if (!surface_.IsInspectable(uv_S)) return -1.0;
  double clearance = surface_.WallDistance(uv_S);
  for (const RectUv& obstacle : surface_.obstacles()) {
    clearance = std::min(clearance, (obstacle.NearestPoint(uv_S) - uv_S).norm());
  }
  return clearance;
}

std::vector<int> WavefrontPlanner::Neighbours(int cell) const {
  std::vector<int> result;
  const int iu = cell % nu_;
  const int iv = cell / nu_;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      if (du == 0 && dv == 0) continue;
      int ju = iu + du;
      const int jv = iv + dv;
      if (jv < 0 || jv >= nv_) continue;
      if (ju < 0 || ju >= nu_) {
        if (!surface_.wraps_u()) continue;
        ju = (ju + nu_) % nu_;
      }
      if (!free_[Index(ju, jv)]) continue;
      if (du != 0 && dv != 0) {
        // No corner cutting: both orthogonal cells must be free too.
        const int su = ((iu + du) % nu_ + nu_) % nu_;
        if (!free_[Index(su, iv)] || !free_[Index(iu, jv)]) continue;
      }
      result.push_back(Index(ju, jv));
    }
  }
  return result;
}

std::optional<int> WavefrontPlanner::FreeCellNear(const Uv& uv_S, bool need_distance) const {
  const Uv uv = surface_.Normalize(uv_S);
  const int iu = std::clamp(static_cast<int>(uv.x() / params_.cell_m), 0, nu_ - 1);
  const int iv = std::clamp(static_cast<int>(uv.y() / params_.cell_m), 0, nv_ - 1);
  const auto usable = [&](int cell) {
    return free_[cell] && (!need_distance || distance_[cell] < kInfinity);
  };
  if (usable(Index(iu, iv))) return Index(iu, iv);
  const int reach = static_cast<int>(std::ceil(kSearchRadiusM / params_.cell_m));
  std::optional<int> best;
  double best_score = kInfinity;
  for (int dv = -reach; dv <= reach; ++dv) {
    for (int du = -reach; du <= reach; ++du) {
      int ju = iu + du;
      const int jv = iv + dv;
      if (jv < 0 || jv >= nv_) continue;
      if (ju < 0 || ju >= nu_) {
        if (!surface_.wraps_u()) continue;
        ju = (ju + nu_) % nu_;
      }
      const int cell = Index(ju, jv);
      if (!usable(cell)) continue;
      const double offset = surface_.Distance(uv, Centre(ju, jv));
      if (offset > kSearchRadiusM) continue;
      const double score = offset + (need_distance ? distance_[cell] : 0.0);
      // Only a cell in line of sight: the nearest free cell may lie across a thin obstacle (the
      // 0.2 m ridges of Scenario II), and heading for it pinned the robot against the ridge.
      if (score < best_score && SegmentClear(uv, Centre(ju, jv), 0.0)) {
        best_score = score;
        best = cell;
      }
    }
  }
  return best;
}

bool WavefrontPlanner::SetGoal(const Uv& goal_S) {
  std::fill(distance_.begin(), distance_.end(), kInfinity);
  goal_S_.reset();
  const std::optional<int> goal_cell = FreeCellNear(goal_S, /*need_distance=*/false);
  if (!goal_cell) return false;
  goal_S_ = goal_S;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance_[*goal_cell] = 0.0;
  open.emplace(0.0, *goal_cell);
  while (!open.empty()) {
    const auto [d, cell] = open.top();
    open.pop();
    if (d > distance_[cell]) continue;
    for (const int next : Neighbours(cell)) {
      const bool diagonal = (next % nu_ != cell % nu_) && (next / nu_ != cell / nu_);
      const double candidate = d + params_.cell_m * (diagonal ? std::sqrt(2.0) : 1.0);
      if (candidate < distance_[next]) {
        distance_[next] = candidate;
        open.emplace(candidate, next);
      }
    }
  }
  return true;
}

bool WavefrontPlanner::SegmentClear(const Uv& a_S, const Uv& b_S, double clearance_m) const {
  const Uv d_S = surface_.Displacement(a_S, b_S);
  const int checks = std::max(1, static_cast<int>(std::ceil(d_S.norm() / (0.5 * params_.cell_m))));
  for (int i = 1; i <= checks; ++i) {
    const Uv uv_S = surface_.Normalize(a_S + d_S * (static_cast<double>(i) / checks));
    if (ClearanceAt(uv_S) < clearance_m) return false;
  }
  return true;
}

std::optional<double> WavefrontPlanner::PathLength(const Uv& uv_S) const {
  if (!goal_S_) return std::nullopt;
  const std::optional<int> cell = FreeCellNear(uv_S, /*need_distance=*/true);
  if (!cell) return std::nullopt;
  return distance_[*cell] + surface_.Distance(uv_S, Centre(*cell % nu_, *cell / nu_));
}

std::optional<Uv> WavefrontPlanner::NextWaypoint(const Uv& uv_S) const {
  if (!goal_S_) return std::nullopt;
  // A robot already inside the margin (e.g. pushed there by collision avoidance) may move on
  // as long as it gets no closer.
  const double own_clearance_m = ClearanceAt(uv_S);
  const double clearance_m = std::max(0.0, std::min(params_.clearance_m, own_clearance_m - 0.01));
  const std::optional<int> start = FreeCellNear(uv_S, /*need_distance=*/true);
  if (own_clearance_m < params_.clearance_m && start &&
      surface_.Distance(uv_S, *goal_S_) > params_.lookahead_m) {
    // Inside the margin (pushed there by collision avoidance) and not about to arrive: step back
    // out to the free cell that leads on. Aiming along the obstacle's side instead, as a goal in
    // plain sight at the reduced clearance would, points partly into the obstacle, and its
    // repulsion then cancels the walk: the robot crept ~1 mm per step for up to 97 steps.
    return Centre(*start % nu_, *start / nu_);
  }
  // The goal in plain sight: head straight for it (the grid path would only approximate it).
  if (SegmentClear(uv_S, *goal_S_, clearance_m)) return *goal_S_;
  if (!start) return std::nullopt;
  std::vector<int> path{*start};
  double travelled = 0.0;
  while (travelled < params_.lookahead_m && distance_[path.back()] > 0.0) {
    int next = path.back();
    for (const int candidate : Neighbours(path.back())) {
      if (distance_[candidate] < distance_[next]) next = candidate;
    }
    if (next == path.back()) break;
    travelled += distance_[path.back()] - distance_[next];
    path.push_back(next);
  }
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const Uv centre_S = Centre(*it % nu_, *it / nu_);
    if (SegmentClear(uv_S, centre_S, clearance_m)) {
      return distance_[*it] == 0.0 && SegmentClear(uv_S, *goal_S_, 0.0) ? *goal_S_ : centre_S;
    }
  }
  return Centre(*start % nu_, *start / nu_);
}

}  // namespace swarmtwin
