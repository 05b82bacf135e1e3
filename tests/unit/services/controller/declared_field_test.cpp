// The declared sources' fitted models: what a second source next to a declared one leaves in the
// readings once the declared one's field is taken off.
#include "services/controller/declared_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "services/common/error.hpp"
#include "tests/unit/services/controller/synthetic_field.hpp"

namespace swarmtwin {
namespace {

using test::FieldAt;
using test::kBackground;
using test::kNoise;
using test::TrueSource;

// As FieldAt, each source's part multiplied by 0.3 (the simulator's default obstacle
// transmission) for every obstacle of `surface` between it and uv.
double ShadowedFieldAt(const Surface& surface, const std::vector<TrueSource>& sources, const Uv& uv) {
  double sum = kBackground;
  for (const auto& s : sources) {
    sum += (FieldAt({s}, uv) - kBackground) * std::pow(0.3, surface.ObstaclesCrossed(s.uv_S, uv));
  }
  return sum;
}

// Noisy readings on a 5 cm grid over the patch, as sweeping robots would take them, by robot 1.
// With `shadowing`, none inside its obstacles and the field shadowed by them (ShadowedFieldAt).
std::vector<Sample> Readings(const std::vector<TrueSource>& sources, std::uint64_t seed,
                             const Surface* shadowing = nullptr) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<Sample> out;
  std::uint64_t seq = 0;
  for (double u = 0.05; u < 4.0; u += 0.05) {
    for (double v = 0.05; v < 4.0; v += 0.05) {
      const Uv uv(u, v);
      if (shadowing && !shadowing->IsInspectable(uv)) continue;
      const double field = shadowing ? ShadowedFieldAt(*shadowing, sources, uv) : FieldAt(sources, uv);
      out.push_back(Sample{RobotId(1), seq++, 0.0, uv, field + noise(rng)});
    }
  }
  return out;
}

SourceDeclaration DeclaredAt(const Uv& uv_S, double peak) {
  SourceDeclaration d;
  d.robot_id = RobotId(2);
  d.uv_S = uv_S;
  d.peak_mps2 = peak;
  return d;
}

// A field that holds the grid readings of `truth` (noise seed `seed`) and one source declared at
// `declared_uv_S` with the field's value there, refitted.
DeclaredField FieldDeclaredAt(const Surface& surface, const std::vector<TrueSource>& truth, std::uint64_t seed,
                              const Uv& declared_uv_S) {
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, seed)) field.Observe(s);
  field.AddSource(DeclaredAt(declared_uv_S, FieldAt(truth, declared_uv_S)));
  field.Refit();
  return field;
}

TEST(DeclaredField, FitsTheWidthsOfADeclaredSourceFromTheSwarmsReadings) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 5e-4, 0.3, 0.8}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, 1)) field.Observe(s);
  field.AddSource(DeclaredAt(Uv(2.0, 2.0), 5e-4 + kBackground));
  field.Refit();
  ASSERT_EQ(field.models().size(), 1u);
  EXPECT_NEAR(field.models()[0].sigma_u_m, 0.3, 0.03);
  EXPECT_NEAR(field.models()[0].sigma_v_m, 0.8, 0.08);
  EXPECT_NEAR(field.models()[0].amplitude_mps2, 5e-4, 2.5e-5);
  // On its flank (where the prior's widths would be 1e-4 off) the model explains the field.
  const Uv flank(2.0, 2.9);
  EXPECT_NEAR(field.Unexplained(flank, FieldAt(truth, flank)), kBackground, 10 * kNoise);
}

