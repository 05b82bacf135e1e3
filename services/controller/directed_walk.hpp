#pragma once
/// Directed walk (paper §4): after declaring a source a robot walks to a little covered area. A
/// sliding window over the coverage replica ranks areas; a roulette wheel picks one with odds
/// that grow quadratically with how uncovered it is.

#include <cstddef>
#include <optional>
#include <random>
#include <vector>

#include "services/coverage/coverage_map.hpp"

namespace swarmtwin {

/// Defaults and why:
/// - window_m = 1.0, stride_m = 0.5: a 1 m window is ~20 gait steps across (a destination worth
///   a directed walk), half-window stride gives 7 × 7 overlapping windows on the 4 m patch.
/// - candidate_windows = 49: all windows of that patch take part in the roulette (the odds, not a
///   cut-off, favour the uncovered ones).
/// - odds_exponent = 2: odds ∝ (1 - covered fraction)², "increases quadratically" (paper).
/// - arrival_radius_m = 0.1: two steps; then the robot returns to RW.
/// - goal_clearance_m = 0.15: goals keep this distance from walls and obstacles so that reaching
///   them does not need collision avoidance.
/// - timeout_factor = 2: a walk gives up after 2 × (straight-line steps) + 10 steps (an obstacle
///   in the way can trap a potential-field walker).
struct DirectedWalkParams {
  double window_m{1.0};
  double stride_m{0.5};
  std::size_t candidate_windows{49};
  double odds_exponent{2.0};
  double arrival_radius_m{0.1};
  double goal_clearance_m{0.15};
  double timeout_factor{2.0};
};

/// Normalised roulette odds of the windows: (1 - covered_fraction)^exponent / sum. All zero
/// (every window fully covered) gives all zeros.
std::vector<double> RouletteOdds(const std::vector<RegionCoverage>& windows, double exponent);

/// The index the wheel stops at for a uniform u01 in [0, 1): the first i whose cumulative odds
/// exceed u01. odds must not be empty.
std::size_t SpinRoulette(const std::vector<double>& odds, double u01);

/// True if uv_S is inspectable and at least clearance_m from every wall and obstacle.
bool HasClearance(const Surface& surface, const Uv& uv_S, double clearance_m);

/// Picks a directed-walk goal: the centre of a roulette-chosen least-covered window, or (if the
/// centre lacks clearance) the cell of that window nearest its centre that has it. std::nullopt
/// when every window is covered or no window offers a point with clearance.
std::optional<Uv> ChooseDirectedWalkGoal(const CoverageMap& replica,
                                         const DirectedWalkParams& params, std::mt19937_64& rng);

}  // namespace swarmtwin
