#include "services/controller/pso.hpp"

#include "services/common/format.hpp"

#include <cmath>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {
Uv PsoVelocity(const PsoParams& params, const Uv& v_prev_S, const Uv& to_pbest_S,
               const Uv& to_gbest_S, const Eigen::Vector2d& r1, const Eigen::Vector2d& r2) {
  return params.inertia * v_prev_S + params.c1 * r1.cwiseProduct(to_pbest_S) +
         params.c2 * r2.cwiseProduct(to_gbest_S);
}

Uv PsoVelocity(const PsoParams& params, const Uv& v_prev_S, const Uv& to_pbest_S,
               const Uv& to_gbest_S, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // Drawn in a fixed order (not inside one expression) so the sequence is compiler-independent.
  const double r1_u = uniform(rng);
  const double r1_v = uniform(rng);
  const double r2_u = uniform(rng);
  const double r2_v = uniform(rng);
  return PsoVelocity(params, v_prev_S, to_pbest_S, to_gbest_S, Eigen::Vector2d(r1_u, r1_v),
                     Eigen::Vector2d(r2_u, r2_v));
}

}  // namespace swarmtwin
