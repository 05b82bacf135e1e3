#pragma once
/// A model of what the declared sources contribute to the readings, so that a robot can tell a
/// second source close to a declared one from that one's flank (`sweep.explain_declared`): the
/// reading minus the model is what no declared source explains. Each declared source is modelled
/// as an axis-aligned Gaussian around its declared position, amplitude and widths (along u and
/// v) fitted to the swarm's readings around it:
///   ln(r - background - others) = ln A - du² / 2σu² - dv² / 2σv²
/// is linear in (ln A, 1/2σu², 1/2σv²), so each fit is a 3 x 3 weighted least squares (weight
/// (r - b)², the inverse variance of the log of a noisy reading), with readings above
/// floor_sigmas noise σ only, none behind an obstacle as seen from the source (its shadow, which
/// the model does not have: there it over-explains, which hides nothing new; near the source
/// widened by 0.15 m, as every fit here does, InShadow), a weak prior
/// (prior_*) that keeps it defined when the readings lie along one lane, and trimming: readings
/// well above the model (another peak's slope) are left out and the fit repeated, each round
/// judging every reading against the last fit, the first against the prior's shape. The sources are fitted in turn, each against the readings minus
/// the others' models (backfitting), so that the readings of two close sources are shared out.
///
/// Readings are kept by (robot, seq), so the model depends only on which readings arrived, not on
/// their order (the simulator and the same mission over DDS give bit-identical fits). Positions
/// are surface (u, v) metres, amplitudes m/s². Thread-compatible, not thread-safe.

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "services/common/id.hpp"
#include "services/geometry/surface.hpp"
#include "services/messages/swarm_messages.hpp"

