#pragma once
/// Step lengths of the Lévy random walk (paper §4, global search): a walk has a uniformly random
/// heading and a length drawn from a power law p(L) ∝ L^-mu truncated to [min, max].

#include <random>

namespace swarmtwin {

/// Defaults and why:
/// - exponent_mu = 2: the optimum of Viswanathan et al. (paper ref. [17]) for sparse targets that
///   can be revisited (our sources stay until declared). A smaller mu (1.5) is more ballistic
///   and crosses the patch more often; mu = 2 mixes short local scans with long relocations.
/// - min_length_m = 0.1: two gait steps, the shortest walk worth a heading change.
/// - max_length_m = 4.0: the size of the paper's patch; longer walks only end at a wall.
struct LevyWalkParams {
  double exponent_mu{2.0};
  double min_length_m{0.1};
  double max_length_m{4.0};
};

/// Inverse of the truncated power-law CDF: the length whose CDF is u01 (u01 in [0, 1]).
double LevyLengthFromUniform(const LevyWalkParams& params, double u01);
/// CDF of the truncated power law at length_m (0 below min, 1 above max).
double LevyCdf(const LevyWalkParams& params, double length_m);
/// Analytic mean of the truncated power law.
double LevyMeanLength(const LevyWalkParams& params);
/// Draws one walk length (consumes one uniform of rng).
double SampleLevyLength(const LevyWalkParams& params, std::mt19937_64& rng);

}  // namespace swarmtwin
