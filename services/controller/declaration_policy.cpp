#include "services/controller/declaration_policy.hpp"

#include <algorithm>
#include <cstddef>

namespace swarmtwin {
namespace {

// split_peaks: the weaker of two sources, in cue amplitudes (k_sigma noise σ). The true second
// sources of split peaks in the generated sets were 1.7-7 e-4 m/s²; the false ones (a shadow or
// a flank reshaped) 1.1-1.4 e-4 m/s², at a cue of 1.0e-4.
constexpr double kSplitWeakerCues = 1.5;
// joint_fit: fits repeated from where a candidate's centre stopped at its limit.
constexpr int kJointRefits = 2;
// refine_declarations: refinements per declaration at most. Each moves a source by more than
// refine_min_shift_m and within max_shift_m of where it was declared, so a couple settle it; the
// bound keeps two robots' fits from answering each other without end.
constexpr int kMaxRefinements = 3;
// declare_fitted: a fitted source is declared only if this many robots have readings within its
// 1σ ellipse (two, as a niche), and names at most kMaxFittedNiche of them (the contract's
// MAX_NICHE_MEMBERS).
constexpr std::size_t kMinFittedWitnesses = 2;
constexpr std::size_t kMaxFittedNiche = 8;
// ... and only if its amplitude stands this many cues above the background: twice a cue, as it is
// declared without a climb. The false ones seen in the generated sets were 1.6-2.4e-4 m/s², most
// below 1.9e-4, the true 2.9-7.3e-4, at a cue of 1.0e-4 (1.5 cues, the split's: 2 false more).
constexpr double kFittedCues = 2.0;
// The refinement's fit adds an extra source while chi2 per reading stays above this (and below
// JointFitParams::adequate_chi2, 3, the fit explains the readings): a source with no peak of its
// own stretched into one model with its neighbour leaves 2-3 per reading; a lone source's fit
// leaves 1-1.5. The trials behind these rules: EXPERIMENTS.md §4, "The cases behind the
// controller's rules".
constexpr double kRefineGrowChi2 = 2.0;

}  // namespace

DeclaredFieldPolicy::DeclaredFieldPolicy(const Surface& surface, const DeclaredFieldPolicyParams& params)
    : surface_(surface),
      params_(params),
      field_(surface, params.cue.background_mps2, params.cue.noise_sigma_mps2, params.field) {}

void DeclaredFieldPolicy::Observe(const std::vector<Sample>& inbox_samples, const Sample& own) {
  for (const Sample& sample : inbox_samples) field_.Observe(sample);
  field_.Observe(own);
  if (++steps_since_refit_ >= params_.refit_period_steps) {
    field_.Refit();
    steps_since_refit_ = 0;
  }
}

void DeclaredFieldPolicy::AddSource(const SourceDeclaration& declaration) {
  declared_.push_back(declaration);
  field_.AddSource(declaration);
  field_.Refit();
}

double DeclaredFieldPolicy::Effective(const Uv& uv_S, double amplitude_mps2) const {
  return field_.Unexplained(uv_S, amplitude_mps2);
}

double DeclaredFieldPolicy::CueMargin(const Uv& uv_S) const { return field_.Uncertainty(uv_S); }

std::vector<std::pair<Uv, double>> DeclaredFieldPolicy::UnexplainedCues(double threshold_mps2) {
  field_.Refit();
  return field_.UnexplainedCues(threshold_mps2);
}

bool DeclaredFieldPolicy::NeedsSource(const NichePeak& peak) {
  return !params_.joint_fit || JointFitNeedsSource(peak);
}

bool DeclaredFieldPolicy::JointFitNeedsSource(const NichePeak& peak) {
  const Uv& peak_S = peak.peak_uv_S;
  if (joint_verdict_ && joint_verdict_->niche_id == peak.niche_id && joint_verdict_->peak_uv_S == peak_S) {
    return joint_verdict_->needs_source;
  }
  const JointFitParams& joint = params_.joint;
  const auto at_limit = [&](const CandidateFit& f) { return f.shift_m >= 0.95 * joint.max_shift_m; };
  CandidateFit fit = field_.FitCandidate(peak_S, peak.peak_mps2, joint);
  // A centre held at the limit of its shift is pulled elsewhere: the niche's peak is not the
  // source's own, but a misplaced neighbour's model may have pushed it off (a neighbour declared
  // between two sources). The fit is repeated from where it stopped, up to kJointRefits times;
  // a source found that way must also explain the readings (chi2 per reading adequate).
  bool refitted = false;
  for (int refit = 0; refit < kJointRefits && fit.declared_nearby > 0 && at_limit(fit); ++refit) {
    fit = field_.FitCandidate(fit.candidate.uv_S, fit.candidate.amplitude_mps2, joint);
    refitted = true;
  }
  JointVerdict verdict{peak.niche_id, peak_S, true, std::nullopt};
  if (fit.declared_nearby > 0) {
    // A revisit's climb starts on a declared source's flank by construction, as a refit's
    // candidate ends up beside one: where the joint fit leaves much unexplained (an obstacle's
    // shadow under a declared source's model), the chi2 drop alone declared false sources there.
    const bool adequate = !(refitted || peak.began_on_revisit) ||
                          fit.chi2_with <= joint.adequate_chi2 * static_cast<double>(fit.readings);
    verdict.needs_source = fit.chi2_without - fit.chi2_with >= params_.joint_min_chi2_drop &&
                           !at_limit(fit) && adequate &&
                           fit.nearest_other_m >= params_.declared_exclusion_m;
    // A centre behind an obstacle from the niche's peak was fitted to other readings than the
    // niche's (the fit leaves out the readings in a centre's shadow): the niche's peak is the
    // better place: refitted round a box, such a centre came to rest 1.3 m from a peak 0.26 m
    // from its source.
    if (verdict.needs_source && surface_.Contains(fit.candidate.uv_S) &&
        surface_.ObstaclesCrossed(peak_S, fit.candidate.uv_S) == 0) {
      verdict.fitted_uv_S = fit.candidate.uv_S;
    }
  }
  joint_verdict_ = verdict;
  return verdict.needs_source;
}

Uv DeclaredFieldPolicy::DeclaredPosition(const NichePeak& peak, const Uv& proposed_uv_S) const {
  Uv uv_S = proposed_uv_S;
  // Where the joint fit needed a source, at its fitted centre.
  if (params_.joint_fit && joint_verdict_ && joint_verdict_->niche_id == peak.niche_id &&
      joint_verdict_->fitted_uv_S) {
    uv_S = *joint_verdict_->fitted_uv_S;
  }
  if (const std::optional<Uv> split_S = SplitSource(peak)) uv_S = *split_S;
  return uv_S;
}

std::optional<Uv> DeclaredFieldPolicy::SplitSource(const NichePeak& peak) const {
  if (!params_.split_peaks) return std::nullopt;
  const Uv& peak_S = peak.peak_uv_S;
  const PeakSplit split = field_.SplitPeak(peak_S, peak.peak_mps2, params_.joint);
  // Two sources must explain the readings (chi2 per reading adequate), and the weaker stand
  // clear of the cue threshold: a pair that only reshapes an obstacle's shadow or a declared
  // source's misfit flank leaves much unexplained or makes a weak second source.
  const double readings = static_cast<double>(split.readings);
  const bool two = split.chi2_one - split.chi2_two >= params_.joint_min_chi2_drop &&
                   split.chi2_two <= params_.joint.adequate_chi2 * readings &&
                   surface_.Distance(split.stronger.uv_S, split.weaker.uv_S) >= params_.declared_exclusion_m &&
                   split.weaker.amplitude_mps2 >= kSplitWeakerCues * params_.cue.k_sigma * params_.cue.noise_sigma_mps2 &&
                   surface_.Contains(split.stronger.uv_S) && surface_.Contains(split.weaker.uv_S);
  if (!two) return std::nullopt;
  // The one of the two nearer the niche's peak: the other is left unexplained, a cue of its own.
  return surface_.Distance(peak_S, split.stronger.uv_S) <= surface_.Distance(peak_S, split.weaker.uv_S)
             ? split.stronger.uv_S
             : split.weaker.uv_S;
}

std::vector<SourceDeclaration> DeclaredFieldPolicy::Refine(RobotId self, double time_s, std::uint64_t& next_seq) {
  std::vector<SourceDeclaration> out;
  if (!params_.refine_declarations) return out;
  field_.Refit();
  // The declared models stay where the sources were declared, and each fit starts from there: a
  // refinement made while a neighbour is undeclared may have stretched towards it, and a model
  // moved there explained the neighbour away, which was then never declared. Such a refinement is
  // corrected by the next, once the neighbour is declared.
  std::vector<ExtraSource> extras;
  for (std::size_t k = 0; k < declared_.size(); ++k) {
    const SourceDeclaration& known = declared_[k];
    if (known.robot_id != self) continue;
    const auto published = published_.try_emplace(known.seq, Published{known.uv_S, 0}).first;
    if (published->second.refinements >= kMaxRefinements) continue;
    JointFitParams joint = params_.joint;
    joint.adequate_chi2 = std::min(joint.adequate_chi2, kRefineGrowChi2);
    const SourceRefinement fit = field_.RefineSource(k, joint);
    const Uv& refined_S = fit.uv_S;
    // Only a fit that explains the readings moves a source: one that leaves them unexplained may
    // have an undeclared neighbour too close for an extra source of its own, and have stretched
    // the declared one towards it. Without this check, one declaration in the 700 generated
    // scenarios came out false that is right with it (and one the other way round).
    const bool adequate = fit.chi2 <= params_.joint.adequate_chi2 * static_cast<double>(fit.readings);
    if (adequate && params_.declare_fitted) {
      for (const ExtraSource& extra : fit.extras) {
        if (NearestDeclared(extra.model.uv_S) == k) extras.push_back(extra);
      }
    }
    // An extra source nearer to where this one was declared than its refined centre has taken its
    // place in the fit and would push it off its source: the refinement is not published.
    const bool swapped = std::any_of(fit.extras.begin(), fit.extras.end(), [&](const ExtraSource& extra) {
      return surface_.Distance(extra.model.uv_S, known.uv_S) < fit.shift_m;
    });
    if (!adequate || swapped || !surface_.Contains(refined_S) ||
        surface_.Distance(refined_S, published->second.uv_S) <= params_.refine_min_shift_m) {
      continue;
    }
    SourceDeclaration refinement = known;
    refinement.seq = next_seq++;
    refinement.mission_time_s = time_s;
    refinement.uv_S = refined_S;
    refinement.refines_seq = known.seq;
    published->second = Published{refined_S, published->second.refinements + 1};
    out.push_back(refinement);
  }
  for (const ExtraSource& extra : extras) {
    if (!FitNeedsSource(extra)) continue;
    SourceDeclaration declaration;
    declaration.robot_id = self;
    declaration.seq = next_seq++;
    declaration.mission_time_s = time_s;
    declaration.uv_S = extra.model.uv_S;
    declaration.peak_mps2 = extra.peak_mps2;
    // The robots that sensed its core stand in for a niche's members (so the twin's fusion
    // takes it as agreed, SourceRegistry rule 2a): the declarer first, then at most
    // kMaxFittedNiche - 1 of the others.
    declaration.niche_members = {self};
    for (const RobotId& witness : extra.witnesses) {
      if (witness != self && declaration.niche_members.size() < kMaxFittedNiche) {
        declaration.niche_members.push_back(witness);
      }
    }
    AddSource(declaration);
    published_.try_emplace(declaration.seq, Published{declaration.uv_S, 0});
    out.push_back(declaration);
  }
  return out;
}

std::size_t DeclaredFieldPolicy::NearestDeclared(const Uv& uv_S) const {
  std::size_t nearest = 0;
  for (std::size_t k = 1; k < declared_.size(); ++k) {
    if (surface_.Distance(declared_[k].uv_S, uv_S) < surface_.Distance(declared_[nearest].uv_S, uv_S)) {
      nearest = k;
    }
  }
  return nearest;
}

bool DeclaredFieldPolicy::FitNeedsSource(const ExtraSource& extra) const {
  const Uv& uv_S = extra.model.uv_S;
  const bool clear = std::none_of(declared_.begin(), declared_.end(), [&](const SourceDeclaration& known) {
    return surface_.Distance(known.uv_S, uv_S) < params_.declared_exclusion_m;
  });
  return clear && extra.nearest_other_m >= params_.declared_exclusion_m && !extra.at_limit &&
         extra.chi2_drop >= params_.joint_min_chi2_drop &&
         extra.model.amplitude_mps2 >= kFittedCues * params_.cue.k_sigma * params_.cue.noise_sigma_mps2 &&
         extra.witnesses.size() >= kMinFittedWitnesses && surface_.Contains(uv_S) && surface_.IsInspectable(uv_S);
}

}  // namespace swarmtwin
