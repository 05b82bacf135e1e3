#include "services/controller/potential_field.hpp"

#include <gtest/gtest.h>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

TEST(PotentialFieldTest, RepulsionFollowsEquationTwo) {
  const RepulsionParams params{2e-5, 0.1};
  const Uv from_point(0.03, 0.04);  // d = 0.05
  const Uv r = Repulsion(from_point, params);
  const double scale = 2e-5 * (1.0 / 0.05 - 1.0 / 0.1) / (0.05 * 0.05 * 0.05);
  EXPECT_NEAR(r.x(), scale * 0.03, 1e-12);
  EXPECT_NEAR(r.y(), scale * 0.04, 1e-12);
  // Points away from the repulsor, along the line to it.
  EXPECT_GT(r.dot(from_point), 0.0);
  EXPECT_NEAR(r.x() * from_point.y() - r.y() * from_point.x(), 0.0, 1e-15);
}

TEST(PotentialFieldTest, RepulsionIsZeroAtAndBeyondThreshold) {
  const RepulsionParams params{2e-5, 0.1};
  EXPECT_EQ(Repulsion(Uv(0.1, 0.0), params), Uv::Zero());
  EXPECT_EQ(Repulsion(Uv(0.0, 0.2), params), Uv::Zero());
}

TEST(PotentialFieldTest, RepulsionGrowsAsTheDistanceShrinks) {
  const RepulsionParams params{2e-5, 0.1};
  EXPECT_GT(Repulsion(Uv(0.03, 0.0), params).norm(), Repulsion(Uv(0.06, 0.0), params).norm());
}

TEST(PotentialFieldTest, DefaultWeightsGiveOneStepAtHalfThreshold) {
  const CollisionAvoidanceParams params;
  EXPECT_NEAR(Repulsion(Uv(0.05, 0.0), params.wall).norm(), 0.05, 1e-12);
  EXPECT_NEAR(Repulsion(Uv(0.075, 0.0), params.robot).norm(), 0.05, 1e-3);
}

TEST(PotentialFieldTest, CornerPushesAwayFromBothWalls) {
  const PlaneSurface surface(4.0, 4.0);
  const CollisionAvoidanceParams params;
  const RepulsionSum sum = TotalRepulsion(surface, Uv(0.05, 0.06), {}, params);
  EXPECT_EQ(sum.active_terms, 2);
  EXPECT_GT(sum.velocity_S.x(), 0.0);
  EXPECT_GT(sum.velocity_S.y(), 0.0);
}

TEST(PotentialFieldTest, ObstacleAndRobotRepelAlongTheirNearestPoints) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{1.0, 2.0, 1.0, 2.0});
  const CollisionAvoidanceParams params;
  // 6 cm right of the obstacle's right side, a robot 10 cm above.
  const Uv uv(2.06, 1.5);
  const RepulsionSum sum = TotalRepulsion(surface, uv, {Uv(2.06, 1.6)}, params);
  EXPECT_EQ(sum.active_terms, 2);
  const Uv obstacle_term = Repulsion(Uv(0.06, 0.0), params.obstacle);
  const Uv robot_term = Repulsion(Uv(0.0, -0.1), params.robot);
  EXPECT_NEAR(sum.velocity_S.x(), obstacle_term.x(), 1e-12);
  EXPECT_NEAR(sum.velocity_S.y(), robot_term.y(), 1e-12);
  EXPECT_GT(sum.velocity_S.x(), 0.0);
  EXPECT_LT(sum.velocity_S.y(), 0.0);
}

TEST(PotentialFieldTest, NothingNearMeansNoTerms) {
  const PlaneSurface surface(4.0, 4.0);
  const RepulsionSum sum = TotalRepulsion(surface, Uv(2.0, 2.0), {Uv(3.0, 3.0)}, {});
  EXPECT_EQ(sum.active_terms, 0);
  EXPECT_EQ(sum.velocity_S, Uv::Zero());
}

}  // namespace
}  // namespace swarmtwin
