#include "services/controller/declared_field.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "services/common/error.hpp"
#include "services/common/range.hpp"
#include "services/common/format.hpp"

namespace swarmtwin {
namespace {

constexpr int kBackfitPasses = 2;
constexpr int kTrimRounds = 12;  // the kept readings settle in a few rounds; this bounds the rest
constexpr double kMinSigmaM = 0.05;
constexpr double kMaxSigmaM = 5.0;
constexpr int kJointIterations = 60;
constexpr int kParamsPerSource = 5;  // u, v, ln A, ln σu, ln σv
constexpr int kExtraRefits = 2;      // RefineSource: fits repeated from where an extra source stopped
// InShadow, the readings every fit here leaves out: a centre's shadow is widened by kShadowMarginM
// where its model is strong, within kShadowCoreSigmas prior σ of it (above e^-2 of its peak). The
// fitted models know no shadow, and a centre is known to a few centimetres (a declared one's p95
// error is 0.08 m; a candidate's is a niche's peak): a reading just outside the shadow edge drawn
// from the fitted centre may lie inside the true one, where its source is attenuated and the
// model over-predicts it by up to 0.7 of itself. Such readings beside a box's corner left 14 chi2
// per reading in a joint fit that needed the candidate by 100 000, and the revisit's adequacy
// rule refused it. Beyond the core the misfit is small and the readings hold a neighbour's peak:
// widened everywhere, the shadow of a centre 1.3 m away took the core of an undeclared source out
// of a refinement's fit. On the 700 generated scenarios a margin of 0.10-0.20 m gave 1-4 trials
// more (EXPERIMENTS.md §4, with the trials behind both halves of the rule).
constexpr double kShadowMarginM = 0.15;
constexpr double kShadowCoreSigmas = 2.0;

// The model's amplitude at uv_S, m/s² (0 beyond e^-30 of its peak).
double ModelValue(const Surface& surface, const SourceModel& model, const Uv& uv_S) {
  const Uv d_S = surface.Displacement(model.uv_S, uv_S);
  const double e = d_S.x() * d_S.x() / (2.0 * model.sigma_u_m * model.sigma_u_m) +
                   d_S.y() * d_S.y() / (2.0 * model.sigma_v_m * model.sigma_v_m);
  return e > 30.0 ? 0.0 : model.amplitude_mps2 * std::exp(-e);
}

// Sum of squared residuals, in noise σ units, of the sum of the models.
double Chi2(const Surface& surface, const std::vector<FitReading>& readings,
            const std::vector<SourceModel>& models, double sigma_mps2) {
  double chi2 = 0.0;
  for (const FitReading& r : readings) {
    double f = 0.0;
    for (const SourceModel& m : models) {
      const Uv d = surface.Displacement(m.uv_S, r.uv_S);
      const double eu = d.x() / m.sigma_u_m;
      const double ev = d.y() / m.sigma_v_m;
      f += m.amplitude_mps2 * std::exp(-0.5 * (eu * eu + ev * ev));
    }
    const double e = (r.y - f) / sigma_mps2;
    chi2 += e * e;
  }
  return chi2;
}

// Levenberg-Marquardt over every model's five parameters; widths stay within [kMinSigmaM,
// kMaxSigmaM] and each centre within max_shift_m of its anchor. Returns the fitted models and
// leaves their chi2 in *chi2.
std::vector<SourceModel> FitJointly(const Surface& surface, const std::vector<FitReading>& readings,
                                    std::vector<SourceModel> models, const std::vector<Uv>& anchors,
                                    double max_shift_m, double sigma_mps2, double* chi2) {
  const auto n_params = static_cast<Eigen::Index>(kParamsPerSource * models.size());
  const auto n = static_cast<Eigen::Index>(readings.size());
  *chi2 = Chi2(surface, readings, models, sigma_mps2);
  if (n == 0 || models.empty()) return models;
  const auto step = [&](const std::vector<SourceModel>& from, const Eigen::VectorXd& delta) {
    std::vector<SourceModel> to = from;
    for (std::size_t k = 0; k < to.size(); ++k) {
      const auto o = static_cast<Eigen::Index>(kParamsPerSource * k);
      const Uv moved_S = surface.Displacement(anchors[k], to[k].uv_S) + Uv(delta(o), delta(o + 1));
      const double shift_m = moved_S.norm();
      to[k].uv_S = surface.Normalize(anchors[k] +
                                     (shift_m > max_shift_m ? moved_S * (max_shift_m / shift_m) : moved_S));
      to[k].amplitude_mps2 *= std::exp(std::clamp(delta(o + 2), -2.0, 2.0));
      const auto scaled = [](double sigma_m, double log_step) {
        return std::clamp(sigma_m * std::exp(std::clamp(log_step, -1.0, 1.0)), kMinSigmaM, kMaxSigmaM);
      };
      to[k].sigma_u_m = scaled(to[k].sigma_u_m, delta(o + 3));
      to[k].sigma_v_m = scaled(to[k].sigma_v_m, delta(o + 4));
    }
    return to;
  };
  double lambda = 1e-3;
  Eigen::MatrixXd jacobian(n, n_params);
  Eigen::VectorXd residual(n);
  for (int iteration = 0; iteration < kJointIterations; ++iteration) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const FitReading& r = readings[static_cast<std::size_t>(i)];
      double f = 0.0;
      for (std::size_t k = 0; k < models.size(); ++k) {
        const SourceModel& m = models[k];
        const Uv d = surface.Displacement(m.uv_S, r.uv_S);
        const double eu = d.x() / m.sigma_u_m;
        const double ev = d.y() / m.sigma_v_m;
        const double g = m.amplitude_mps2 * std::exp(-0.5 * (eu * eu + ev * ev)) / sigma_mps2;
        f += g;
        const auto o = static_cast<Eigen::Index>(kParamsPerSource * k);
        // d(model)/d(parameter), in noise σ: centre, ln A, ln σu, ln σv.
        jacobian(i, o) = g * eu / m.sigma_u_m;
        jacobian(i, o + 1) = g * ev / m.sigma_v_m;
        jacobian(i, o + 2) = g;
        jacobian(i, o + 3) = g * eu * eu;
        jacobian(i, o + 4) = g * ev * ev;
      }
      residual(i) = r.y / sigma_mps2 - f;
    }
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * residual;
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * normal.diagonal() + Eigen::VectorXd::Constant(n_params, 1e-9);
      const Eigen::VectorXd delta = damped.ldlt().solve(gradient);
      if (!delta.allFinite()) break;
      std::vector<SourceModel> trial = step(models, delta);
      const double trial_chi2 = Chi2(surface, readings, trial, sigma_mps2);
      if (trial_chi2 < *chi2) {
        improved = (*chi2 - trial_chi2) > 1e-6 * *chi2;
        models = std::move(trial);
        *chi2 = trial_chi2;
        lambda = std::max(1e-7, lambda * 0.3);
        if (!improved) return models;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return models;
}

// Sources fitted jointly, each centre held near its anchor.
struct JointModels {
  std::vector<SourceModel> models;
  std::vector<Uv> anchors;
  double chi2{0.0};
  int extra_sources{0};
};

// Fits `fit` and, while it leaves the readings unexplained (chi2 per reading above
// joint.adequate_chi2), adds up to joint.max_extra_sources more sources, each seeded (of the prior's
// widths) at the worst-explained reading farther than 2 joint.max_shift_m from every point of
// clear_of, and kept if it lowers chi2: an undeclared neighbour that the fitted sources alone
// would stretch to, not a second model of one of their peaks.
JointModels FitGrowing(const Surface& surface, const std::vector<FitReading>& readings, JointModels fit,
                       const std::vector<Uv>& clear_of, const JointFitParams& joint, double sigma_mps2,
                       const SourceModel& prior_shape) {
  fit.models = FitJointly(surface, readings, std::move(fit.models), fit.anchors, joint.max_shift_m, sigma_mps2,
                          &fit.chi2);
  while (fit.extra_sources < joint.max_extra_sources &&
         fit.chi2 > joint.adequate_chi2 * static_cast<double>(readings.size())) {
    std::size_t worst = 0;
    double worst_residual = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < readings.size(); ++i) {
      const bool near_one = std::any_of(clear_of.begin(), clear_of.end(), [&](const Uv& c) {
        return surface.Distance(readings[i].uv_S, c) <= 2.0 * joint.max_shift_m;
      });
      if (near_one) continue;
      double f = 0.0;
      for (const SourceModel& m : fit.models) f += ModelValue(surface, m, readings[i].uv_S);
      if (readings[i].y - f > worst_residual) {
        worst_residual = readings[i].y - f;
        worst = i;
      }
    }
    if (!std::isfinite(worst_residual)) break;
    JointModels grown = fit;
    SourceModel extra = prior_shape;
    extra.uv_S = readings[worst].uv_S;
    extra.amplitude_mps2 = std::max(worst_residual, sigma_mps2);
    grown.models.push_back(extra);
    grown.anchors.push_back(readings[worst].uv_S);
    grown.models = FitJointly(surface, readings, std::move(grown.models), grown.anchors, joint.max_shift_m,
                              sigma_mps2, &grown.chi2);
    if (!(grown.chi2 < fit.chi2)) break;
    fit = std::move(grown);
    ++fit.extra_sources;
  }
  return fit;
}

}  // namespace

