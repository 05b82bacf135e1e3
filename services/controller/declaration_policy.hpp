#pragma once
/// How a robot judges readings against the sources already declared, and where it declares a new
/// one: the declaration policy that the controller (services/controller/controller.hpp) composes
/// with its walk. Two implementations, chosen once at construction:
/// - RawReadingsPolicy (the paper, and the sweep with `sweep.explain_declared` false): readings
///   are taken as they are, every confirmed niche is a source, declared where the niche put it.
/// - DeclaredFieldPolicy (the sweep's default): readings are taken minus what the declared
///   sources' fitted models explain (services/controller/declared_field.hpp), and the joint-fit,
///   split, refine and declare-fitted rules decide whether and where to declare.
///
/// Positions are surface (u, v) metres, amplitudes m/s². The policy sees only what a robot has:
/// the swarm's readings and declarations. Thread-compatible, not thread-safe.

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "services/common/id.hpp"
#include "services/controller/cue.hpp"
#include "services/controller/declared_field.hpp"
#include "services/geometry/surface.hpp"
#include "services/messages/swarm_messages.hpp"

namespace swarmtwin {

/// The niche's peak that a confirmation is about: which niche, its best reading (as the policy's
/// Effective readings put it), and whether the niche began on a revisit of an unexplained cue.
struct NichePeak {
  std::uint64_t niche_id{0};
  Uv peak_uv_S{0.0, 0.0};
  double peak_mps2{0.0};
  bool began_on_revisit{false};
};

class DeclarationPolicy {
 public:
  virtual ~DeclarationPolicy() = default;

  /// The readings of one step: the inbox's samples, then the robot's own reading.
  virtual void Observe(const std::vector<Sample>& inbox_samples, const Sample& own) = 0;
  /// A source was declared (by anyone, own declarations included; not refinements).
  virtual void AddSource(const SourceDeclaration& declaration) = 0;
  /// The reading the algorithm works with at uv_S (cues, PSO, confirmation).
  virtual double Effective(const Uv& uv_S, double amplitude_mps2) const = 0;
  /// How far above the cue threshold an Effective reading at uv_S must stand to be a cue, m/s².
  virtual double CueMargin(const Uv& uv_S) const = 0;
  /// The kept readings that the declared sources leave above threshold_mps2 + CueMargin, as
  /// (position, unexplained amplitude); empty where the policy keeps no readings.
  virtual std::vector<std::pair<Uv, double>> UnexplainedCues(double threshold_mps2) = 0;

  /// Asked once the niche's bracket is complete and both members agree: is the niche's peak a
  /// source of its own, not what declared sources explain?
  virtual bool NeedsSource(const NichePeak& peak) = 0;
  /// Where to declare the niche's source, given the walk's estimate `proposed_uv_S`.
  virtual Uv DeclaredPosition(const NichePeak& peak, const Uv& proposed_uv_S) const = 0;
  /// Once the robot's walk is done: refinements of the sources `self` declared (refines_seq set)
  /// and declarations of undeclared sources the refinements' fits need (already added to the
  /// policy), in the order to publish, with seqs drawn from next_seq and time time_s.
  virtual std::vector<SourceDeclaration> Refine(RobotId self, double time_s, std::uint64_t& next_seq) = 0;
};

/// Readings as they are: every confirmed niche is a source.
class RawReadingsPolicy final : public DeclarationPolicy {
 public:
  void Observe(const std::vector<Sample>&, const Sample&) override {}
  void AddSource(const SourceDeclaration&) override {}
  double Effective(const Uv&, double amplitude_mps2) const override { return amplitude_mps2; }
  double CueMargin(const Uv&) const override { return 0.0; }
  std::vector<std::pair<Uv, double>> UnexplainedCues(double) override { return {}; }
  bool NeedsSource(const NichePeak&) override { return true; }
  Uv DeclaredPosition(const NichePeak&, const Uv& proposed_uv_S) const override { return proposed_uv_S; }
  std::vector<SourceDeclaration> Refine(RobotId, double, std::uint64_t&) override { return {}; }
};

/// What DeclaredFieldPolicy needs (the controller fills it from SweepParams and CueParams).
/// SweepParams (services/controller/sweep.hpp) documents each rule, its default and why.
struct DeclaredFieldPolicyParams {
  CueParams cue;
  DeclaredFieldParams field;
  /// The models are refitted at most once per this many steps.
  int refit_period_steps{10};
  /// No two declared sources closer than this (m).
  double declared_exclusion_m{0.5};
  /// A niche's peak beside declared sources is declared only if their joint fit needs it.
  bool joint_fit{true};
  double joint_min_chi2_drop{1000.0};
  JointFitParams joint;
  /// Two sources merged into one maximum are told apart.
  bool split_peaks{true};
  /// Own declarations are refined once the walk is done, moved by more than refine_min_shift_m.
  bool refine_declarations{true};
  double refine_min_shift_m{0.1};
  /// Undeclared sources a refinement's fit needs are declared.
  bool declare_fitted{true};
};

/// Readings minus the declared sources' fitted models (DeclaredField), and the rules that judge
/// a niche's peak against them.
class DeclaredFieldPolicy final : public DeclarationPolicy {
 public:
  /// surface must outlive the policy; params as ControllerParams::Validate allows.
  DeclaredFieldPolicy(const Surface& surface, const DeclaredFieldPolicyParams& params);

  void Observe(const std::vector<Sample>& inbox_samples, const Sample& own) override;
  void AddSource(const SourceDeclaration& declaration) override;
  double Effective(const Uv& uv_S, double amplitude_mps2) const override;
  double CueMargin(const Uv& uv_S) const override;
  std::vector<std::pair<Uv, double>> UnexplainedCues(double threshold_mps2) override;
  bool NeedsSource(const NichePeak& peak) override;
  Uv DeclaredPosition(const NichePeak& peak, const Uv& proposed_uv_S) const override;
  std::vector<SourceDeclaration> Refine(RobotId self, double time_s, std::uint64_t& next_seq) override;

  const DeclaredField& field() const { return field_; }

 private:
  /// joint_fit: the joint fit around the niche's peak needs a source there.
  bool JointFitNeedsSource(const NichePeak& peak);
  /// split_peaks: where the niche's peak is two sources merged into one maximum, the centre of
  /// the one nearer the peak.
  std::optional<Uv> SplitSource(const NichePeak& peak) const;
  /// Whether an undeclared source of a refinement's fit is to be declared (declare_fitted).
  bool FitNeedsSource(const ExtraSource& extra) const;
  /// Index in declared_ of the declaration nearest to uv_S (declared_ not empty).
  std::size_t NearestDeclared(const Uv& uv_S) const;

  const Surface& surface_;
  DeclaredFieldPolicyParams params_;
  DeclaredField field_;
  int steps_since_refit_{0};
  std::vector<SourceDeclaration> declared_;  // in AddSource order, as field_'s sources
  // joint_fit: the verdict on the niche's current peak (NeedsSource is asked every PSO step; the
  // fit is redone only when the niche or its peak changes).
  struct JointVerdict {
    std::uint64_t niche_id{0};
    Uv peak_uv_S{0.0, 0.0};
    bool needs_source{true};
    std::optional<Uv> fitted_uv_S;  // where the fit puts the source, if one is needed
  };
  std::optional<JointVerdict> joint_verdict_;
  // refine_declarations: where each own declaration (by seq) was last published and how often
  // refined.
  struct Published {
    Uv uv_S;
    int refinements{0};
  };
  std::map<std::uint64_t, Published> published_;
};

}  // namespace swarmtwin