namespace swarmtwin {

/// Defaults and why:
/// - radius_m = 1.5: readings within this of a declared source are fitted (the paper field's cue
///   reaches ~1.3 m along the cylinder).
/// - floor_sigmas = 10: below 10 σ above the background the log of a reading is too noisy.
/// - prior_sigma_u_m, prior_sigma_v_m = 0.35, 0.7: the paper's source; prior_weight = 4: worth
///   about four readings at the peak, so a handful of readings around the peak outweighs it.
/// - trim_sigmas = 5: a reading more than 5 noise σ above the model belongs to something else.
/// The prior enters as virtual readings of a source of the prior's widths and the declared
/// amplitude, at its peak and one σ out along u and v, together worth prior_weight readings.
/// The centre stays at the declared position: fitted freely, it slid onto the ridge between two
/// close peaks and explained both.
struct DeclaredFieldParams {
  double radius_m{1.5};
  double floor_sigmas{10.0};
  double prior_sigma_u_m{0.35};
  double prior_sigma_v_m{0.7};
  double prior_weight{4.0};
  double trim_sigmas{5.0};
  /// How far off a model may be, as a fraction of what it explains: a cue must stand this much
  /// above the cue threshold where declared sources contribute (Uncertainty), so that a misfit
  /// flank (a source partly in an obstacle's shadow during the fit) does not start a climb.
  /// 0.5: half the false declarations of 0.25 at the same finds (EXPERIMENTS.md §4).
  double model_uncertainty{0.5};
  /// Readings kept at most (those above the floor: the cue regions'); later ones are dropped.
  int max_readings{20000};
};

/// One declared source's fitted Gaussian.
struct SourceModel {
  Uv uv_S{0.0, 0.0};
  double amplitude_mps2{0.0};  ///< above the background
  double sigma_u_m{0.35};
  double sigma_v_m{0.7};
};

/// How DeclaredField::FitCandidate fits. Defaults and why:
/// - max_shift_m = 0.5: a declared position is off by less (the match radius); held there, a
///   declared source cannot wander over to explain the candidate's readings.
/// - adequate_chi2 = 3: chi2 per reading of a fit that explains the readings (1 is pure noise);
///   above it, an undeclared neighbour is left over, and an extra source is added for it.
/// - max_extra_sources = 2.
/// - split_radius_m = 0.7 (SplitPeak): the cores of two sources 0.9-1.2 m apart, whose fields
///   merge into one maximum between them, lie within it; at 1.5 m a neighbour's flank made one
///   source look like two.
struct JointFitParams {
  double max_shift_m{0.5};
  double adequate_chi2{3.0};
  int max_extra_sources{2};
  double split_radius_m{0.7};
};

/// What a joint fit of the readings around a candidate second source says (DeclaredField::
/// FitCandidate). chi2 values are sums of squared residuals in noise σ units.
struct CandidateFit {
  std::size_t declared_nearby{0};  ///< declared sources fitted with it (0: nothing was fitted)
  std::size_t readings{0};         ///< readings fitted
  int extra_sources{0};            ///< undeclared neighbours added to both fits
  double chi2_without{0.0};        ///< every source but the candidate
  double chi2_with{0.0};           ///< the same and the candidate
  SourceModel candidate;           ///< the candidate's fitted Gaussian
  double shift_m{0.0};             ///< how far its centre moved (at most max_shift_m)
  double nearest_other_m{0.0};     ///< from its centre to the nearest other source (a declared one: the farther of where declared and where fitted)
};

/// What DeclaredField::SplitPeak says about a peak. chi2 in noise σ units.
struct PeakSplit {
  std::size_t readings{0};
  double chi2_one{0.0};  ///< one source at the peak
  double chi2_two{0.0};  ///< the better pair
  SourceModel one;
  SourceModel stronger;  ///< of the pair
  SourceModel weaker;
};

/// An undeclared source that a joint fit added (JointFitParams::max_extra_sources).
struct ExtraSource {
  SourceModel model;
  double chi2_drop{0.0};   ///< how much worse the fit is without it, refitted (noise σ units)
  bool at_limit{false};    ///< its centre stopped at max_shift_m from where it was seeded
  double nearest_other_m{0.0};  ///< from its centre to the nearest other source of the fit
  double peak_mps2{0.0};   ///< what the fit predicts a reading at its centre to be (background included)
  std::vector<RobotId> witnesses;  ///< the robots with readings within its 1σ ellipse, ascending
};

/// What DeclaredField::RefineSource says about a declared source. chi2 in noise σ units.
struct SourceRefinement {
  Uv uv_S{0.0, 0.0};  ///< its fitted centre
  double shift_m{0.0};  ///< from where it was declared (at most max_shift_m)
  std::size_t readings{0};
  double chi2{0.0};  ///< of the fit of it, its declared neighbours and the extra sources
  std::vector<ExtraSource> extras;  ///< the undeclared neighbours the fit added
};

/// A reading as the joint fits see it (surface (u, v) metres).
struct FitReading {
  Uv uv_S;
  double y;  ///< above the background and the models kept fixed, m/s²
};

class DeclaredField {
 public:
  /// surface must outlive it; params as ControllerParams::Validate allows (the parameter table).
  /// @throws swarmtwin::Error (kInvalidArgument) unless noise_sigma_mps2 > 0.
  DeclaredField(const Surface& surface, double background_mps2, double noise_sigma_mps2,
                DeclaredFieldParams params);

  /// A source was declared: model it from the readings kept so far (and from later ones).
  void AddSource(const SourceDeclaration& declaration);
  /// A reading of the swarm (any robot's, own included); kept if it is above the floor (for the
  /// sources declared now or later). Duplicates are ignored.
  void Observe(const Sample& sample);
  /// Refits every source if readings or sources were added since the last fit.
  void Refit();