DeclaredField::DeclaredField(const Surface& surface, double background_mps2, double noise_sigma_mps2,
                             DeclaredFieldParams params)
    : surface_(surface),
      background_mps2_(background_mps2),
      noise_sigma_mps2_(noise_sigma_mps2),
      params_(params) {
  RequireIn(noise_sigma_mps2, Above(0.0), "DeclaredField: noise_sigma_mps2");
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

bool DeclaredField::InShadow(const Uv& centre_uv_S, const Uv& uv_S) const {
  const Uv d_S = surface_.Displacement(centre_uv_S, uv_S);
  const double eu = d_S.x() / params_.prior_sigma_u_m;
  const double ev = d_S.y() / params_.prior_sigma_v_m;
  const bool core = eu * eu + ev * ev <= kShadowCoreSigmas * kShadowCoreSigmas;
  return surface_.ObstaclesCrossed(centre_uv_S, uv_S, core ? kShadowMarginM : 0.0) > 0;
}

double DeclaredField::ModelAt(const SourceModel& model, const Uv& uv_S) const {
  return ModelValue(surface_, model, uv_S);
}

double DeclaredField::Explained(const Uv& uv_S) const {
  double sum = 0.0;
  for (const SourceModel& model : models_) sum += ModelAt(model, uv_S);
  return sum;
}

std::vector<std::pair<Uv, double>> DeclaredField::UnexplainedCues(double threshold_mps2) const {
  std::vector<std::pair<Uv, double>> cues;
  for (const auto& [key, reading] : readings_) {
    const auto& [uv_S, amplitude_mps2] = reading;
    const double explained_mps2 = Explained(uv_S);
    const double unexplained_mps2 = amplitude_mps2 - explained_mps2;
    if (unexplained_mps2 > threshold_mps2 + params_.model_uncertainty * explained_mps2) {
      cues.emplace_back(uv_S, unexplained_mps2);
    }
  }
  return cues;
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
    if (InShadow(model.uv_S, uv_S)) continue;
    double y = amplitude - background_mps2_;
    for (std::size_t k = 0; k < models_.size(); ++k) {
      if (k != source) y -= ModelAt(models_[k], uv_S);
    }
    if (y > floor_mps2) points.push_back({d_S.x() * d_S.x(), d_S.y() * d_S.y(), y});
  }

  const double su0 = params_.prior_sigma_u_m;
  const double sv0 = params_.prior_sigma_v_m;
  // Trimming judges every reading afresh against the last fit, starting from the prior's shape at
  // the declared peak: readings well above it (another peak's slope, not this source's) are left
  // out of the next fit, and readings the wider fit now explains come back. Starting from every
  // reading instead let a neighbour that a niche was climbing (hundreds of readings on its peak,
  // 0.8 m away) outweigh the source's own flanks: the fit widened until it explained the
  // neighbour, and its niche lost the peak it was confirming.
  SourceModel reference = model;
  reference.amplitude_mps2 = a0;
  reference.sigma_u_m = su0;
  reference.sigma_v_m = sv0;
  std::vector<bool> used(points.size(), false);
  for (int round = 0; round < kTrimRounds; ++round) {
    bool changed = false;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double e = points[i].du2 / (2.0 * reference.sigma_u_m * reference.sigma_u_m) +
                       points[i].dv2 / (2.0 * reference.sigma_v_m * reference.sigma_v_m);
      const bool keep = points[i].y - reference.amplitude_mps2 * std::exp(-e) <=
                        params_.trim_sigmas * noise_sigma_mps2_;
      changed = changed || keep != used[i];
      used[i] = keep;
    }
    if (round > 0 && !changed) break;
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
    reference = fitted;
  }
}