TEST(DeclaredField, LeavesASecondSourceNextToADeclaredOneStandingOutOfItsFlank) {
  const PlaneSurface surface(4.0, 4.0);
  // 0.9 m apart along v, where their fields overlap: the sum has one broad ridge.
  const std::vector<TrueSource> truth{{Uv(2.0, 1.6), 5e-4, 0.3, 0.6}, {Uv(2.0, 2.5), 4e-4, 0.3, 0.6}};
  const DeclaredField field = FieldDeclaredAt(surface, truth, 2, Uv(2.0, 1.6));
  const double cue_threshold = kBackground + 20 * kNoise;
  // At the second source most of its own amplitude is left: a cue, well above the threshold.
  const Uv second(2.0, 2.5);
  EXPECT_GT(field.Unexplained(second, FieldAt(truth, second)), kBackground + 0.8 * 4e-4);
  // On the declared source's far flank nothing is left that could start a climb.
  const Uv far_flank(2.0, 0.9);
  EXPECT_LT(field.Unexplained(far_flank, FieldAt(truth, far_flank)), cue_threshold);
  const Uv side(2.35, 1.6);
  EXPECT_LT(field.Unexplained(side, FieldAt(truth, side)), cue_threshold);
}

TEST(DeclaredField, ListsTheReadingsOfASecondSourceAsUnexplainedCuesAndNoneOfTheDeclaredOnes) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 1.6), 5e-4, 0.3, 0.6}, {Uv(2.0, 2.5), 4e-4, 0.3, 0.6}};
  const DeclaredField field = FieldDeclaredAt(surface, truth, 2, Uv(2.0, 1.6));
  const double cue_threshold = kBackground + 20 * kNoise;
  const std::vector<std::pair<Uv, double>> cues = field.UnexplainedCues(cue_threshold);
  ASSERT_FALSE(cues.empty());
  const auto best = std::max_element(cues.begin(), cues.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  EXPECT_LT((best->first - Uv(2.0, 2.5)).norm(), 0.15) << "the strongest is at the second source";
  for (const auto& [uv_S, unexplained] : cues) {
    EXPECT_GT(unexplained, cue_threshold);
    EXPECT_GT((uv_S - Uv(2.0, 1.6)).norm(), 0.5) << "at " << uv_S.transpose() << ": the declared source's own";
  }
  // With only the declared source in the field, nothing is left over.
  const DeclaredField alone = FieldDeclaredAt(surface, {truth[0]}, 2, Uv(2.0, 1.6));
  EXPECT_TRUE(alone.UnexplainedCues(cue_threshold).empty());
}

TEST(DeclaredField, ANeighboursManyReadingsDoNotWidenTheDeclaredSourcesFit) {
  // A niche climbing an undeclared neighbour 0.83 m away leaves hundreds of readings on its peak,
  // more than the declared source has on its own flanks. The declared model must not widen to
  // explain them, or the niche loses the peak it is confirming.
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 7e-4, 0.25, 0.41}, {Uv(2.83, 2.0), 4.8e-4, 0.41, 0.77}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, 4)) field.Observe(s);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::uniform_real_distribution<double> around(-0.15, 0.15);
  for (std::uint64_t seq = 0; seq < 1500; ++seq) {
    const Uv uv(2.83 + around(rng), 2.0 + around(rng));
    field.Observe(Sample{RobotId(3), seq, 0.0, uv, FieldAt(truth, uv) + noise(rng)});
  }
  field.AddSource(DeclaredAt(Uv(2.0, 2.0), FieldAt(truth, Uv(2.0, 2.0))));
  field.Refit();
  EXPECT_NEAR(field.models()[0].sigma_u_m, 0.25, 0.05);
  const Uv neighbour(2.83, 2.0);
  EXPECT_GT(field.Unexplained(neighbour, FieldAt(truth, neighbour)), kBackground + 0.8 * 4.8e-4);
}

TEST(DeclaredField, DependsOnWhichReadingsArrivedNotOnTheirOrder) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(1.0, 1.0), 5e-4, 0.35, 0.7}};
  std::vector<Sample> readings = Readings(truth, 3);
  DeclaredField forward(surface, kBackground, kNoise, DeclaredFieldParams{});
  DeclaredField backward(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : readings) forward.Observe(s);
  for (auto it = readings.rbegin(); it != readings.rend(); ++it) backward.Observe(*it);
  backward.Observe(readings.front());  // a duplicate changes nothing
  for (DeclaredField* f : {&forward, &backward}) {
    f->AddSource(DeclaredAt(Uv(1.0, 1.0), 5.2e-4));
    f->Refit();
  }
  EXPECT_EQ(forward.models()[0].sigma_u_m, backward.models()[0].sigma_u_m);
  EXPECT_EQ(forward.models()[0].sigma_v_m, backward.models()[0].sigma_v_m);
  EXPECT_EQ(forward.models()[0].amplitude_mps2, backward.models()[0].amplitude_mps2);
}

