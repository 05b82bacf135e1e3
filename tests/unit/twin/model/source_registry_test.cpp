#include "twin/model/source_registry.hpp"

#include "services/common/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <vector>

namespace swarmtwin {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kStep = 0.05;  // SourceFusionParams::single_report_uncertainty_m default

class SourceRegistryTest : public ::testing::Test {
 protected:
  SourceRegistryTest() : surface_(4.0, 4.0, 4.0), registry_(surface_) {}

  SourceReportRecord Report(std::uint32_t robot, Uv uv_S, bool confirmed = false,
                            std::vector<std::uint32_t> niche = {}, double time_s = 10.0,
                            double peak_mps2 = 5e-4) const {
    SourceReportRecord r;
    r.robot_id = RobotId(robot);
    r.seq = next_seq_[robot]++;
    r.confirmed = confirmed;
    r.mission_time_s = time_s;
    r.uv_S = uv_S;
    r.p_W = surface_.PointAt(uv_S);
    r.peak_mps2 = peak_mps2;
    for (const std::uint32_t id : niche) r.niche_members.push_back(RobotId(id));
    return r;
  }

  // A refinement by `robot` of its report `seq`, now at uv_S.
  SourceReportRecord Refinement(std::uint32_t robot, std::uint64_t seq, Uv uv_S) const {
    SourceReportRecord r = Report(robot, uv_S, true, {robot, robot + 1});
    r.refines_seq = seq;
    return r;
  }