CandidateFit DeclaredField::FitCandidate(const Uv& candidate_uv_S, double residual_mps2,
                                         const JointFitParams& joint) const {
  const std::vector<std::size_t> nearby = Nearby(candidate_uv_S);
  CandidateFit fit;
  fit.declared_nearby = nearby.size();
  if (nearby.empty()) return fit;
  std::vector<Uv> centres{candidate_uv_S};
  for (std::size_t k : nearby) centres.push_back(models_[k].uv_S);
  const std::vector<FitReading> readings = ReadingsAround(centres, nearby);
  fit.readings = readings.size();
  const SourceModel prior_shape{candidate_uv_S, 0.0, params_.prior_sigma_u_m, params_.prior_sigma_v_m};
  // With the candidate: the declared sources (anchored where they are declared), the candidate,
  // and the undeclared neighbours that the candidate alone would stretch to.
  JointModels with;
  for (std::size_t k : nearby) {
    with.models.push_back(models_[k]);
    with.anchors.push_back(models_[k].uv_S);
  }
  SourceModel candidate = prior_shape;
  candidate.amplitude_mps2 = std::max(residual_mps2, noise_sigma_mps2_);
  with.models.push_back(candidate);
  with.anchors.push_back(candidate_uv_S);
  const std::size_t index = with.models.size() - 1;
  with = FitGrowing(surface_, readings, std::move(with), {candidate_uv_S}, joint, noise_sigma_mps2_, prior_shape);
  fit.chi2_with = with.chi2;
  fit.extra_sources = with.extra_sources;
  // Without it: the same sources but the candidate, from where the fit with it left them.
  std::vector<SourceModel> without = with.models;
  std::vector<Uv> without_anchors = with.anchors;
  without.erase(without.begin() + static_cast<std::ptrdiff_t>(index));
  without_anchors.erase(without_anchors.begin() + static_cast<std::ptrdiff_t>(index));
  FitJointly(surface_, readings, std::move(without), without_anchors, joint.max_shift_m, noise_sigma_mps2_,
             &fit.chi2_without);
  fit.candidate = with.models[index];
  fit.shift_m = surface_.Distance(candidate_uv_S, fit.candidate.uv_S);
  // A candidate is a second model of a declared source only if it lies near both where that
  // source was declared (its anchor) and where the fit moved its model. A weak declaration's model,
  // free to shift, is dragged towards a stronger peak beside it (a shell's side lobe, declared
  // first 0.5-0.7 m from its source, came to rest 0.2 m from the source's candidate). A
  // declaration made between two sources, 0.4 m from each, is fitted onto its own: the other's
  // candidate lies near where it was declared but not near its model. An undeclared extra source
  // has no place but the fit's.
  fit.nearest_other_m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < with.models.size(); ++k) {
    if (k == index) continue;
    double distance_m = surface_.Distance(with.models[k].uv_S, fit.candidate.uv_S);
    if (k < nearby.size()) distance_m = std::max(distance_m, surface_.Distance(with.anchors[k], fit.candidate.uv_S));
    fit.nearest_other_m = std::min(fit.nearest_other_m, distance_m);
  }
  return fit;
}

