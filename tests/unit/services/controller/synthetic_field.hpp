#pragma once
/// A synthetic vibration field for the controller's unit tests: a background plus anisotropic
/// Gaussian peaks in surface coordinates (m), amplitudes in m/s². Test-only.

#include "services/geometry/surface.hpp"

#include <cmath>
#include <vector>

namespace swarmtwin::test {

inline constexpr double kBackground = 2e-5;  ///< m/s², the scenarios' field background
inline constexpr double kNoise = 5e-6;       ///< m/s², the scenarios' sensor noise sigma

struct TrueSource {
  Uv uv_S;
  double peak, sigma_u, sigma_v;
};

/// The field of `sources` at uv (no noise).
inline double FieldAt(const std::vector<TrueSource>& sources, const Uv& uv) {
  double sum = kBackground;
  for (const auto& s : sources) {
    const Uv d = uv - s.uv_S;
    sum += s.peak * std::exp(-d.x() * d.x() / (2 * s.sigma_u * s.sigma_u) - d.y() * d.y() / (2 * s.sigma_v * s.sigma_v));
  }
  return sum;
}

}  // namespace swarmtwin::test