  CylinderSurface surface_;
  SourceRegistry registry_;
  mutable std::map<std::uint32_t, std::uint64_t> next_seq_;
};

TEST_F(SourceRegistryTest, SingleCandidateStaysPending) {
  const FusionResult result = registry_.Add(Report(1, Uv(2.0, 3.0)));
  EXPECT_EQ(result.outcome, FusionOutcome::kPending);
  EXPECT_FALSE(result.source.has_value());
  EXPECT_TRUE(registry_.sources().empty());
  EXPECT_EQ(registry_.pending().size(), 1U);
}

TEST_F(SourceRegistryTest, ConfirmedReportOfATwoRobotNicheConfirmsAtOnce) {
  const FusionResult result = registry_.Add(Report(1, Uv(2.0, 3.0), true, {1, 2}, 42.0));
  ASSERT_EQ(result.outcome, FusionOutcome::kConfirmedNew);
  ASSERT_EQ(registry_.sources().size(), 1U);
  const ConfirmedSource& s = registry_.sources()[0];
  EXPECT_EQ(s.id, SourceId(0));
  EXPECT_EQ(result.source, SourceId(0));
  EXPECT_NEAR(s.uv_S.x(), 2.0, 1e-12);
  EXPECT_NEAR(s.uv_S.y(), 3.0, 1e-12);
  EXPECT_NEAR((s.p_W - surface_.PointAt(Uv(2.0, 3.0))).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.uncertainty_m, kStep);
  EXPECT_DOUBLE_EQ(s.time_found_s, 42.0);
  EXPECT_THAT(s.confirmed_by, ElementsAre(RobotId(1), RobotId(2)));
  EXPECT_TRUE(registry_.pending().empty());
}

TEST_F(SourceRegistryTest, ConfirmedReportOfALoneRobotStaysPending) {
  EXPECT_EQ(registry_.Add(Report(1, Uv(2.0, 3.0), true, {1})).outcome, FusionOutcome::kPending);
  EXPECT_TRUE(registry_.sources().empty());
}

TEST_F(SourceRegistryTest, CandidatesOfTwoRobotsWithinTheRadiusConfirm) {
  registry_.Add(Report(1, Uv(2.0, 3.0), false, {}, 10.0, 4e-4));
  const FusionResult result = registry_.Add(Report(2, Uv(2.2, 3.0), false, {}, 12.0, 6e-4));
  ASSERT_EQ(result.outcome, FusionOutcome::kConfirmedNew);
  const ConfirmedSource& s = registry_.sources().at(0);
  EXPECT_NEAR(s.uv_S.x(), 2.1, 1e-12);
  EXPECT_NEAR(s.uv_S.y(), 3.0, 1e-12);
  // RMS spread 0.1 m around the mean, two reports: sqrt(0.1² + step²) / sqrt(2).
  EXPECT_NEAR(s.uncertainty_m, std::sqrt(0.01 + kStep * kStep) / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.peak_mps2, 6e-4);
  EXPECT_DOUBLE_EQ(s.time_found_s, 12.0);
  EXPECT_EQ(s.report_count, 2U);
  EXPECT_THAT(s.confirmed_by, ElementsAre(RobotId(1), RobotId(2)));
  EXPECT_TRUE(registry_.pending().empty());
}

TEST_F(SourceRegistryTest, CandidatesOfOneRobotDoNotConfirm) {
  registry_.Add(Report(1, Uv(2.0, 3.0)));
  EXPECT_EQ(registry_.Add(Report(1, Uv(2.1, 3.0))).outcome, FusionOutcome::kPending);
  EXPECT_TRUE(registry_.sources().empty());
  EXPECT_EQ(registry_.pending().size(), 2U);
}

TEST_F(SourceRegistryTest, CandidatesFartherApartThanTheRadiusDoNotConfirm) {
  registry_.Add(Report(1, Uv(2.0, 3.0)));
  EXPECT_EQ(registry_.Add(Report(2, Uv(2.0, 3.31))).outcome, FusionOutcome::kPending);
  EXPECT_TRUE(registry_.sources().empty());
}

TEST_F(SourceRegistryTest, ReportNearAConfirmedSourceMergesIntoIt) {
  registry_.Add(Report(1, Uv(2.0, 3.0), true, {1, 2}, 5.0, 4e-4));
  const FusionResult merged = registry_.Add(Report(3, Uv(2.0, 3.3), false, {}, 9.0, 7e-4));
  EXPECT_EQ(merged.outcome, FusionOutcome::kMerged);
  EXPECT_EQ(merged.source, SourceId(0));
  ASSERT_EQ(registry_.sources().size(), 1U);
  const ConfirmedSource& s = registry_.sources()[0];
  EXPECT_NEAR(s.uv_S.y(), 3.15, 1e-12);
  EXPECT_EQ(s.report_count, 2U);
  EXPECT_DOUBLE_EQ(s.peak_mps2, 7e-4);
  EXPECT_DOUBLE_EQ(s.time_found_s, 5.0);  // found when confirmed, not when merged into
  EXPECT_THAT(s.confirmed_by, ElementsAre(RobotId(1), RobotId(2), RobotId(3)));
  EXPECT_TRUE(registry_.pending().empty());
}

TEST_F(SourceRegistryTest, RefinementMovesItsReportWithinTheSourceAndAddsNoWitness) {
  registry_.Add(Report(1, Uv(2.0, 3.0), true, {1, 2}));  // robot 1's seq 0
  registry_.Add(Report(3, Uv(2.0, 3.2)));                 // merged
  const FusionResult refined = registry_.Add(Refinement(1, 0, Uv(2.0, 3.6)));
  EXPECT_EQ(refined.outcome, FusionOutcome::kRefined);
  EXPECT_EQ(refined.source, SourceId(0));
  ASSERT_EQ(registry_.sources().size(), 1U);
  const ConfirmedSource& s = registry_.sources()[0];
  EXPECT_NEAR(s.uv_S.y(), 3.4, 1e-12);  // the mean of 3.6 and 3.2
  EXPECT_NEAR(s.uncertainty_m, std::sqrt(0.2 * 0.2 + kStep * kStep) / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(s.report_count, 2U);
  EXPECT_THAT(s.confirmed_by, ElementsAre(RobotId(1), RobotId(2), RobotId(3)));
}

TEST_F(SourceRegistryTest, RefinementOutsideTheRadiusMovesTheSourceAndKeepsItsId) {
  registry_.Add(Report(1, Uv(2.0, 3.0), true, {1, 2}));
  registry_.Add(Report(4, Uv(0.5, 0.5), true, {4, 5}));
  ASSERT_EQ(registry_.Add(Refinement(1, 0, Uv(2.45, 3.0))).outcome, FusionOutcome::kRefined);
  ASSERT_EQ(registry_.Add(Refinement(1, 0, Uv(2.5, 3.0))).outcome, FusionOutcome::kRefined);
  ASSERT_EQ(registry_.sources().size(), 2U);
  EXPECT_EQ(registry_.sources()[0].id, SourceId(0));
  EXPECT_NEAR(registry_.sources()[0].uv_S.x(), 2.5, 1e-12);  // the latest refinement counts
  EXPECT_EQ(registry_.sources()[0].report_count, 1U);
  // A report where the source is now merges into it.
  EXPECT_EQ(registry_.Add(Report(6, Uv(2.6, 3.0))).source, SourceId(0));
}

TEST_F(SourceRegistryTest, RefinementOfAPendingReportMovesIt) {
  registry_.Add(Report(1, Uv(2.0, 3.0)));  // a candidate, pending
  EXPECT_EQ(registry_.Add(Refinement(1, 0, Uv(2.0, 3.25))).outcome, FusionOutcome::kPending);
  ASSERT_EQ(registry_.pending().size(), 1U);
  EXPECT_NEAR(registry_.pending()[0].uv_S.y(), 3.25, 1e-12);
}

TEST_F(SourceRegistryTest, RefinementOfAReportNeverHeldCountsAsAReportOfItsOwn) {
  registry_.Add(Report(1, Uv(2.0, 3.0), true, {1, 2}));
  // Robot 7 has no report 0 here (it was never accepted): its refinement is a declaration.
  const FusionResult result = registry_.Add(Refinement(7, 0, Uv(0.5, 0.5)));
  EXPECT_EQ(result.outcome, FusionOutcome::kConfirmedNew);
  ASSERT_EQ(registry_.sources().size(), 2U);
  EXPECT_NEAR(registry_.sources()[0].uv_S.y(), 3.0, 1e-12);  // robot 1's source did not move
}

TEST_F(SourceRegistryTest, SourceIdsFollowTheOrderOfConfirmation) {
  registry_.Add(Report(1, Uv(1.0, 1.0)));                    // pending, confirmed second
  registry_.Add(Report(3, Uv(3.5, 0.5), true, {3, 4}));      // confirmed first
  registry_.Add(Report(2, Uv(1.1, 1.0)));
  ASSERT_EQ(registry_.sources().size(), 2U);
  EXPECT_EQ(registry_.sources()[0].id, SourceId(0));
  EXPECT_NEAR(registry_.sources()[0].uv_S.x(), 3.5, 1e-12);
  EXPECT_EQ(registry_.sources()[1].id, SourceId(1));
  EXPECT_NEAR(registry_.sources()[1].uv_S.x(), 1.05, 1e-12);
  ASSERT_NE(registry_.Find(SourceId(1)), nullptr);
  EXPECT_EQ(registry_.Find(SourceId(2)), nullptr);
}

TEST_F(SourceRegistryTest, MeanIsRightAcrossTheSeamOfAClosedCylinder) {
  const double radius_m = 1.0;
  const double length_m = 2.0 * std::numbers::pi * radius_m;
  const CylinderSurface closed(radius_m, length_m, 2.0);
  SourceRegistry registry(closed);
  SourceReportRecord a = Report(1, Uv(0.05, 1.0));
  SourceReportRecord b = Report(2, Uv(length_m - 0.05, 1.0));
  registry.Add(a);
  ASSERT_EQ(registry.Add(b).outcome, FusionOutcome::kConfirmedNew);
  const ConfirmedSource& s = registry.sources().at(0);
  EXPECT_NEAR(closed.Distance(s.uv_S, Uv(0.0, 1.0)), 0.0, 1e-9);  // not u = π, the far side
}

TEST_F(SourceRegistryTest, OutcomeDoesNotDependOnTheOrderForSeparatedSources) {
  const std::vector<Uv> truth{Uv(2.0, 3.0), Uv(1.0, 1.0), Uv(3.5, 0.5)};
  std::vector<SourceReportRecord> reports;
  std::mt19937 rng(17);
  std::normal_distribution<double> jitter(0.0, 0.04);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    for (std::uint32_t robot = 1; robot <= 4; ++robot) {
      reports.push_back(Report(robot, truth[t] + Uv(jitter(rng), jitter(rng)), false, {},
                               10.0 * static_cast<double>(t) + robot));
    }
  }
  const auto fused = [&](std::vector<SourceReportRecord> order) {
    SourceRegistry registry(surface_);
    for (const SourceReportRecord& r : order) registry.Add(r);
    std::vector<std::pair<double, double>> positions;
    for (const ConfirmedSource& s : registry.sources()) positions.emplace_back(s.uv_S.x(), s.uv_S.y());
    std::sort(positions.begin(), positions.end());
    return positions;
  };
  const auto reference = fused(reports);
  ASSERT_EQ(reference.size(), 3U);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(reports.begin(), reports.end(), rng);
    const auto shuffled = fused(reports);
    ASSERT_EQ(shuffled.size(), reference.size());
    for (std::size_t i = 0; i < reference.size(); ++i) {
      EXPECT_NEAR(shuffled[i].first, reference[i].first, 1e-12);
      EXPECT_NEAR(shuffled[i].second, reference[i].second, 1e-12);
    }
  }
}

