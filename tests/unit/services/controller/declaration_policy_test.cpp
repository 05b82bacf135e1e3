// The declaration policies on small recorded inputs: a grid of readings of one or two sources,
// the declarations made so far, and a niche's peak.
#include "services/controller/declaration_policy.hpp"

#include <gtest/gtest.h>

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

// Noisy readings on a 5 cm grid over the 4 m x 4 m patch, as sweeping robots take them: robot 1
// on odd lanes, robot 3 on even ones.
std::vector<Sample> Readings(const std::vector<TrueSource>& sources, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<Sample> out;
  std::uint64_t seq = 0;
  int lane = 0;
  for (double u = 0.05; u < 4.0; u += 0.05, ++lane) {
    for (double v = 0.05; v < 4.0; v += 0.05) {
      const Uv uv(u, v);
      out.push_back(Sample{RobotId(lane % 2 == 0 ? 3 : 1), seq++, 0.0, uv, FieldAt(sources, uv) + noise(rng)});
    }
  }
  return out;
}

SourceDeclaration DeclaredBy(std::uint32_t robot, std::uint64_t seq, const Uv& uv_S, double peak) {
  SourceDeclaration d;
  d.robot_id = RobotId(robot);
  d.seq = seq;
  d.uv_S = uv_S;
  d.peak_mps2 = peak;
  d.niche_members = {RobotId(robot)};
  return d;
}

DeclaredFieldPolicyParams Params() {
  DeclaredFieldPolicyParams params;
  params.cue.background_mps2 = kBackground;
  params.cue.noise_sigma_mps2 = kNoise;
  params.refit_period_steps = 1;
  return params;
}

// A policy that has observed the grid readings of `truth` (one step) and the given declarations.
DeclaredFieldPolicy PolicyWith(const Surface& surface, const std::vector<TrueSource>& truth, std::uint64_t seed,
                               const std::vector<SourceDeclaration>& declared,
                               const DeclaredFieldPolicyParams& params = Params()) {
  DeclaredFieldPolicy policy(surface, params);
  const std::vector<Sample> readings = Readings(truth, seed);
  policy.Observe(std::vector<Sample>(readings.begin(), readings.end() - 1), readings.back());
  for (const SourceDeclaration& d : declared) policy.AddSource(d);
  return policy;
}

NichePeak PeakAt(const DeclaredFieldPolicy& policy, const std::vector<TrueSource>& truth, const Uv& uv_S,
                 std::uint64_t niche_id = 1) {
  return NichePeak{niche_id, uv_S, policy.Effective(uv_S, FieldAt(truth, uv_S)), false};
}

TEST(RawReadingsPolicy, TakesReadingsAsTheyAreAndDeclaresEveryConfirmedPeakWhereTheWalkPutsIt) {
  RawReadingsPolicy policy;
  policy.AddSource(DeclaredBy(1, 0, Uv(2.0, 2.0), 5e-4));
  EXPECT_EQ(policy.Effective(Uv(2.0, 2.0), 4e-4), 4e-4);
  EXPECT_EQ(policy.CueMargin(Uv(2.0, 2.0)), 0.0);
  EXPECT_TRUE(policy.UnexplainedCues(1e-4).empty());
  const NichePeak peak{7, Uv(2.1, 2.0), 4e-4, false};
  EXPECT_TRUE(policy.NeedsSource(peak));
  EXPECT_EQ(policy.DeclaredPosition(peak, Uv(2.05, 2.0)), Uv(2.05, 2.0));
  std::uint64_t next_seq = 5;
  EXPECT_TRUE(policy.Refine(RobotId(1), 100.0, next_seq).empty());
  EXPECT_EQ(next_seq, 5u);
}

