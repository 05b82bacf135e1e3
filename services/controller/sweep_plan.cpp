#include "services/controller/sweep_plan.hpp"

#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

double ObstacleClearance(const Surface& surface, const Uv& uv_S) {
  double clearance = std::numeric_limits<double>::infinity();
  for (const RectUv& obstacle : surface.obstacles()) {
    if (obstacle.Contains(uv_S)) return -1.0;
    clearance = std::min(clearance, (obstacle.NearestPoint(uv_S) - uv_S).norm());
  }
  return clearance;
}

}  // namespace

SweepPlan::SweepPlan(const Surface& surface, const SweepPlanParams& params)
    : surface_(surface), params_(params) {
  const double u_length = surface_.u_length_m();
  const double v_length = surface_.v_length_m();
  // Lane positions in u: evenly spread, at most lane_spacing_m apart; on a closed cylinder all
  // the way round, otherwise from one side clearance to the other.
  std::vector<double> lanes_u;
  if (surface_.wraps_u()) {
    lane_count_ = std::max(1, static_cast<int>(std::ceil(u_length / params_.lane_spacing_m)));
    lane_spacing_m_ = u_length / lane_count_;
    for (int k = 0; k < lane_count_; ++k) lanes_u.push_back((k + 0.5) * lane_spacing_m_);
  } else {
    const double span = u_length - 2.0 * params_.side_clearance_m;
    if (span <= 0.0) {
      lane_count_ = 1;
      lane_spacing_m_ = params_.lane_spacing_m;
      lanes_u.push_back(0.5 * u_length);
    } else {
      lane_count_ = static_cast<int>(std::ceil(span / params_.lane_spacing_m)) + 1;
      lane_spacing_m_ = span / (lane_count_ - 1);
      for (int k = 0; k < lane_count_; ++k) {
        lanes_u.push_back(params_.side_clearance_m + k * lane_spacing_m_);
      }
    }
  }
  double v_low = params_.end_clearance_m;
  double v_high = v_length - params_.end_clearance_m;
  if (v_high < v_low) v_low = v_high = 0.5 * v_length;
  const int per_lane = std::max(1, static_cast<int>(std::ceil((v_high - v_low) / params_.point_spacing_m))) + 1;
  for (int k = 0; k < lane_count_; ++k) {
    for (int i = 0; i < per_lane; ++i) {
      const int j = (k % 2 == 0) ? i : per_lane - 1 - i;
      const double v = per_lane == 1 ? v_low : v_low + (v_high - v_low) * j / (per_lane - 1);
      const Uv uv_S(lanes_u[static_cast<std::size_t>(k)], v);
      if (!surface_.IsInspectable(uv_S)) continue;
      if (ObstacleClearance(surface_, uv_S) < params_.side_clearance_m) continue;
      SweepPoint point{uv_S, k, 0.0};
      if (!points_.empty()) point.s_m = points_.back().s_m + surface_.Distance(points_.back().uv_S, uv_S);
      points_.push_back(point);
    }
  }
}

std::vector<std::pair<std::size_t, std::size_t>> SweepPlan::Partition(int shares) const {
  if (shares < 1) {
    throw Error(ErrorCode::kInvalidArgument,
                "SweepPlan::Partition: expected shares >= 1, got " + std::to_string(shares));
  }
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  std::size_t first = 0;
  for (int r = 0; r < shares; ++r) {
    std::size_t last = first;
    if (r == shares - 1) {
      last = points_.size();
    } else {
      const double end_s = length_m() * (r + 1) / shares;
      while (last < points_.size() && points_[last].s_m < end_s) ++last;
    }
    ranges.emplace_back(first, last);
    first = last;
  }
  return ranges;
}

std::size_t SweepPlan::NearestPoint(const Uv& uv_S) const {
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const double d = surface_.Distance(uv_S, points_[i].uv_S);
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  return nearest;
}

}  // namespace swarmtwin
