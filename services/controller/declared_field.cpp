#include "services/controller/declared_field.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

#include "services/common/error.hpp"
#include "services/common/format.hpp"

namespace swarmtwin {
namespace {

constexpr int kBackfitPasses = 2;
constexpr int kTrimRounds = 12;  // two close sources: the trimming peels the other one off in steps
constexpr double kMinSigmaM = 0.05;
constexpr double kMaxSigmaM = 5.0;

void RequirePositive(double value, const std::string& name) {
  if (!std::isfinite(value) || value <= 0.0) {
    ThrowInvalidArgument(name + ": expected a finite number > 0, got " + FormatNumber(value));
  }
}

}  // namespace

void DeclaredFieldParams::Validate() const {
  RequirePositive(radius_m, "DeclaredFieldParams::radius_m");
  RequirePositive(floor_sigmas, "DeclaredFieldParams::floor_sigmas");
  RequirePositive(prior_sigma_u_m, "DeclaredFieldParams::prior_sigma_u_m");
  RequirePositive(prior_sigma_v_m, "DeclaredFieldParams::prior_sigma_v_m");
  RequirePositive(prior_weight, "DeclaredFieldParams::prior_weight");
  RequirePositive(trim_sigmas, "DeclaredFieldParams::trim_sigmas");
  if (!std::isfinite(model_uncertainty) || model_uncertainty < 0.0) {
    ThrowInvalidArgument("DeclaredFieldParams::model_uncertainty: expected a finite number >= 0, got " +
                         FormatNumber(model_uncertainty));
  }
  if (max_readings < 1) {
    ThrowInvalidArgument("DeclaredFieldParams::max_readings: expected an integer >= 1, got " +
                         FormatNumber(max_readings));
  }
}

DeclaredField::DeclaredField(const Surface& surface, double background_mps2, double noise_sigma_mps2,
                             DeclaredFieldParams params)
    : surface_(surface),
      background_mps2_(background_mps2),
      noise_sigma_mps2_(noise_sigma_mps2),
      params_(params) {
  params_.Validate();
  RequirePositive(noise_sigma_mps2, "DeclaredField: noise_sigma_mps2");
}

void DeclaredField::AddSource(const SourceDeclaration& declaration) {
  SourceModel model;
  model.uv_S = declaration.uv_S;
  model.amplitude_mps2 = std::max(0.0, declaration.peak_mps2 - background_mps2_);
  model.sigma_u_m = params_.prior_sigma_u_m;
  model.sigma_v_m = params_.prior_sigma_v_m;
  models_.push_back(model);
  declared_amplitude_.push_back(model.amplitude_mps2);
  dirty_ = true;
}

void DeclaredField::Observe(const Sample& sample) {
  if (!(sample.amplitude_mps2 - background_mps2_ > params_.floor_sigmas * noise_sigma_mps2_)) return;
  if (readings_.size() >= static_cast<std::size_t>(params_.max_readings)) return;
  if (readings_.emplace(std::make_pair(sample.robot_id.value(), sample.seq),
                        std::make_pair(sample.uv_S, sample.amplitude_mps2)).second) {
    dirty_ = true;
  }
}

double DeclaredField::ModelAt(const SourceModel& model, const Uv& uv_S) const {
  const Uv d_S = surface_.Displacement(model.uv_S, uv_S);
  const double e = d_S.x() * d_S.x() / (2.0 * model.sigma_u_m * model.sigma_u_m) +
                   d_S.y() * d_S.y() / (2.0 * model.sigma_v_m * model.sigma_v_m);
  return e > 30.0 ? 0.0 : model.amplitude_mps2 * std::exp(-e);
}

double DeclaredField::Explained(const Uv& uv_S) const {
  double sum = 0.0;
  for (const SourceModel& model : models_) sum += ModelAt(model, uv_S);
  return sum;
}

void DeclaredField::Fit(std::size_t source) {
  SourceModel& model = models_[source];
  const double floor_mps2 = params_.floor_sigmas * noise_sigma_mps2_;
  const double a0 = declared_amplitude_[source];
  if (a0 <= floor_mps2) return;  // too weak to shape: keep the prior
  // The readings of this source: above the floor once the other sources' models are taken off.
  struct Point {
    double du2, dv2, y;  // squared offsets from the declared position
  };
  std::vector<Point> points;
  for (const auto& [key, reading] : readings_) {
    const auto& [uv_S, amplitude] = reading;
    const Uv d_S = surface_.Displacement(model.uv_S, uv_S);
    if (d_S.norm() > params_.radius_m) continue;
    // Behind an obstacle the field is weakened by an amount the model does not know: such a
    // reading would narrow the fit and leave the open side's flank unexplained (a false cue).
    if (surface_.ObstaclesCrossed(model.uv_S, uv_S) > 0) continue;
    double y = amplitude - background_mps2_;
    for (std::size_t k = 0; k < models_.size(); ++k) {
      if (k != source) y -= ModelAt(models_[k], uv_S);
    }
    if (y > floor_mps2) points.push_back({d_S.x() * d_S.x(), d_S.y() * d_S.y(), y});
  }

  const double su0 = params_.prior_sigma_u_m;
  const double sv0 = params_.prior_sigma_v_m;
  std::vector<bool> used(points.size(), true);
  for (int round = 0; round < kTrimRounds; ++round) {
    // ln y = p0 - p1 du² - p2 dv², weighted by (y/σ)².
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    const auto add = [&](double du2, double dv2, double y, double weight) {
      const Eigen::Vector3d x(1.0, -du2, -dv2);
      normal += weight * x * x.transpose();
      rhs += weight * x * std::log(y);
    };
    // The prior: virtual readings of a prior-shaped source at its peak and one σ out.
    const double prior_w = params_.prior_weight / 3.0 * (a0 / noise_sigma_mps2_) * (a0 / noise_sigma_mps2_);
    add(0.0, 0.0, a0, prior_w);
    add(su0 * su0, 0.0, a0 * std::exp(-0.5), prior_w * std::exp(-1.0));
    add(0.0, sv0 * sv0, a0 * std::exp(-0.5), prior_w * std::exp(-1.0));
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!used[i]) continue;
      const double w = (points[i].y / noise_sigma_mps2_) * (points[i].y / noise_sigma_mps2_);
      add(points[i].du2, points[i].dv2, points[i].y, w);
    }
    const Eigen::Vector3d p = normal.ldlt().solve(rhs);
    if (!p.allFinite()) return;
    SourceModel fitted = model;
    fitted.amplitude_mps2 = std::exp(p(0));
    fitted.sigma_u_m = p(1) > 0.0 ? std::clamp(std::sqrt(0.5 / p(1)), kMinSigmaM, kMaxSigmaM) : kMaxSigmaM;
    fitted.sigma_v_m = p(2) > 0.0 ? std::clamp(std::sqrt(0.5 / p(2)), kMinSigmaM, kMaxSigmaM) : kMaxSigmaM;
    if (!std::isfinite(fitted.amplitude_mps2)) return;
    model = fitted;
    // Drop the readings well above the fit: another peak's slope, not this source's.
    bool trimmed = false;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!used[i]) continue;
      const double e = points[i].du2 / (2.0 * model.sigma_u_m * model.sigma_u_m) +
                       points[i].dv2 / (2.0 * model.sigma_v_m * model.sigma_v_m);
      if (points[i].y - model.amplitude_mps2 * std::exp(-e) > params_.trim_sigmas * noise_sigma_mps2_) {
        used[i] = false;
        trimmed = true;
      }
    }
    if (!trimmed) break;
  }
}

void DeclaredField::Refit() {
  if (!dirty_) return;
  dirty_ = false;
  for (int pass = 0; pass < kBackfitPasses; ++pass) {
    for (std::size_t j = 0; j < models_.size(); ++j) Fit(j);
  }
}

}  // namespace swarmtwin
