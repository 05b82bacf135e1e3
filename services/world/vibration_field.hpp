#pragma once
/// The vibration cue: peak acceleration amplitude (m/s²) at a point of the surface.
/// A field is deterministic (no noise); VibrationSensor adds seeded sensor noise on top.

#include "services/geometry/surface.hpp"

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace swarmtwin {

class VibrationField {
 public:
  virtual ~VibrationField() = default;
  /// Noise-free peak acceleration amplitude at uv_S, m/s², >= 0.
  /// @throws swarmtwin::Error (kInvalidArgument) if uv_S is not finite.
  virtual double AmplitudeAt(const Uv& uv_S) const = 0;
};

/// One failure source: an anisotropic Gaussian of peak acceleration around uv_S.
struct VibrationSource {
  Uv uv_S{0.0, 0.0};
  double peak_mps2{5e-4};   ///< (2π·1 Hz)² × 0.013 mm deflection ≈ 5e-4 m/s²
  double sigma_u_m{0.35};   ///< spread around the cylinder
  double sigma_v_m{0.7};    ///< spread along the axis (larger: ANSYS shows axial bias)
};

struct GaussianFieldParams {
  std::vector<VibrationSource> sources;
  double background_mps2{2e-5};  ///< endemic background, spatially uniform
  /// Fraction of a source's amplitude that survives each obstacle the straight (u, v) segment from
  /// the source to the point crosses (Scenario II: obstacles change propagation). 1 = no effect.
  double obstacle_transmission{0.3};
};

/// Sum of anisotropic Gaussians, one per source, plus the endemic background; a source's
/// contribution is multiplied by obstacle_transmission for every obstacle between it and the point.
class GaussianVibrationField final : public VibrationField {
 public:
  /// Keeps a reference to surface (it must outlive the field); source positions are normalized
  /// (u into [0, L) on a closed cylinder). Distances take the short way round a closed cylinder.
  /// @throws swarmtwin::Error (kInvalidArgument) for a negative or non-finite amplitude or sigma,
  /// a zero sigma, a source outside the patch, or a transmission outside [0, 1].
  GaussianVibrationField(const Surface& surface, GaussianFieldParams params);
  double AmplitudeAt(const Uv& uv_S) const override;
  const GaussianFieldParams& params() const { return params_; }

 private:
  const Surface& surface_;
  GaussianFieldParams params_;
};

/// A field sampled on a regular (u, v) grid, bilinearly interpolated, e.g. a structural solver's
/// export. File format: text, one "u v amplitude" triple per line (metres, metres, m/s²), '#'
/// comments allowed; the points must form a complete rectangular grid (any order).
class GriddedVibrationField final : public VibrationField {
 public:
  /// @throws swarmtwin::Error (kNotFound) if the file cannot be read, (kInvalidArgument) naming
  /// the line for a malformed line, a negative amplitude, or points that do not form a full grid.
  static GriddedVibrationField FromFile(const std::string& path);
  /// values are row-major with u varying fastest: values[iv * nu + iu].
  /// @throws swarmtwin::Error (kInvalidArgument) for a non-finite origin, a spacing <= 0, a size
  /// below 1 x 1, a value count other than nu * nv, or a negative or non-finite value.
  GriddedVibrationField(double u0_m, double v0_m, double du_m, double dv_m, int nu, int nv,
                        std::vector<double> values);
  double AmplitudeAt(const Uv& uv_S) const override;  ///< clamped to the grid's edge outside it

 private:
  double u0_m_, v0_m_, du_m_, dv_m_;
  int nu_, nv_;
  std::vector<double> values_;
};

struct SensorParams {
  double noise_sigma_mps2{5e-6};  ///< Gaussian sensor noise, 1σ
};

/// An accelerometer reading the field with additive Gaussian noise; the reading is clamped at 0.
/// Deterministic for a given seed and call sequence.
class VibrationSensor {
 public:
  /// Keeps a reference to field (it must outlive the sensor). noise_sigma_mps2 = 0: no noise.
  /// @throws swarmtwin::Error (kInvalidArgument) for a negative or non-finite noise sigma.
  VibrationSensor(const VibrationField& field, SensorParams params, std::uint64_t seed);
  /// One reading at uv_S: max(0, field + noise). Not thread-safe (advances the generator).
  double Read(const Uv& uv_S);

 private:
  const VibrationField& field_;
  SensorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace swarmtwin
