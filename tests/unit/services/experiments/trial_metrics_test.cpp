#include "services/experiments/trial_metrics.hpp"

#include "tests/unit/services/experiments/test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmtwin::experiments {
namespace {

using test_helpers::ThrownMessage;
using test_helpers::Track;
using test_helpers::WalkThenStand;

MissionConfig PaperConfig() {
  MissionConfig config;
  config.mission.robot_count = 8;
  config.controller.coverage_threshold = 0.8;
  config.coverage.covered_threshold = 0.5;
  config.coverage.sensor.sigma_m = 0.1;
  config.body.step_length_m = 0.05;
  config.body.gait_cycle_s = 3.0;
  return config;
}

TEST(LongestStillRun, CountsConsecutiveTicksWithoutMovement) {
  const PlaneSurface surface(4.0, 4.0);
  EXPECT_EQ(LongestStillRun(Track(WalkThenStand(3, 5)), surface, 1e-3), 5);
  EXPECT_EQ(LongestStillRun(Track(WalkThenStand(10, 0)), surface, 1e-3), 0);
}

TEST(LongestStillRun, RestartsWhenTheRobotMovesAgain) {
  const PlaneSurface surface(4.0, 4.0);
  std::vector<Uv> positions = WalkThenStand(2, 4);
  const std::vector<Uv> more = WalkThenStand(1, 2);
  positions.insert(positions.end(), more.begin(), more.end());  // jumps back to (1, 1): a move
  EXPECT_EQ(LongestStillRun(Track(positions), surface, 1e-3), 4);
}

TEST(LongestStillRun, IgnoresPausedAndDoneRobots) {
  const PlaneSurface surface(4.0, 4.0);
  EXPECT_EQ(LongestStillRun(Track(WalkThenStand(1, 30), ControlState::kPaused), surface, 1e-3), 0);
  EXPECT_EQ(LongestStillRun(Track(WalkThenStand(1, 30), ControlState::kDone), surface, 1e-3), 0);
}

TEST(LongestStillRun, OfAnEmptyTrackIsZero) {
  const PlaneSurface surface(4.0, 4.0);
  EXPECT_EQ(LongestStillRun({}, surface, 1e-3), 0);
}

TEST(CoverageLowerBound, IsThresholdTimesAreaOverRobotsSweepWidthAndSpeed) {
  const PlaneSurface surface(4.0, 4.0);
  const CoverageBound bound = CoverageLowerBound(PaperConfig(), surface);
  const double width_m = 2.0 * 0.1 * std::sqrt(2.0 * std::log(2.0));  // certainty 0.5 of a peak-1 Gaussian
  EXPECT_NEAR(bound.sweep_width_m, width_m, 1e-12);
  EXPECT_NEAR(bound.speed_mps, 0.05 / 3.0, 1e-15);
  EXPECT_NEAR(bound.seconds(), 0.8 * 16.0 / (8.0 * width_m * (0.05 / 3.0)), 1e-9);
}

TEST(CoverageLowerBound, CountsOnlyTheInspectableArea) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{1.0, 2.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(CoverageLowerBound(PaperConfig(), surface).inspectable_area_m2, 15.0);
}

TEST(CoverageLowerBound, RejectsASensorModelThatCanNeverCoverACell) {
  const PlaneSurface surface(4.0, 4.0);
  MissionConfig config = PaperConfig();
  config.coverage.sensor.peak_certainty = 0.4;
  EXPECT_NE(ThrownMessage([&] { CoverageLowerBound(config, surface); })
                .find("CoverageLowerBound: sweep width at the covered threshold = 0.000000"),
            std::string::npos);
}

TEST(StuckParams, RejectsFewerThanOneTick) {
  StuckParams params;
  params.still_ticks = 0;
  EXPECT_EQ(ThrownMessage([&] { params.Validate(); }),
            "StuckParams::still_ticks: expected an integer >= 1, got 0");
}

MissionResult TwoRobotResult(int still_ticks_of_robot_2) {
  MissionResult result;
  result.seed = 42;
  result.ticks = 100;
  result.end_time_s = 300.0;
  result.time_to_threshold_s = 297.0;
  result.final_covered_fraction = 0.8;
  SourceOutcome found;
  found.truth_uv_S = Uv(2.0, 3.0);
  found.found = true;
  found.error_m = 0.04;
  found.time_found_s = 120.0;
  SourceOutcome missed;
  missed.truth_uv_S = Uv(1.0, 1.0);
  result.sources = {found, missed};
  RobotOutcome a;
  a.robot_id = RobotId(1);
  a.seconds_in_state[static_cast<std::size_t>(ControlState::kRandomWalk)] = 200.0;
  a.seconds_in_state[static_cast<std::size_t>(ControlState::kCollisionAvoidance)] = 100.0;
  a.track = Track(WalkThenStand(30, 0));
  RobotOutcome b;
  b.robot_id = RobotId(2);
  b.seconds_in_state[static_cast<std::size_t>(ControlState::kPso)] = 300.0;
  b.track = Track(WalkThenStand(5, still_ticks_of_robot_2));
  result.robots = {a, b};
  return result;
}

// Two sources of the paper's widths (0.35 m across, 0.7 m along v) at a given distance along v.
GaussianFieldParams PairAlongV(double separation_m) {
  GaussianFieldParams params;
  params.sources = {VibrationSource{Uv(2.0, 2.0 - separation_m / 2.0)},
                    VibrationSource{Uv(2.0, 2.0 + separation_m / 2.0)}};
  return params;
}

TEST(ClimbToPeak, EndsOnTheSourceOfALoneGaussian) {
  const PlaneSurface surface(4.0, 4.0);
  GaussianFieldParams params;
  params.sources = {VibrationSource{Uv(1.5, 2.5)}};
  const GaussianVibrationField field(surface, params);
  EXPECT_LT((ClimbToPeak(field, surface, Uv(1.0, 1.5)) - Uv(1.5, 2.5)).norm(), 0.005);
}

TEST(SourcesWithOwnPeak, TellsAPairThatSumsToOneMaximumFromAPairWithTwo) {
  const PlaneSurface surface(4.0, 4.0);
  // Two equal Gaussians merge into one maximum below 2σ apart (here 1.4 m along v).
  const GaussianVibrationField merged(surface, PairAlongV(1.2));
  const std::vector<Uv> merged_uv{Uv(2.0, 1.4), Uv(2.0, 2.6)};
  for (const Uv& source_S : merged_uv) {
    EXPECT_LT((ClimbToPeak(merged, surface, source_S) - Uv(2.0, 2.0)).norm(), 0.005);  // the one maximum
  }
  EXPECT_EQ(SourcesWithOwnPeak(merged, surface, merged_uv, 0.5), (std::vector<bool>{false, false}));
  const GaussianVibrationField apart(surface, PairAlongV(2.0));
  EXPECT_EQ(SourcesWithOwnPeak(apart, surface, {Uv(2.0, 1.0), Uv(2.0, 3.0)}, 0.5),
            (std::vector<bool>{true, true}));
}

TEST(SourcesWithOwnPeak, CountsAPeakWithinTheMatchRadiusAsTheSourcesOwn) {
  const PlaneSurface surface(4.0, 4.0);
  // 1.2 m apart, the shared maximum lies 0.6 m from each source.
  const GaussianVibrationField merged(surface, PairAlongV(1.2));
  EXPECT_EQ(SourcesWithOwnPeak(merged, surface, {Uv(2.0, 1.4), Uv(2.0, 2.6)}, 0.65),
            (std::vector<bool>{true, true}));
}

TEST(MeasureTrial, TakesErrorsTimesAndTheRatioToTheBoundFromTheResult) {
  const PlaneSurface surface(4.0, 4.0);
  const CoverageBound bound = CoverageLowerBound(PaperConfig(), surface);
  const TrialMetrics m = MeasureTrial("s", TwoRobotResult(0), surface, bound, StuckParams{});
  EXPECT_EQ(m.seed, 42u);
  EXPECT_EQ(m.robots, 2);
  ASSERT_EQ(m.sources.size(), 2u);
  EXPECT_TRUE(m.sources[0].found);
  EXPECT_DOUBLE_EQ(m.sources[0].error_m, 0.04);
  EXPECT_DOUBLE_EQ(m.sources[0].time_found_s, 120.0);
  EXPECT_FALSE(m.sources[1].found);
  EXPECT_FALSE(m.all_sources_found());
  EXPECT_TRUE(m.threshold_reached());
  ASSERT_TRUE(m.threshold_to_bound_ratio.has_value());
  EXPECT_DOUBLE_EQ(*m.threshold_to_bound_ratio, 297.0 / bound.seconds());
}

TEST(MeasureTrial, ReportsSecondsPerStateInThePapersOrder) {
  const PlaneSurface surface(4.0, 4.0);
  const TrialMetrics m = MeasureTrial("s", TwoRobotResult(0), surface,
                                      CoverageLowerBound(PaperConfig(), surface), StuckParams{});
  ASSERT_EQ(m.robot_seconds.size(), 2u);
  // kReportedStates: CA, PSO, RW, DW, NICHE.
  EXPECT_DOUBLE_EQ(m.robot_seconds[0][0], 100.0);
  EXPECT_DOUBLE_EQ(m.robot_seconds[0][2], 200.0);
  EXPECT_DOUBLE_EQ(m.robot_seconds[1][1], 300.0);
  EXPECT_DOUBLE_EQ(m.mean_seconds_in(1), 150.0);
}

TEST(MeasureTrial, CountsARobotStillForStillTicksAsStuckAndOneTickLessAsNot) {
  const PlaneSurface surface(4.0, 4.0);
  const CoverageBound bound = CoverageLowerBound(PaperConfig(), surface);
  StuckParams stuck;
  stuck.still_ticks = 20;
  const TrialMetrics stuck_trial = MeasureTrial("s", TwoRobotResult(20), surface, bound, stuck);
  EXPECT_EQ(stuck_trial.stuck_robots, 1);
  EXPECT_EQ(stuck_trial.longest_still_ticks, 20);
  EXPECT_FALSE(stuck_trial.no_robot_stuck());
  const TrialMetrics fine = MeasureTrial("s", TwoRobotResult(19), surface, bound, stuck);
  EXPECT_EQ(fine.stuck_robots, 0);
  EXPECT_TRUE(fine.no_robot_stuck());
}

}  // namespace
}  // namespace swarmtwin::experiments
