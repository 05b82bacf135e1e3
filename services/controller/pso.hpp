#pragma once
/// The multi-modal PSO velocity update of the paper (eq. 1), one particle = one robot, in the
/// (u, v) plane, velocities in metres per gait step.

#include <random>

#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// Eq. 1 weights (paper §4: ω = 0.15, c1 = 0.35, c2 = 0.5) and the exploration step.
/// With two particles whose best readings coincide with the robot's own position, eq. 1 leaves
/// only ω·v, which decays to nothing within two steps; the paper calls its PSO state a "biased
/// random walk", so when eq. 1 asks for less than min_step_m the robot takes a random step of
/// min_step_m instead, in a uniformly random direction (the body turns towards it by at most
/// its steering limit per step). Default: one full gait step (an inchworm does not take
/// fractions of a step efficiently).
struct PsoParams {
  double inertia{0.15};
  double c1{0.35};
  double c2{0.5};
  double min_step_m{0.05};
};

/// Eq. 1 for both dimensions j = u, v:
///   v_j = ω v_prev_j + c1 r1_j (pbest_j - pos_j) + c2 r2_j (gbest_j - pos_j)
/// to_pbest_S = pbest - pos and to_gbest_S = gbest - pos (surface displacements), r1, r2 the
/// per-dimension uniform numbers in [0, 1]. Not limited: see LimitLength / CommandForVelocity.
Uv PsoVelocity(const PsoParams& params, const Uv& v_prev_S, const Uv& to_pbest_S,
               const Uv& to_gbest_S, const Eigen::Vector2d& r1, const Eigen::Vector2d& r2);

/// Eq. 1 with r1, r2 drawn from rng (four uniforms: r1_u, r1_v, r2_u, r2_v).
Uv PsoVelocity(const PsoParams& params, const Uv& v_prev_S, const Uv& to_pbest_S,
               const Uv& to_gbest_S, std::mt19937_64& rng);

}  // namespace swarmtwin
