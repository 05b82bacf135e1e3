#include "services/controller/directed_walk.hpp"

#include "services/common/format.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

double DistanceToRect(const RectUv& rect, const Uv& uv_S) {
  return (rect.NearestPoint(uv_S) - uv_S).norm();
}

}  // namespace

std::vector<double> RouletteOdds(const std::vector<RegionCoverage>& windows, double exponent) {
  std::vector<double> odds;
  odds.reserve(windows.size());
  double total = 0.0;
  for (const RegionCoverage& window : windows) {
    const double uncovered = std::max(0.0, 1.0 - window.covered_fraction);
    odds.push_back(std::pow(uncovered, exponent));
    total += odds.back();
  }
  if (total > 0.0) {
    for (double& o : odds) o /= total;
  }
  return odds;
}

std::size_t SpinRoulette(const std::vector<double>& odds, double u01) {
  SWARMTWIN_DEMAND(!odds.empty());
  double cumulative = 0.0;
  std::size_t last_nonzero = 0;
  for (std::size_t i = 0; i < odds.size(); ++i) {
    cumulative += odds[i];
    if (odds[i] > 0.0) last_nonzero = i;
    if (u01 < cumulative) return i;
  }
  // u01 beyond the rounded total: the last window with non-zero odds.
  return last_nonzero;
}

bool HasClearance(const Surface& surface, const Uv& uv_S, double clearance_m) {
  if (!surface.IsInspectable(uv_S)) return false;
  if (!surface.wraps_u() &&
      (uv_S.x() < clearance_m || uv_S.x() > surface.u_length_m() - clearance_m)) {
    return false;
  }
  if (uv_S.y() < clearance_m || uv_S.y() > surface.v_length_m() - clearance_m) return false;
  for (const RectUv& obstacle : surface.obstacles()) {
    if (DistanceToRect(obstacle, uv_S) < clearance_m) return false;
  }
  return true;
}

std::optional<Uv> ChooseDirectedWalkGoal(const CoverageMap& replica,
                                         const DirectedWalkParams& params, std::mt19937_64& rng) {
  const std::vector<RegionCoverage> windows =
      replica.LeastCovered(params.window_m, params.stride_m, params.candidate_windows);
  if (windows.empty()) return std::nullopt;
  const std::vector<double> odds = RouletteOdds(windows, params.odds_exponent);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double spin = uniform(rng);
  if (odds[SpinRoulette(odds, spin)] <= 0.0) return std::nullopt;  // everything covered
  const RectUv& region = windows[SpinRoulette(odds, spin)].region;
  const Surface& surface = replica.surface();
  const Uv centre_S(0.5 * (region.u_min_m + region.u_max_m),
                    0.5 * (region.v_min_m + region.v_max_m));
  if (HasClearance(surface, centre_S, params.goal_clearance_m)) return centre_S;
  std::optional<Uv> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < replica.cell_count(); ++i) {
    const Uv& uv_S = replica.cell(i).uv_S;
    if (!region.Contains(uv_S) || !HasClearance(surface, uv_S, params.goal_clearance_m)) continue;
    const double distance = (uv_S - centre_S).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = uv_S;
    }
  }
  return best;
}

}  // namespace swarmtwin