TEST(DeclaredFieldPolicy, TakesADeclaredSourcesModelOffTheReadingsAndWidensTheCueMarginThere) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 5e-4, 0.35, 0.7}};
  const DeclaredFieldPolicy policy = PolicyWith(surface, truth, 1, {DeclaredBy(2, 0, Uv(2.0, 2.0), FieldAt(truth, Uv(2.0, 2.0)))});
  const Uv peak(2.0, 2.0);
  // What is left at the declared peak is the background and the noise.
  EXPECT_NEAR(policy.Effective(peak, FieldAt(truth, peak)), kBackground, 4 * kNoise);
  // A cue there must stand model_uncertainty (0.5) x the explained amplitude above the threshold.
  EXPECT_NEAR(policy.CueMargin(peak), 0.5 * 5e-4, 0.2e-4);
  EXPECT_NEAR(policy.CueMargin(Uv(0.2, 0.2)), 0.0, 1e-7);
  // Far from it, readings are taken as they are.
  EXPECT_NEAR(policy.Effective(Uv(0.2, 0.2), 1e-4), 1e-4, 1e-7);
}

TEST(DeclaredFieldPolicy, RefitsTheModelsOncePerRefitPeriod) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 5e-4, 0.3, 0.9}};
  DeclaredFieldPolicyParams params = Params();
  params.refit_period_steps = 3;
  DeclaredFieldPolicy policy(surface, params);
  policy.AddSource(DeclaredBy(2, 0, Uv(2.0, 2.0), FieldAt(truth, Uv(2.0, 2.0))));
  const Uv flank(2.0, 3.0);  // the prior's σv (0.7 m) is narrower than the truth's (0.9 m)
  const double prior_explained = FieldAt(truth, flank) - policy.Effective(flank, FieldAt(truth, flank));
  const std::vector<Sample> readings = Readings(truth, 2);
  const Sample own{RobotId(1), 999999, 0.0, Uv(0.1, 0.1), kBackground};
  policy.Observe(readings, own);
  policy.Observe({}, own);
  EXPECT_EQ(FieldAt(truth, flank) - policy.Effective(flank, FieldAt(truth, flank)), prior_explained)
      << "two steps: not refitted yet";
  policy.Observe({}, own);
  const double fitted_explained = FieldAt(truth, flank) - policy.Effective(flank, FieldAt(truth, flank));
  EXPECT_GT(fitted_explained, prior_explained + 10 * kNoise) << "the third step refits the wider source";
}

TEST(DeclaredFieldPolicy, NeedsASourceForASecondPeakBesideADeclaredOneAndDeclaresItAtTheFittedCentre) {
  const PlaneSurface surface(4.0, 4.0);
  // 1.0 m apart along u: the declared one's log-linear fit widens over the second.
  const std::vector<TrueSource> truth{{Uv(2.4, 2.0), 3.9e-4, 0.4, 0.9}, {Uv(1.4, 2.1), 3.2e-4, 0.43, 0.9}};
  DeclaredFieldPolicy policy = PolicyWith(surface, truth, 4, {DeclaredBy(2, 0, Uv(2.3, 2.0), FieldAt(truth, Uv(2.3, 2.0)))});
  const NichePeak peak = PeakAt(policy, truth, Uv(1.3, 2.2));  // the niche's peak, 0.15 m off
  EXPECT_TRUE(policy.NeedsSource(peak));
  const Uv declared = policy.DeclaredPosition(peak, peak.peak_uv_S);
  EXPECT_LT((declared - Uv(1.4, 2.1)).norm(), 0.05) << declared.transpose();
}

TEST(DeclaredFieldPolicy, NeedsNoSourceOnTheMisfitFlankOfADeclaredSource) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 7e-4, 0.44, 0.94}};
  // Declared 0.2 m off its centre: its far flank is left partly unexplained by the model.
  DeclaredFieldPolicy policy = PolicyWith(surface, truth, 5, {DeclaredBy(2, 0, Uv(2.0, 2.2), FieldAt(truth, Uv(2.0, 2.2)))});
  const NichePeak flank = PeakAt(policy, truth, Uv(2.0, 0.9));
  EXPECT_FALSE(policy.NeedsSource(flank));
  // The verdict holds for the niche and its peak; the same peak of another niche is judged anew.
  EXPECT_FALSE(policy.NeedsSource(flank));
  EXPECT_FALSE(policy.NeedsSource(NichePeak{2, flank.peak_uv_S, flank.peak_mps2, false}));
}