TEST_F(SourceRegistryTest, EvaluateMatchesSourcesAndTruthBothWays) {
  registry_.Add(Report(1, Uv(2.1, 3.0), true, {1, 2}, 30.0));
  registry_.Add(Report(1, Uv(1.0, 1.2), true, {1, 3}, 50.0));
  const TruthEvaluation e = registry_.Evaluate({Uv(2.0, 3.0), Uv(1.0, 1.0), Uv(3.5, 0.5)});
  ASSERT_EQ(e.per_source.size(), 2U);
  EXPECT_EQ(e.per_source[0].nearest_truth, 0U);
  EXPECT_NEAR(e.per_source[0].error_m, 0.1, 1e-12);
  EXPECT_EQ(e.per_source[1].nearest_truth, 1U);
  EXPECT_NEAR(e.per_source[1].error_m, 0.2, 1e-12);
  ASSERT_EQ(e.per_truth.size(), 3U);
  EXPECT_EQ(e.per_truth[0].nearest, SourceId(0));
  EXPECT_DOUBLE_EQ(e.per_truth[0].time_found_s, 30.0);
  EXPECT_EQ(e.per_truth[2].nearest, SourceId(1));  // (1, 1.2) is nearer to (3.5, 0.5)
  EXPECT_NEAR(e.per_truth[2].distance_m, std::hypot(2.5, 0.7), 1e-12);
}

