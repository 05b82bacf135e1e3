#pragma once
/// Goal-directed walking around obstacles. The robots know the map of walls and obstacles (paper
/// §3); a straight walk with potential-field collision avoidance gets trapped in front of an
/// obstacle between robot and goal (the classic APF local minimum), so directed walks and niche
/// approaches follow a wavefront planner: a grid Dijkstra distance-to-goal field over cells with
/// clearance, descended from the robot's cell.

#include <optional>
#include <vector>

#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// Defaults and why:
/// - cell_m = 0.05: one gait step; passages of 0.4 m keep several free cells across.
/// - clearance_m = 0.12: cells at least this far from walls and obstacles are free, just outside
///   the 0.1 m collision-avoidance threshold, so planned paths do not trigger CA.
/// - lookahead_m = 0.25: the robot aims at the path point this far ahead (five steps), which
///   smooths the grid's 45° zigzag within the 0.8 rad steering limit.
struct PathPlannerParams {
  double cell_m{0.05};
  double clearance_m{0.12};
  double lookahead_m{0.25};
};

/// Thread-compatible. Built once per robot for its map (the surface must outlive it).
class WavefrontPlanner {
 public:
  WavefrontPlanner(const Surface& surface, const PathPlannerParams& params);

  /// Computes the distance field to goal_S (from the free cell nearest to it). Returns false if
  /// there is no free cell within 0.5 m of the goal; NextWaypoint then returns nullopt.
  bool SetGoal(const Uv& goal_S);
  /// Where to head from uv_S: the goal itself if the straight segment to it keeps clearance,
  /// else the farthest point of the planned path within lookahead_m that is in line of sight
  /// (the segment keeps the clearance, or the robot's current clearance if it is already
  /// closer). nullopt if no goal is set or uv_S is not connected to it.
  std::optional<Uv> NextWaypoint(const Uv& uv_S) const;
  /// Length of the planned path from uv_S to the goal, if connected.
  std::optional<double> PathLength(const Uv& uv_S) const;

  int nu() const { return nu_; }
  int nv() const { return nv_; }
  bool IsFreeCell(int iu, int iv) const { return free_[Index(iu, iv)]; }

 private:
  int Index(int iu, int iv) const { return iv * nu_ + iu; }
  Uv Centre(int iu, int iv) const;
  /// The cell of uv_S, or the nearest free cell within 0.5 m of it in line of sight (nullopt if none).
  std::optional<int> FreeCellNear(const Uv& uv_S, bool need_distance) const;
  bool SegmentClear(const Uv& a_S, const Uv& b_S, double clearance_m) const;
  /// Distance to the nearest wall or obstacle; negative off the patch or inside an obstacle.
  double ClearanceAt(const Uv& uv_S) const;
  std::vector<int> Neighbours(int cell) const;

  const Surface& surface_;
  PathPlannerParams params_;
  int nu_{0};
  int nv_{0};
  std::vector<bool> free_;
  std::vector<double> distance_;  ///< to the goal, +inf where unreachable
  std::optional<Uv> goal_S_;
};

}  // namespace swarmtwin