TEST(DeclaredField, WithoutReadingsAroundItASourceKeepsThePriorShape) {
  const PlaneSurface surface(4.0, 4.0);
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  field.AddSource(DeclaredAt(Uv(2.0, 2.0), 5e-4 + kBackground));
  field.Refit();
  EXPECT_NEAR(field.models()[0].sigma_u_m, 0.35, 1e-9);
  EXPECT_NEAR(field.models()[0].sigma_v_m, 0.7, 1e-9);
  EXPECT_NEAR(field.Explained(Uv(2.0, 2.0)), 5e-4, 1e-12);
}

TEST(DeclaredFieldJointFit, FindsASecondSourceThatTheDeclaredOnesFitHadAbsorbed) {
  const PlaneSurface surface(4.0, 4.0);
  // 1.0 m apart along u (σu 0.4): the declared one's log-linear fit widens over the second.
  const std::vector<TrueSource> truth{{Uv(2.4, 2.0), 3.9e-4, 0.4, 0.9}, {Uv(1.4, 2.1), 3.2e-4, 0.43, 0.9}};
  const DeclaredField field = FieldDeclaredAt(surface, truth, 4, Uv(2.3, 2.0));
  // The niche's peak, 0.15 m off the second source, with what the models leave there.
  const Uv peak(1.3, 2.2);
  const CandidateFit fit = field.FitCandidate(peak, field.Unexplained(peak, FieldAt(truth, peak)), JointFitParams{});
  EXPECT_EQ(fit.declared_nearby, 1u);
  EXPECT_GT(fit.chi2_without - fit.chi2_with, 1e4);
  // With both sources the readings are explained to the noise.
  EXPECT_LT(fit.chi2_with, 1.5 * static_cast<double>(fit.readings));
  EXPECT_NEAR(fit.candidate.uv_S.x(), 1.4, 0.02);
  EXPECT_NEAR(fit.candidate.uv_S.y(), 2.1, 0.02);
  EXPECT_NEAR(fit.candidate.amplitude_mps2, 3.2e-4, 1e-5);
  EXPECT_NEAR(fit.nearest_other_m, 1.0, 0.05);
}

TEST(DeclaredFieldJointFit, ExplainsAMisfitFlankOfADeclaredSourceWithoutASecondOne) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 7e-4, 0.44, 0.94}};
  // Declared 0.2 m off its centre and held there by the log-linear fit: its far flank is left
  // partly unexplained.
  const DeclaredField field = FieldDeclaredAt(surface, truth, 5, Uv(2.0, 2.2));
  const Uv flank(2.0, 0.9);
  const double residual = field.Unexplained(flank, FieldAt(truth, flank));
  const CandidateFit fit = field.FitCandidate(flank, residual, JointFitParams{});
  EXPECT_EQ(fit.declared_nearby, 1u);
  // Freed, the declared source's own fit explains the flank: a second source adds little.
  EXPECT_LT(fit.chi2_without, 1.5 * static_cast<double>(fit.readings));
  EXPECT_LT(fit.chi2_without - fit.chi2_with, 100.0);
}