SourceRefinement DeclaredField::RefineSource(std::size_t index, const JointFitParams& joint) const {
  if (index >= models_.size()) {
    ThrowInvalidArgument("DeclaredField::RefineSource: source " + std::to_string(index) +
                         " is not declared; expected an index below " + std::to_string(models_.size()));
  }
  const std::vector<std::size_t> nearby = Nearby(models_[index].uv_S);
  JointModels fit;
  std::vector<Uv> centres;
  std::size_t position = 0;
  for (std::size_t k : nearby) {
    if (k == index) position = fit.models.size();
    fit.models.push_back(models_[k]);
    fit.anchors.push_back(models_[k].uv_S);
    centres.push_back(models_[k].uv_S);
  }
  const std::vector<FitReading> readings = ReadingsAround(centres, nearby);
  const SourceModel prior_shape{models_[index].uv_S, 0.0, params_.prior_sigma_u_m, params_.prior_sigma_v_m};
  fit = FitGrowing(surface_, readings, std::move(fit), centres, joint, noise_sigma_mps2_, prior_shape);
  // An extra source is seeded at the worst-explained reading; one that stopped at its shift limit
  // is refitted from there (at most twice), so that it can reach the source pulling it.
  for (int refit = 0; refit < kExtraRefits; ++refit) {
    bool moved = false;
    for (std::size_t j = nearby.size(); j < fit.models.size(); ++j) {
      if (surface_.Distance(fit.anchors[j], fit.models[j].uv_S) < joint.max_shift_m - 1e-6) continue;
      fit.anchors[j] = fit.models[j].uv_S;
      moved = true;
    }
    if (!moved) break;
    fit.models = FitJointly(surface_, readings, std::move(fit.models), fit.anchors, joint.max_shift_m,
                            noise_sigma_mps2_, &fit.chi2);
  }
  // An extra source that ended within max_shift_m of another source of the fit models that one's
  // peak a second time: it is dropped and the rest refitted. Kept, it let the declared source slide
  // onto a neighbour's peak when the neighbour's extra was left out to judge it, and that
  // neighbour's chi2 drop came out at 2 instead of 45 000.
  bool dropped = false;
  for (std::size_t j = fit.models.size(); j-- > nearby.size();) {
    const bool twice = std::any_of(fit.models.begin(), fit.models.end(), [&](const SourceModel& other) {
      return &other != &fit.models[j] && surface_.Distance(other.uv_S, fit.models[j].uv_S) < joint.max_shift_m;
    });
    if (!twice) continue;
    fit.models.erase(fit.models.begin() + static_cast<std::ptrdiff_t>(j));
    fit.anchors.erase(fit.anchors.begin() + static_cast<std::ptrdiff_t>(j));
    dropped = true;
  }
  if (dropped) {
    fit.models = FitJointly(surface_, readings, std::move(fit.models), fit.anchors, joint.max_shift_m,
                            noise_sigma_mps2_, &fit.chi2);
  }
  const Uv& uv_S = fit.models[position].uv_S;
  SourceRefinement refinement{uv_S, surface_.Distance(models_[index].uv_S, uv_S), readings.size(), fit.chi2, {}};
  // Each extra source is judged by how much the fit of the rest, refitted, loses without it.
  for (std::size_t j = nearby.size(); j < fit.models.size(); ++j) {
    std::vector<SourceModel> rest = fit.models;
    std::vector<Uv> anchors = fit.anchors;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(j));
    anchors.erase(anchors.begin() + static_cast<std::ptrdiff_t>(j));
    double chi2_without = 0.0;
    FitJointly(surface_, readings, std::move(rest), anchors, joint.max_shift_m, noise_sigma_mps2_, &chi2_without);
    ExtraSource extra{fit.models[j], chi2_without - fit.chi2,
                      surface_.Distance(fit.anchors[j], fit.models[j].uv_S) >= joint.max_shift_m - 1e-6,
                      std::numeric_limits<double>::infinity(), background_mps2_};
    for (std::size_t k = 0; k < fit.models.size(); ++k) {
      extra.peak_mps2 += ModelAt(fit.models[k], fit.models[j].uv_S);
      if (k != j) extra.nearest_other_m = std::min(extra.nearest_other_m, surface_.Distance(fit.models[k].uv_S, fit.models[j].uv_S));
    }
    extra.witnesses = RobotsWithinOneSigma(fit.models[j]);
    refinement.extras.push_back(std::move(extra));
  }
  return refinement;
}

