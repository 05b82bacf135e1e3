#include "services/controller/potential_field.hpp"

#include "services/common/format.hpp"

#include <cmath>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

void AddTerm(const Uv& from_point_S, const RepulsionParams& params, RepulsionSum& sum) {
  const double d = from_point_S.norm();
  if (d >= params.threshold_m || d == 0.0) return;
  sum.velocity_S += Repulsion(from_point_S, params);
  ++sum.active_terms;
}

}  // namespace

Uv Repulsion(const Uv& from_point_S, const RepulsionParams& params) {
  const double d = from_point_S.norm();
  if (d >= params.threshold_m || d == 0.0) return Uv::Zero();
  return params.weight * (1.0 / d - 1.0 / params.threshold_m) * from_point_S / (d * d * d);
}

RepulsionSum TotalRepulsion(const Surface& surface, const Uv& uv_S,
                            const std::vector<Uv>& peers_uv_S,
                            const CollisionAvoidanceParams& params) {
  RepulsionSum sum;
  // Walls: the nearest point of each wall line (Surface::NearestWallPoint gives only the nearest
  // wall, which lets a robot in a corner drift into the second one).
  if (!surface.wraps_u()) {
    AddTerm(Uv(uv_S.x(), 0.0), params.wall, sum);
    AddTerm(Uv(uv_S.x() - surface.u_length_m(), 0.0), params.wall, sum);
  }
  AddTerm(Uv(0.0, uv_S.y()), params.wall, sum);
  AddTerm(Uv(0.0, uv_S.y() - surface.v_length_m()), params.wall, sum);
  for (const RectUv& obstacle : surface.obstacles()) {
    AddTerm(surface.Displacement(obstacle.NearestPoint(uv_S), uv_S), params.obstacle, sum);
  }
  for (const Uv& peer_uv_S : peers_uv_S) {
    AddTerm(surface.Displacement(peer_uv_S, uv_S), params.robot, sum);
  }
  return sum;
}

}  // namespace swarmtwin