TEST(DeclaredFieldJointFit, AddsAnExtraSourceForAnUndeclaredNeighbour) {
  const PlaneSurface surface(4.0, 4.0);
  // Declared A; the candidate B beside it; C, undeclared, 1.6 m from B on the other side.
  const std::vector<TrueSource> truth{
      {Uv(1.0, 2.0), 4.8e-4, 0.44, 0.94}, {Uv(2.5, 2.05), 3.7e-4, 0.27, 0.63}, {Uv(2.4, 0.45), 4.4e-4, 0.44, 0.94}};
  const DeclaredField field = FieldDeclaredAt(surface, truth, 6, Uv(1.0, 2.0));
  const Uv peak(2.5, 1.85);
  const CandidateFit fit = field.FitCandidate(peak, field.Unexplained(peak, FieldAt(truth, peak)), JointFitParams{});
  EXPECT_GE(fit.extra_sources, 1);
  EXPECT_NEAR(fit.candidate.uv_S.x(), 2.5, 0.03);
  EXPECT_NEAR(fit.candidate.uv_S.y(), 2.05, 0.03);
  EXPECT_GT(fit.chi2_without - fit.chi2_with, 1e4);
}

TEST(DeclaredFieldJointFit, LeavesOutTheReadingsBesideTheShadowEdgeOfADeclaredSourceSlightlyOff) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{1.865, 2.808, 2.01, 2.164});
  // A above the box's left end, declared 0.08 m off its centre; B, the candidate, below the box
  // and left of its corner. Drawn from A's declared centre, the shadow's edge misses readings
  // beside the corner that A's true centre shadows (gen-1-57).
  const std::vector<TrueSource> truth{{Uv(1.947, 2.52), 3.8e-4, 0.32, 0.65},
                                      {Uv(1.729, 1.434), 4.42e-4, 0.33, 0.79}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, 12, &surface)) field.Observe(s);
  const Uv declared(1.909, 2.59);
  field.AddSource(DeclaredAt(declared, ShadowedFieldAt(surface, truth, declared)));
  field.Refit();
  const Uv peak(1.705, 1.477);
  const double residual = field.Unexplained(peak, ShadowedFieldAt(surface, truth, peak));
  const CandidateFit fit = field.FitCandidate(peak, residual, JointFitParams{});
  EXPECT_GT(fit.chi2_without - fit.chi2_with, 1e4);
  // The fit explains what it keeps (JointFitParams::adequate_chi2).
  EXPECT_LE(fit.chi2_with, 3.0 * static_cast<double>(fit.readings));
  EXPECT_NEAR(fit.candidate.uv_S.x(), 1.729, 0.05);
  EXPECT_NEAR(fit.candidate.uv_S.y(), 1.434, 0.05);
}

TEST(DeclaredFieldJointFit, ASourceBesideItsDeclaredSideLobeIsNoSecondModelOfTheLobe) {
  const PlaneSurface surface(4.0, 4.0);
  // A shell-like source: a narrow cusp (1/e reach 0.16 m around, 0.67 m along) with side lobes of a
  // third of its height 0.47 m around it. The lobe below it was declared first, 0.6 m from the
  // source. Free to shift 0.5 m, the lobe's model is dragged towards the source's peak; measured
  // to where the lobe was declared, the source is far from it.
  const std::vector<TrueSource> truth{{Uv(2.5, 2.0), 3.1e-4, 0.11, 0.47},
                                      {Uv(2.03, 2.0), 1.05e-4, 0.09, 0.4},
                                      {Uv(2.97, 2.0), 1.05e-4, 0.09, 0.4}};
  const DeclaredField field = FieldDeclaredAt(surface, truth, 7, Uv(2.03, 2.35));
  const Uv peak(2.5, 2.0);
  const CandidateFit fit = field.FitCandidate(peak, field.Unexplained(peak, FieldAt(truth, peak)), JointFitParams{});
  EXPECT_GT(fit.chi2_without - fit.chi2_with, 1e4);
  EXPECT_NEAR(fit.candidate.uv_S.x(), 2.5, 0.05);
  EXPECT_GE(fit.nearest_other_m, 0.5);
}

