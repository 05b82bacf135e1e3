#pragma once
/// The lanes of a boustrophedon sweep over the whole patch, as one ordered list of lane points
/// (the "snake"), and its partition into equal shares. Every robot builds the same plan from the
/// map it knows (walls and obstacles), so shares can be handed out without negotiation.
///
/// Lanes run along v (the cylinder's axis), one lane spacing apart in u; lane k is walked towards
/// +v for even k and towards -v for odd k, so consecutive lanes join at alternating ends. Lane
/// points lie point_spacing_m apart; points closer than side_clearance_m to an obstacle, or
/// closer than end_clearance_m to the v walls, are left out (an obstacle cuts a lane into
/// segments). Surface coordinates in metres. Immutable after construction; thread-compatible.

#include <cstddef>
#include <utility>
#include <vector>

#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// Defaults and why:
/// - lane_spacing_m = 0.22: at most this, a little under the sensor model's sweep width at the
///   covered threshold (2σ√(2 ln 2) = 0.2355 m for σ = 0.1 m, threshold 0.5), so that the cells
///   between two lanes are covered from one of them. The plan spreads its lanes evenly, so the
///   actual spacing is at most this.
/// - side_clearance_m = 0.12: lanes keep this from the u walls and obstacles, outside the 0.1 m
///   collision-avoidance threshold (the cells in between are within ~0.07 m of the lane).
/// - end_clearance_m = 0.15: lane ends keep this from the v walls, leaving room to turn into the
///   next lane within 0.8 rad per step without reaching the wall's threshold.
/// - point_spacing_m = 0.1: two gait steps, the coverage map's resolution.
struct SweepPlanParams {
  double lane_spacing_m{0.22};
  double side_clearance_m{0.12};
  double end_clearance_m{0.15};
  double point_spacing_m{0.1};
};

/// One point of the snake.
struct SweepPoint {
  Uv uv_S{0.0, 0.0};
  int lane{0};
  double s_m{0.0};  ///< path length along the snake from its first point (straight joins)
};

class SweepPlan {
 public:
  /// params as ControllerParams::Validate allows (the parameter table).
  SweepPlan(const Surface& surface, const SweepPlanParams& params);

  const std::vector<SweepPoint>& points() const { return points_; }
  int lane_count() const { return lane_count_; }
  double lane_spacing_m() const { return lane_spacing_m_; }
  double length_m() const { return points_.empty() ? 0.0 : points_.back().s_m; }

  /// `shares` contiguous index ranges [first, second) of points, in snake order, of (as nearly
  /// as the points allow) equal path length. Empty ranges when there are more shares than points.
  /// @throws swarmtwin::Error (kInvalidArgument) for shares < 1.
  std::vector<std::pair<std::size_t, std::size_t>> Partition(int shares) const;
  /// Index of the point nearest to uv_S (surface distance); 0 for an empty plan.
  std::size_t NearestPoint(const Uv& uv_S) const;

 private:
  const Surface& surface_;
  SweepPlanParams params_;
  int lane_count_{0};
  double lane_spacing_m_{0.0};
  std::vector<SweepPoint> points_;
};

}  // namespace swarmtwin