  /// What the declared sources contribute at uv_S, m/s².
  double Explained(const Uv& uv_S) const;
  /// reading minus Explained(uv_S): what is left for an undeclared source (and the background).
  double Unexplained(const Uv& uv_S, double reading_mps2) const { return reading_mps2 - Explained(uv_S); }
  /// model_uncertainty x Explained(uv_S), m/s².
  double Uncertainty(const Uv& uv_S) const { return params_.model_uncertainty * Explained(uv_S); }
  const std::vector<SourceModel>& models() const { return models_; }
  /// The kept readings that the declared sources leave above a cue: Unexplained(uv, r) >
  /// threshold_mps2 + Uncertainty(uv), as (position, unexplained amplitude), in (robot, seq)
  /// order. A source with no peak of its own beside a declared one shows here once that one's
  /// model is fitted, though its readings were taken before (SweepParams::revisit).
  std::vector<std::pair<Uv, double>> UnexplainedCues(double threshold_mps2) const;
  /// Tells a second source next to declared ones from a misfit of theirs. The readings within
  /// radius_m of the candidate or of a declared source within 2 radius_m of it (none in the
  /// shadow, InShadow, of one of those centres within radius_m) are fitted by Levenberg-Marquardt on the
  /// amplitudes themselves, every amplitude and width free and every centre within
  /// joint.max_shift_m of where it started: with the nearby declared sources and the candidate
  /// (started at `residual_mps2` and the prior widths), adding extra sources while readings stay
  /// unexplained; then without the candidate. A misfit of the log-linear fits (a centre declared
  /// a little off, a flank the trimming cut) is gone from the fit without the candidate; a second
  /// source is not. The other declared sources' models are taken off as they are.
  /// Deterministic: the readings are visited in (robot, seq) order.
  CandidateFit FitCandidate(const Uv& candidate_uv_S, double residual_mps2,
                            const JointFitParams& joint) const;
  /// One source at a peak of the unexplained readings, or two whose fields merge into that one
  /// maximum: the readings within joint.split_radius_m of peak_uv_S (none in its shadow, InShadow), minus
  /// every declared model, fitted by Levenberg-Marquardt with one source (started at the peak,
  /// `residual_mps2` and the prior widths) and with two, started either side of the one's centre
  /// along u and along v (the better of the two kept); every centre within joint.max_shift_m of
  /// where it started. Deterministic, as FitCandidate.
  PeakSplit SplitPeak(const Uv& peak_uv_S, double residual_mps2, const JointFitParams& joint) const;
  /// Where the readings put declared source `index` (in AddSource order) now: the readings within
  /// radius_m of it or of a declared source within 2 radius_m of it (those of FitCandidate's shadow
  /// rule left out) fitted by Levenberg-Marquardt as in FitCandidate, those sources
  /// and up to joint.max_extra_sources undeclared neighbours (seeded at the worst-explained
  /// reading farther than 2 joint.max_shift_m from every one of them) with every parameter free
  /// and each declared centre within joint.max_shift_m of where it was declared. A declaration
  /// made between two sources whose fields merge, or pulled by an undeclared neighbour, moves to
  /// its own source once the neighbour's readings (or declaration) are in. The extra sources are
  /// returned (SourceRefinement::extras), each refitted from where it stopped if that was at its
  /// shift limit (twice at most), with how much chi2 rises without it and the robots whose
  /// readings lie within its 1σ ellipse; one that ends within joint.max_shift_m of another source
  /// of the fit (a second model of its peak) is dropped. Deterministic, as FitCandidate.
  /// @throws swarmtwin::Error (kInvalidArgument) if index is not a declared source.
  SourceRefinement RefineSource(std::size_t index, const JointFitParams& joint) const;

 private:
  double ModelAt(const SourceModel& model, const Uv& uv_S) const;
  /// Behind an obstacle from centre_uv_S, or within 0.15 m of its shadow where the centre's prior
  /// model is above e^-2 of its peak (declared_field.cpp says why).
  bool InShadow(const Uv& centre_uv_S, const Uv& uv_S) const;
  void Fit(std::size_t source);
  /// The declared sources within 2 radius_m of uv_S.
  std::vector<std::size_t> Nearby(const Uv& uv_S) const;
  /// The robots with a kept reading within model's 1σ ellipse, ascending.
  std::vector<RobotId> RobotsWithinOneSigma(const SourceModel& model) const;
  /// The readings (above the background) within radius_m of any of `centres`, none in the shadow
  /// of one of them within radius_m (InShadow), less the models of the declared sources not in
  /// `fitted`.
  std::vector<FitReading> ReadingsAround(const std::vector<Uv>& centres, const std::vector<std::size_t>& fitted) const;

  const Surface& surface_;
  double background_mps2_;
  double noise_sigma_mps2_;
  DeclaredFieldParams params_;
  std::vector<SourceModel> models_;
  std::vector<double> declared_amplitude_;  // each source's, above the background (the prior's)
  // The readings above the floor, by (robot, seq): positions and amplitudes.
  std::map<std::pair<std::uint32_t, std::uint64_t>, std::pair<Uv, double>> readings_;
  bool dirty_{false};
};

}  // namespace swarmtwin