std::vector<RobotId> DeclaredField::RobotsWithinOneSigma(const SourceModel& model) const {
  std::vector<RobotId> robots;
  for (const auto& [key, reading] : readings_) {
    const Uv d_S = surface_.Displacement(model.uv_S, reading.first);
    const double eu = d_S.x() / model.sigma_u_m;
    const double ev = d_S.y() / model.sigma_v_m;
    const RobotId robot(key.first);
    if (eu * eu + ev * ev <= 1.0 && std::find(robots.begin(), robots.end(), robot) == robots.end()) {
      robots.push_back(robot);
    }
  }
  std::sort(robots.begin(), robots.end());
  return robots;
}

std::vector<std::size_t> DeclaredField::Nearby(const Uv& uv_S) const {
  std::vector<std::size_t> nearby;
  for (std::size_t k = 0; k < models_.size(); ++k) {
    if (surface_.Distance(models_[k].uv_S, uv_S) <= 2.0 * params_.radius_m) nearby.push_back(k);
  }
  return nearby;
}

std::vector<FitReading> DeclaredField::ReadingsAround(const std::vector<Uv>& centres,
                                                      const std::vector<std::size_t>& fitted) const {
  std::vector<FitReading> readings;
  for (const auto& [key, reading] : readings_) {
    const auto& [uv_S, amplitude] = reading;
    bool near = false;
    bool shadowed = false;
    for (const Uv& c : centres) {
      if (surface_.Distance(c, uv_S) > params_.radius_m) continue;
      near = true;
      shadowed = shadowed || InShadow(c, uv_S);
    }
    if (!near || shadowed) continue;
    double y = amplitude - background_mps2_;
    for (std::size_t k = 0; k < models_.size(); ++k) {
      if (std::find(fitted.begin(), fitted.end(), k) == fitted.end()) y -= ModelAt(models_[k], uv_S);
    }
    readings.push_back({uv_S, y});
  }
  return readings;
}

