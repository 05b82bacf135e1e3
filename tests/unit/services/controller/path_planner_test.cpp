#include "services/controller/path_planner.hpp"

#include <gtest/gtest.h>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

TEST(PathPlannerTest, GoalInPlainSightIsTheWaypoint) {
  const PlaneSurface surface(4.0, 4.0);
  WavefrontPlanner planner(surface, PathPlannerParams{});
  ASSERT_TRUE(planner.SetGoal(Uv(3.0, 3.0)));
  EXPECT_EQ(*planner.NextWaypoint(Uv(1.0, 1.0)), Uv(3.0, 3.0));
}

TEST(PathPlannerTest, ARobotInsideTheMarginOfAThinRidgeStepsOutOnItsOwnSide) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{0.5, 1.7, 1.9, 2.1});
  WavefrontPlanner planner(surface, PathPlannerParams{});
  ASSERT_TRUE(planner.SetGoal(Uv(1.0, 1.5)));
  // 5 cm above the ridge, where collision avoidance leaves a robot: the nearest free cells
  // across the 0.2 m ridge are closer than those around its end, but not in line of sight.
  const Uv uv(1.125, 2.15);
  const std::optional<Uv> aim = planner.NextWaypoint(uv);
  ASSERT_TRUE(aim.has_value());
  EXPECT_GE(aim->y(), 2.1 + 0.12) << aim->transpose();
}

TEST(PathPlannerTest, WalksAroundAnObstacleBetweenRobotAndGoal) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{0.8, 3.2, 1.9, 2.1});
  WavefrontPlanner planner(surface, PathPlannerParams{});
  const Uv goal(2.0, 3.0);
  ASSERT_TRUE(planner.SetGoal(goal));
  Uv uv(2.0, 1.0);
  const double length = *planner.PathLength(uv);
  EXPECT_GT(length, 2.0 * std::sqrt(1.2 * 1.2 + 1.0));  // around an end of the ridge
  int steps = 0;
  for (; steps < 400 && (uv - goal).norm() > 0.05; ++steps) {
    const std::optional<Uv> aim = planner.NextWaypoint(uv);
    ASSERT_TRUE(aim.has_value()) << uv.transpose();
    const Uv d = *aim - uv;
    uv += d.norm() > 0.05 ? Uv(d * (0.05 / d.norm())) : d;
    ASSERT_TRUE(surface.IsInspectable(uv)) << uv.transpose();
    for (const RectUv& obstacle : surface.obstacles()) {
      EXPECT_GE((obstacle.NearestPoint(uv) - uv).norm(), 0.1) << uv.transpose();
    }
  }
  EXPECT_LE((uv - goal).norm(), 0.05);
  EXPECT_LT(steps * 0.05, 1.3 * length);
}

TEST(PathPlannerTest, UnreachableGoalGivesNoWaypoint) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{0.0, 4.0, 1.9, 2.1});  // splits the patch in two
  WavefrontPlanner planner(surface, PathPlannerParams{});
  ASSERT_TRUE(planner.SetGoal(Uv(2.0, 3.0)));
  EXPECT_FALSE(planner.NextWaypoint(Uv(2.0, 1.0)).has_value());
  EXPECT_FALSE(planner.PathLength(Uv(2.0, 1.0)).has_value());
}

}  // namespace
}  // namespace swarmtwin