TEST(DeclaredFieldJointFit, ASourceBesideADeclarationMadeBetweenTwoIsNoSecondModelOfIt) {
  const PlaneSurface surface(4.0, 4.0);
  // Two sources 0.85 m apart along v and a declaration made between them, 0.42 m from each. With
  // the stronger's candidate, the declared model is fitted onto the weaker: the candidate lies near
  // where the declaration was made but not near its model.
  const std::vector<TrueSource> truth{{Uv(1.0, 2.0), 6.9e-4, 0.3, 0.6}, {Uv(1.0, 2.85), 3.5e-4, 0.3, 0.6}};
  const DeclaredField field = FieldDeclaredAt(surface, truth, 8, Uv(1.0, 2.42));
  const Uv peak(1.0, 2.0);
  const CandidateFit fit = field.FitCandidate(peak, field.Unexplained(peak, FieldAt(truth, peak)), JointFitParams{});
  // Needed by far more than joint_min_chi2_drop (1000).
  EXPECT_GT(fit.chi2_without - fit.chi2_with, 5000.0);
  EXPECT_GE(fit.nearest_other_m, 0.5);
}

TEST(DeclaredFieldJointFit, FitsNothingWithoutADeclaredSourceNearby) {
  const PlaneSurface surface(8.0, 8.0);
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  field.AddSource(DeclaredAt(Uv(0.5, 0.5), 5e-4));
  const CandidateFit fit = field.FitCandidate(Uv(7.0, 7.0), 4e-4, JointFitParams{});
  EXPECT_EQ(fit.declared_nearby, 0u);
  EXPECT_EQ(fit.readings, 0u);
}

TEST(DeclaredFieldRefine, MovesADeclarationMadeOffItsSourceBackOntoIt) {
  const PlaneSurface surface(4.0, 4.0);
  // Two sources 1.2 m apart along v, both declared: A 0.4 m off towards B (where a niche on
  // their merged slope had put it), B on its centre.
  const std::vector<TrueSource> truth{{Uv(2.0, 1.4), 5e-4, 0.4, 0.8}, {Uv(2.0, 2.6), 4.5e-4, 0.4, 0.8}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, 8)) field.Observe(s);
  field.AddSource(DeclaredAt(Uv(2.0, 1.8), FieldAt(truth, Uv(2.0, 1.8))));
  field.AddSource(DeclaredAt(Uv(2.0, 2.6), FieldAt(truth, Uv(2.0, 2.6))));
  field.Refit();
  const SourceRefinement a = field.RefineSource(0, JointFitParams{});
  EXPECT_NEAR(a.uv_S.x(), 2.0, 0.03);
  EXPECT_NEAR(a.uv_S.y(), 1.4, 0.03);
  EXPECT_NEAR(a.shift_m, 0.4, 0.03);
  EXPECT_LT(a.chi2, 1.5 * static_cast<double>(a.readings));  // explained to the noise
  const SourceRefinement b = field.RefineSource(1, JointFitParams{});
  EXPECT_LT(b.shift_m, 0.03);
  // The models stay where the sources were declared.
  EXPECT_EQ(field.models()[0].uv_S, Uv(2.0, 1.8));
}

