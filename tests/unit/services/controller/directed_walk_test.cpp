#include "services/controller/directed_walk.hpp"

#include <gtest/gtest.h>

#include <random>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

RegionCoverage Window(double covered) {
  RegionCoverage window;
  window.covered_fraction = covered;
  window.cells = 10;
  return window;
}

TEST(DirectedWalkTest, RouletteOddsGrowQuadraticallyWithUncoveredFraction) {
  const std::vector<double> odds = RouletteOdds({Window(0.0), Window(0.5), Window(0.75)}, 2.0);
  ASSERT_EQ(odds.size(), 3u);
  EXPECT_NEAR(odds[0] + odds[1] + odds[2], 1.0, 1e-12);
  EXPECT_NEAR(odds[0] / odds[1], 4.0, 1e-12);   // (1 / 0.5)²
  EXPECT_NEAR(odds[1] / odds[2], 4.0, 1e-12);   // (0.5 / 0.25)²
  EXPECT_NEAR(odds[0] / odds[2], 16.0, 1e-12);  // (1 / 0.25)²
}

TEST(DirectedWalkTest, FullyCoveredWindowsHaveNoOdds) {
  const std::vector<double> odds = RouletteOdds({Window(1.0), Window(1.0)}, 2.0);
  EXPECT_EQ(odds[0], 0.0);
  EXPECT_EQ(odds[1], 0.0);
}

TEST(DirectedWalkTest, SpinRouletteStopsWhereTheCumulativeOddsPassTheSpin) {
  const std::vector<double> odds{0.5, 0.0, 0.3, 0.2};
  EXPECT_EQ(SpinRoulette(odds, 0.0), 0u);
  EXPECT_EQ(SpinRoulette(odds, 0.49), 0u);
  EXPECT_EQ(SpinRoulette(odds, 0.5), 2u);
  EXPECT_EQ(SpinRoulette(odds, 0.79), 2u);
  EXPECT_EQ(SpinRoulette(odds, 0.85), 3u);
  EXPECT_EQ(SpinRoulette(odds, 1.0), 3u);
}

TEST(DirectedWalkTest, SampledFrequenciesMatchTheOdds) {
  const std::vector<double> odds = RouletteOdds({Window(0.0), Window(0.5)}, 2.0);  // 0.8, 0.2
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int first = 0;
  constexpr int kSpins = 100000;
  for (int i = 0; i < kSpins; ++i) first += SpinRoulette(odds, uniform(rng)) == 0 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(first) / kSpins, 0.8, 0.01);
}

TEST(DirectedWalkTest, GoalLiesInTheUncoveredPart) {
  const PlaneSurface surface(4.0, 4.0);
  CoverageMap replica(surface, CoverageMapParams{});
  for (double u = 0.0; u < 2.0; u += 0.05) {
    for (double v = 0.0; v <= 4.0; v += 0.05) replica.Observe(Uv(u, v));
  }
  std::mt19937_64 rng(9);
  int far = 0;
  for (int i = 0; i < 50; ++i) {
    const std::optional<Uv> goal = ChooseDirectedWalkGoal(replica, DirectedWalkParams{}, rng);
    ASSERT_TRUE(goal.has_value());
    EXPECT_GE(goal->x(), 2.0 - 1e-9);
    EXPECT_TRUE(HasClearance(surface, *goal, DirectedWalkParams{}.goal_clearance_m));
    far += goal->x() > 2.4 ? 1 : 0;
  }
  EXPECT_GT(far, 25);
}

TEST(DirectedWalkTest, GoalAvoidsObstacles) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{1.0, 3.0, 1.0, 3.0});
  const CoverageMap replica(surface, CoverageMapParams{});
  std::mt19937_64 rng(1);
  for (int i = 0; i < 30; ++i) {
    const std::optional<Uv> goal = ChooseDirectedWalkGoal(replica, DirectedWalkParams{}, rng);
    ASSERT_TRUE(goal.has_value());
    EXPECT_TRUE(HasClearance(surface, *goal, 0.15)) << goal->transpose();
  }
}

}  // namespace
}  // namespace swarmtwin