PeakSplit DeclaredField::SplitPeak(const Uv& peak_uv_S, double residual_mps2,
                                   const JointFitParams& joint) const {
  std::vector<FitReading> readings;
  for (const auto& [key, reading] : readings_) {
    const auto& [uv_S, amplitude] = reading;
    if (surface_.Distance(peak_uv_S, uv_S) > joint.split_radius_m || InShadow(peak_uv_S, uv_S)) {
      continue;
    }
    readings.push_back({uv_S, amplitude - background_mps2_ - Explained(uv_S)});
  }
  PeakSplit split;
  split.readings = readings.size();
  const auto fitted = [&](std::vector<SourceModel> models, double* chi2) {
    std::vector<Uv> anchors;
    for (const SourceModel& m : models) anchors.push_back(m.uv_S);
    return FitJointly(surface_, readings, std::move(models), anchors, joint.max_shift_m, noise_sigma_mps2_, chi2);
  };
  const double amplitude_mps2 = std::max(residual_mps2 - background_mps2_, noise_sigma_mps2_);
  split.one = fitted({SourceModel{peak_uv_S, amplitude_mps2, params_.prior_sigma_u_m, params_.prior_sigma_v_m}},
                     &split.chi2_one)[0];
  split.chi2_two = std::numeric_limits<double>::infinity();
  for (const Uv& axis : {Uv(1.0, 0.0), Uv(0.0, 1.0)}) {
    const double offset_m = 0.5 * (axis.x() * split.one.sigma_u_m + axis.y() * split.one.sigma_v_m);
    std::vector<SourceModel> pair;
    for (const double side : {-1.0, 1.0}) {
      pair.push_back(SourceModel{surface_.Normalize(split.one.uv_S + side * offset_m * axis),
                                 0.7 * split.one.amplitude_mps2, params_.prior_sigma_u_m, params_.prior_sigma_v_m});
    }
    double chi2 = 0.0;
    pair = fitted(pair, &chi2);
    if (chi2 < split.chi2_two) {
      split.chi2_two = chi2;
      const bool first = pair[0].amplitude_mps2 >= pair[1].amplitude_mps2;
      split.stronger = pair[first ? 0 : 1];
      split.weaker = pair[first ? 1 : 0];
    }
  }
  return split;
}

void DeclaredField::Refit() {
  if (!dirty_) return;
  dirty_ = false;
  for (int pass = 0; pass < kBackfitPasses; ++pass) {
    for (std::size_t j = 0; j < models_.size(); ++j) Fit(j);
  }
}

}  // namespace swarmtwin