TEST(DeclaredFieldRefine, NamesAnUndeclaredNeighbourTheFitNeedsAndTheRobotsThatSensedIt) {
  const PlaneSurface surface(4.0, 4.0);
  // B lies 1.3 m from A along v, on its flank with no peak of its own (their sum has one
  // maximum, between them); only A is declared. Robots 1 and 3 took the readings, on alternate
  // lanes.
  const std::vector<TrueSource> truth{{Uv(2.0, 1.2), 6e-4, 0.4, 0.8}, {Uv(2.0, 2.5), 4e-4, 0.4, 0.7}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (Sample s : Readings(truth, 9)) {
    if (static_cast<int>(std::lround(s.uv_S.x() / 0.05)) % 2 == 0) s.robot_id = RobotId(3);
    field.Observe(s);
  }
  field.AddSource(DeclaredAt(Uv(2.0, 1.2), FieldAt(truth, Uv(2.0, 1.2))));
  field.Refit();
  const SourceRefinement a = field.RefineSource(0, JointFitParams{});
  ASSERT_EQ(a.extras.size(), 1u) << "chi2 per reading " << a.chi2 / static_cast<double>(a.readings) << " shift " << a.shift_m;
  const ExtraSource& b = a.extras[0];
  EXPECT_LT((b.model.uv_S - Uv(2.0, 2.5)).norm(), 0.05) << b.model.uv_S.transpose();
  EXPECT_NEAR(b.model.amplitude_mps2, 4e-4, 0.2e-4);
  EXPECT_GT(b.chi2_drop, 1000.0) << "without it the fit leaves B's readings unexplained";
  EXPECT_FALSE(b.at_limit);
  EXPECT_NEAR(b.nearest_other_m, 1.3, 0.05);
  EXPECT_NEAR(b.peak_mps2, FieldAt(truth, b.model.uv_S), 1e-5);
  EXPECT_EQ(b.witnesses, (std::vector<RobotId>{RobotId(1), RobotId(3)}));
  EXPECT_LT(a.shift_m, 0.03) << "A stays where it was declared";
}

TEST(DeclaredFieldRefine, AddsNoSourceToOneThatExplainsItsReadings) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 5e-4, 0.35, 0.7}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, 10)) field.Observe(s);
  field.AddSource(DeclaredAt(Uv(2.0, 2.0), FieldAt(truth, Uv(2.0, 2.0))));
  field.Refit();
  EXPECT_TRUE(field.RefineSource(0, JointFitParams{}).extras.empty());
}

TEST(DeclaredFieldRefine, RejectsAnIndexThatIsNotADeclaredSourceNamingTheRange) {
  const PlaneSurface surface(4.0, 4.0);
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  field.AddSource(DeclaredAt(Uv(1.0, 1.0), 5e-4));
  try {
    field.RefineSource(1, JointFitParams{});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "DeclaredField::RefineSource: source 1 is not declared; expected an index below 1");
  }
}

TEST(DeclaredFieldSplit, TellsTwoSourcesMergedIntoOneMaximumApartAtTheirCentres) {
  const PlaneSurface surface(4.0, 4.0);
  // 1.05 m apart along v with σv 0.55 m: the sum has one maximum, between them.
  const std::vector<TrueSource> truth{{Uv(2.0, 1.45), 7e-4, 0.3, 0.55}, {Uv(2.0, 2.5), 6e-4, 0.3, 0.55}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, 3)) field.Observe(s);
  const Uv peak(2.0, 1.9);
  const PeakSplit split = field.SplitPeak(peak, FieldAt(truth, peak), JointFitParams{});
  EXPECT_GT(split.chi2_one - split.chi2_two, 1000.0);
  EXPECT_LT(split.chi2_two, 3.0 * static_cast<double>(split.readings)) << "two sources explain the readings";
  EXPECT_LT((split.stronger.uv_S - Uv(2.0, 1.45)).norm(), 0.1) << split.stronger.uv_S.transpose();
  EXPECT_LT((split.weaker.uv_S - Uv(2.0, 2.5)).norm(), 0.1) << split.weaker.uv_S.transpose();
  // The sum's one maximum lies between them (checked on the noise-free field along v).
  int maxima = 0;
  for (double v = 0.5; v < 3.5; v += 0.01) {
    const double here = FieldAt(truth, Uv(2.0, v));
    maxima += here > FieldAt(truth, Uv(2.0, v - 0.01)) && here > FieldAt(truth, Uv(2.0, v + 0.01));
  }
  EXPECT_EQ(maxima, 1);
}

TEST(DeclaredFieldSplit, FindsNoSecondSourceInOneSourcesPeak) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 5e-4, 0.3, 0.8}};
  DeclaredField field(surface, kBackground, kNoise, DeclaredFieldParams{});
  for (const Sample& s : Readings(truth, 4)) field.Observe(s);
  const Uv peak(2.0, 2.0);
  const PeakSplit split = field.SplitPeak(peak, FieldAt(truth, peak), JointFitParams{});
  EXPECT_LT(split.chi2_one - split.chi2_two, 100.0) << "a second source explains only noise";
  EXPECT_LT((split.one.uv_S - peak).norm(), 0.02);
}

}  // namespace
}  // namespace swarmtwin