TEST_F(SourceRegistryTest, EvaluateWithoutSourcesHasNoNearest) {
  const TruthEvaluation e = registry_.Evaluate({Uv(2.0, 3.0)});
  EXPECT_TRUE(e.per_source.empty());
  ASSERT_EQ(e.per_truth.size(), 1U);
  EXPECT_FALSE(e.per_truth[0].nearest.has_value());
}

TEST_F(SourceRegistryTest, PendingReportsAreBounded) {
  SourceRegistry registry(surface_, SourceFusionParams{.max_pending_reports = 2});
  registry.Add(Report(1, Uv(0.5, 0.5)));
  registry.Add(Report(1, Uv(1.5, 1.5)));
  registry.Add(Report(1, Uv(2.5, 2.5)));
  ASSERT_EQ(registry.pending().size(), 2U);
  EXPECT_NEAR(registry.pending()[0].uv_S.x(), 1.5, 1e-12);  // the oldest went
}

TEST_F(SourceRegistryTest, RestoredRegistryFusesLikeTheOriginal) {
  registry_.Add(Report(1, Uv(2.0, 3.0)));
  registry_.Add(Report(2, Uv(2.1, 3.0)));
  registry_.Add(Report(5, Uv(0.5, 0.5)));
  SourceRegistry restored(surface_);
  restored.Restore(registry_.state());
  const SourceReportRecord next = Report(4, Uv(2.0, 3.2));
  registry_.Add(next);
  restored.Add(next);
  ASSERT_EQ(restored.sources().size(), 1U);
  EXPECT_EQ(restored.sources()[0].uv_S, registry_.sources()[0].uv_S);
  EXPECT_EQ(restored.sources()[0].uncertainty_m, registry_.sources()[0].uncertainty_m);
  EXPECT_EQ(restored.sources()[0].confirmed_by, registry_.sources()[0].confirmed_by);
  EXPECT_EQ(restored.pending().size(), 1U);
  EXPECT_EQ(restored.Add(Report(6, Uv(0.5, 0.6))).source, SourceId(1));
  // The restored registry knows which report is which: a refinement moves the same one.
  const SourceReportRecord refinement = Refinement(1, 0, Uv(2.0, 2.9));
  EXPECT_EQ(registry_.Add(refinement).outcome, FusionOutcome::kRefined);
  EXPECT_EQ(restored.Add(refinement).outcome, FusionOutcome::kRefined);
  EXPECT_EQ(restored.sources()[0].uv_S, registry_.sources()[0].uv_S);
}

TEST_F(SourceRegistryTest, RestoreRejectsAnInconsistentState) {
  SourceRegistry::State state;
  state.next_id = 1;
  state.sources.push_back(SourceRegistry::SourceState{});
  state.sources[0].source.report_count = 0;
  try {
    registry_.Restore(state);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("source 0: report_count = 0 with 0 reports; expected the number of "
                                    "reports, >= 1"));
  }
}

TEST_F(SourceRegistryTest, InvalidRadiusThrowsNamingTheField) {
  try {
    SourceRegistry registry(surface_, SourceFusionParams{.merge_radius_m = -1.0});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_THAT(e.what(), HasSubstr("SourceFusionParams.merge_radius_m = -1 is not valid"));
  }
}

}  // namespace
}  // namespace swarmtwin
