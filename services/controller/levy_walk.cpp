#include "services/controller/levy_walk.hpp"

#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {
double LevyLengthFromUniform(const LevyWalkParams& params, double u01) {
  const double u = std::clamp(u01, 0.0, 1.0);
  const double a = params.min_length_m;
  const double b = params.max_length_m;
  const double e = 1.0 - params.exponent_mu;
  const double a_e = std::pow(a, e);
  const double b_e = std::pow(b, e);
  return std::clamp(std::pow(a_e + u * (b_e - a_e), 1.0 / e), a, b);
}

double LevyCdf(const LevyWalkParams& params, double length_m) {
  const double a = params.min_length_m;
  const double b = params.max_length_m;
  if (length_m <= a) return 0.0;
  if (length_m >= b) return 1.0;
  const double e = 1.0 - params.exponent_mu;
  return (std::pow(length_m, e) - std::pow(a, e)) / (std::pow(b, e) - std::pow(a, e));
}

double LevyMeanLength(const LevyWalkParams& params) {
  const double a = params.min_length_m;
  const double b = params.max_length_m;
  const double mu = params.exponent_mu;
  // mu > 1 (validated), so only mu == 2 needs the logarithmic special case.
  // Normaliser Z = ∫ L^-mu dL, first moment M = ∫ L^(1-mu) dL over [a, b].
  const double z = (std::pow(b, 1.0 - mu) - std::pow(a, 1.0 - mu)) / (1.0 - mu);
  const double m = std::abs(mu - 2.0) < 1e-12
                       ? std::log(b / a)
                       : (std::pow(b, 2.0 - mu) - std::pow(a, 2.0 - mu)) / (2.0 - mu);
  return m / z;
}

double SampleLevyLength(const LevyWalkParams& params, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  return LevyLengthFromUniform(params, uniform(rng));
}

}  // namespace swarmtwin
