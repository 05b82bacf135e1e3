#pragma once
/// Collision avoidance by artificial potential fields (paper §4, eq. 2): every wall, obstacle and
/// other robot closer than its kind's threshold adds a repulsion term to the robot's velocity.

#include <vector>

#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// Weight and engagement distance of one kind of repulsor.
struct RepulsionParams {
  double weight{1.25e-5};   ///< c_weight of eq. 2
  double threshold_m{0.1};  ///< repulsion (and the CA state) is active below this distance
};

/// Per-kind repulsion. The weights are chosen so that the repulsion equals one full gait step
/// (5 cm) at half the threshold distance: |r(d)| = c (1/d - 1/t) / d², which is 4 c / t³ at
/// d = t/2, so c = 0.05 t³ / 4 = 0.0125 t³. Closer in, the repulsion grows as 1/d³ and beats any
/// velocity of the underlying state (at most one step), so the robot is turned away.
/// - walls, obstacles: threshold 0.1 m (the robot is 10 cm long, its position is its centre):
///   c = 1.25e-5.
/// - robots: threshold 0.15 m (two 10 cm bodies pass side by side): c = 4.2e-5.
struct CollisionAvoidanceParams {
  RepulsionParams wall{1.25e-5, 0.1};
  RepulsionParams obstacle{1.25e-5, 0.1};
  RepulsionParams robot{4.2e-5, 0.15};
};

/// Eq. 2 for one repulsor: r = c (1/d - 1/threshold) (pos - point) / d³, with
/// from_point_S = pos - point and d = |from_point_S|. Zero when d >= threshold or d == 0.
Uv Repulsion(const Uv& from_point_S, const RepulsionParams& params);

/// The sum of all active repulsion terms at uv_S and how many were active.
struct RepulsionSum {
  Uv velocity_S{0.0, 0.0};  ///< metres per gait step (unlimited)
  int active_terms{0};
};

/// Repulsion from each wall of the patch (each wall is its own term, so corners push away from
/// both walls; no u walls on a wrapping cylinder), from the nearest point of every obstacle and
/// from every other robot's position in peers_uv_S.
RepulsionSum TotalRepulsion(const Surface& surface, const Uv& uv_S,
                            const std::vector<Uv>& peers_uv_S,
                            const CollisionAvoidanceParams& params);

}  // namespace swarmtwin