TEST(DeclaredFieldPolicy, WithoutTheJointFitNeedsASourceWhereverANicheConfirms) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 7e-4, 0.44, 0.94}};
  DeclaredFieldPolicyParams params = Params();
  params.joint_fit = false;
  DeclaredFieldPolicy policy =
      PolicyWith(surface, truth, 5, {DeclaredBy(2, 0, Uv(2.0, 2.2), FieldAt(truth, Uv(2.0, 2.2)))}, params);
  EXPECT_TRUE(policy.NeedsSource(PeakAt(policy, truth, Uv(2.0, 0.9))));
}

TEST(DeclaredFieldPolicy, DeclaresTheNearerOfTwoSourcesMergedIntoOneMaximum) {
  const PlaneSurface surface(4.0, 4.0);
  // 1.05 m apart along v with σv 0.55 m: the sum has one maximum, between them; none declared.
  const std::vector<TrueSource> truth{{Uv(2.0, 1.45), 7e-4, 0.3, 0.55}, {Uv(2.0, 2.5), 6e-4, 0.3, 0.55}};
  DeclaredFieldPolicy policy = PolicyWith(surface, truth, 3, {});
  const NichePeak peak = PeakAt(policy, truth, Uv(2.0, 1.9));
  const Uv declared = policy.DeclaredPosition(peak, peak.peak_uv_S);
  EXPECT_LT((declared - Uv(2.0, 1.45)).norm(), 0.1) << declared.transpose();

  DeclaredFieldPolicyParams params = Params();
  params.split_peaks = false;
  DeclaredFieldPolicy whole = PolicyWith(surface, truth, 3, {}, params);
  EXPECT_EQ(whole.DeclaredPosition(peak, peak.peak_uv_S), peak.peak_uv_S);
}

TEST(DeclaredFieldPolicy, LeavesASingleSourcesPeakWhereTheWalkPutIt) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 2.0), 5e-4, 0.3, 0.8}};
  DeclaredFieldPolicy policy = PolicyWith(surface, truth, 4, {});
  const NichePeak peak = PeakAt(policy, truth, Uv(2.0, 2.0));
  EXPECT_EQ(policy.DeclaredPosition(peak, Uv(2.02, 1.98)), Uv(2.02, 1.98));
}

TEST(DeclaredFieldPolicy, RefinesOwnDeclarationsMadeOffTheirSourcesOnceAndOnlyOwnOnes) {
  const PlaneSurface surface(4.0, 4.0);
  // Two sources 1.2 m apart along v: A declared by robot 1, 0.4 m off towards B; B by robot 2,
  // 0.3 m off away from A.
  const std::vector<TrueSource> truth{{Uv(2.0, 1.4), 5e-4, 0.4, 0.8}, {Uv(2.0, 2.6), 4.5e-4, 0.4, 0.8}};
  DeclaredFieldPolicy policy = PolicyWith(surface, truth, 8,
                                          {DeclaredBy(1, 4, Uv(2.0, 1.8), FieldAt(truth, Uv(2.0, 1.8))),
                                           DeclaredBy(2, 0, Uv(2.0, 2.9), FieldAt(truth, Uv(2.0, 2.9)))});
  std::uint64_t next_seq = 10;
  const std::vector<SourceDeclaration> refined = policy.Refine(RobotId(1), 500.0, next_seq);
  ASSERT_EQ(refined.size(), 1u);
  EXPECT_EQ(refined[0].robot_id, RobotId(1));
  EXPECT_EQ(refined[0].seq, 10u);
  EXPECT_EQ(refined[0].refines_seq, std::optional<std::uint64_t>(4));
  EXPECT_EQ(refined[0].mission_time_s, 500.0);
  EXPECT_LT((refined[0].uv_S - Uv(2.0, 1.4)).norm(), 0.05) << refined[0].uv_S.transpose();
  EXPECT_EQ(next_seq, 11u);
  // Published there, it does not move again by less than refine_min_shift_m.
  EXPECT_TRUE(policy.Refine(RobotId(1), 600.0, next_seq).empty());
  EXPECT_EQ(next_seq, 11u);

  DeclaredFieldPolicyParams params = Params();
  params.refine_declarations = false;
  DeclaredFieldPolicy off = PolicyWith(surface, truth, 8, {DeclaredBy(1, 4, Uv(2.0, 1.8), FieldAt(truth, Uv(2.0, 1.8)))},
                                       params);
  EXPECT_TRUE(off.Refine(RobotId(1), 500.0, next_seq).empty());
}

TEST(DeclaredFieldPolicy, DeclaresAnUndeclaredNeighbourTheRefinementNeedsNamingTheRobotsThatSensedIt) {
  const PlaneSurface surface(4.0, 4.0);
  // B lies 1.3 m from A along v, on its flank with no peak of its own; only A is declared.
  const std::vector<TrueSource> truth{{Uv(2.0, 1.2), 6e-4, 0.4, 0.8}, {Uv(2.0, 2.5), 4e-4, 0.4, 0.7}};
  DeclaredFieldPolicy policy = PolicyWith(surface, truth, 9, {DeclaredBy(1, 0, Uv(2.0, 1.2), FieldAt(truth, Uv(2.0, 1.2)))});
  std::uint64_t next_seq = 1;
  const std::vector<SourceDeclaration> published = policy.Refine(RobotId(1), 500.0, next_seq);
  ASSERT_EQ(published.size(), 1u);
  const SourceDeclaration& b = published[0];
  EXPECT_FALSE(b.refines_seq.has_value());
  EXPECT_EQ(b.seq, 1u);
  EXPECT_LT((b.uv_S - Uv(2.0, 2.5)).norm(), 0.05) << b.uv_S.transpose();
  EXPECT_EQ(b.niche_members, (std::vector<RobotId>{RobotId(1), RobotId(3)}));
  // B is now declared: it is modelled and not declared again.
  EXPECT_NEAR(policy.Effective(Uv(2.0, 2.5), FieldAt(truth, Uv(2.0, 2.5))), kBackground, 6 * kNoise);
  EXPECT_TRUE(policy.Refine(RobotId(1), 600.0, next_seq).empty());

  DeclaredFieldPolicyParams params = Params();
  params.declare_fitted = false;
  DeclaredFieldPolicy off = PolicyWith(surface, truth, 9, {DeclaredBy(1, 0, Uv(2.0, 1.2), FieldAt(truth, Uv(2.0, 1.2)))},
                                       params);
  EXPECT_TRUE(off.Refine(RobotId(1), 500.0, next_seq).empty());
}

TEST(DeclaredFieldPolicy, ListsTheUnexplainedCuesOfASourceBesideADeclaredOne) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<TrueSource> truth{{Uv(2.0, 1.2), 6e-4, 0.4, 0.8}, {Uv(2.0, 2.5), 4e-4, 0.4, 0.7}};
  DeclaredFieldPolicy policy = PolicyWith(surface, truth, 9, {DeclaredBy(1, 0, Uv(2.0, 1.2), FieldAt(truth, Uv(2.0, 1.2)))});
  const std::vector<std::pair<Uv, double>> cues = policy.UnexplainedCues(kBackground + 20 * kNoise);
  ASSERT_FALSE(cues.empty());
  for (const auto& [uv_S, unexplained_mps2] : cues) {
    EXPECT_LT((uv_S - Uv(2.0, 2.5)).norm(), 1.2) << uv_S.transpose() << " is not B's";
    EXPECT_GT(unexplained_mps2, kBackground + 20 * kNoise);
  }
}

}  // namespace
}  // namespace swarmtwin
