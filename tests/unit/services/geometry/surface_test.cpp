#include "services/geometry/surface.hpp"

#include "services/common/error.hpp"

#include <Eigen/Geometry>
#include "tests/support/error_message.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace swarmtwin {
namespace {

constexpr double kPi = std::numbers::pi;

using test::ErrorMessage;

std::vector<Uv> RandomUvs(const Surface& s, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, s.u_length_m());
  std::uniform_real_distribution<double> v(0.0, s.v_length_m());
  std::vector<Uv> result;
  for (int i = 0; i < n; ++i) result.emplace_back(u(rng), v(rng));
  return result;
}

TEST(CylinderSurfaceTest, PointAtFollowsTheDocumentedEmbedding) {
  const CylinderSurface s(4.0, 4.0, 4.0);
  EXPECT_TRUE(s.PointAt(Uv(0.0, 1.5)).isApprox(Eigen::Vector3d(4.0, 0.0, 1.5)));
  // A quarter turn is u = R pi / 2 and lands on +y.
  const Eigen::Vector3d quarter = CylinderSurface(4.0, 2 * kPi * 4.0, 1.0).PointAt(Uv(2 * kPi, 0));
  EXPECT_NEAR(quarter.x(), 0.0, 1e-12);
  EXPECT_NEAR(quarter.y(), 4.0, 1e-12);
  EXPECT_EQ(s.kind(), "cylinder");
  EXPECT_FALSE(s.wraps_u());
}

TEST(CylinderSurfaceTest, ProjectInvertsPointAt) {
  const CylinderSurface s(4.0, 4.0, 4.0);
  for (const Uv& uv : RandomUvs(s, 200, 1)) {
    const std::optional<Uv> back = s.Project(s.PointAt(uv), 1e-9);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR(back->x(), uv.x(), 1e-9);
    EXPECT_NEAR(back->y(), uv.y(), 1e-9);
  }
}

TEST(CylinderSurfaceTest, ProjectAcceptsPointsWithinToleranceOnly) {
  const CylinderSurface s(4.0, 4.0, 4.0);
  const SurfaceFrame f = s.FrameAt(Uv(2.0, 2.0));
  const std::optional<Uv> near = s.Project(f.p_W + 0.04 * f.normal_W, 0.05);
  ASSERT_TRUE(near.has_value());
  EXPECT_NEAR(near->x(), 2.0, 1e-12);
  EXPECT_NEAR(near->y(), 2.0, 1e-12);
  EXPECT_FALSE(s.Project(f.p_W + 0.06 * f.normal_W, 0.05).has_value());
  EXPECT_FALSE(s.Project(f.p_W - 0.06 * f.normal_W, 0.05).has_value());
  // Beyond the end of the arc: near the edge u = L it projects onto the edge, far off it fails.
  const Eigen::Vector3d past_end = s.PointAt(Uv(4.02, 1.0));
  const std::optional<Uv> edge = s.Project(past_end, 0.05);
  ASSERT_TRUE(edge.has_value());
  EXPECT_NEAR(edge->x(), 4.0, 1e-12);
  EXPECT_FALSE(s.Project(s.PointAt(Uv(5.0, 1.0)), 0.05).has_value());
  EXPECT_FALSE(s.Project(s.PointAt(Uv(1.0, 4.2)), 0.05).has_value());
  EXPECT_FALSE(s.Project(Eigen::Vector3d(NAN, 0, 0), 1.0).has_value());
}

TEST(CylinderSurfaceTest, FramesAreOrthonormalRightHandedAndOutward) {
  const CylinderSurface s(4.0, 2 * kPi * 4.0, 3.0);
  for (const Uv& uv : RandomUvs(s, 100, 2)) {
    const SurfaceFrame f = s.FrameAt(uv);
    EXPECT_NEAR(f.normal_W.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.tangent_u_W.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.tangent_v_W.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.normal_W.dot(f.tangent_u_W), 0.0, 1e-12);
    EXPECT_NEAR(f.normal_W.dot(f.tangent_v_W), 0.0, 1e-12);
    EXPECT_NEAR(f.tangent_u_W.dot(f.tangent_v_W), 0.0, 1e-12);
    EXPECT_TRUE(f.tangent_u_W.cross(f.tangent_v_W).isApprox(f.normal_W, 1e-12));
    // Outward: away from the axis.
    const Eigen::Vector3d radial(f.p_W.x(), f.p_W.y(), 0.0);
    EXPECT_GT(f.normal_W.dot(radial), 0.0);
    EXPECT_TRUE(f.p_W.isApprox(s.PointAt(uv)));
    // The tangent points along increasing u.
    const Eigen::Vector3d ahead = s.PointAt(uv + Uv(1e-6, 0.0));
    EXPECT_GT((ahead - f.p_W).dot(f.tangent_u_W), 0.0);
  }
}

TEST(CylinderSurfaceTest, DistanceIsTheUnrolledDistanceAndAtLeastTheChord) {
  const CylinderSurface s(4.0, 4.0, 4.0);
  const std::vector<Uv> a = RandomUvs(s, 100, 3);
  const std::vector<Uv> b = RandomUvs(s, 100, 4);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = s.Distance(a[i], b[i]);
    EXPECT_DOUBLE_EQ(d, (a[i] - b[i]).norm());
    EXPECT_GE(d + 1e-12, (s.PointAt(a[i]) - s.PointAt(b[i])).norm());
  }
  // Along the arc the surface distance exceeds the chord strictly: 2 R sin(s / 2R) < s.
  EXPECT_NEAR(s.Distance(Uv(0, 1), Uv(4, 1)), 4.0, 1e-12);
  EXPECT_NEAR((s.PointAt(Uv(0, 1)) - s.PointAt(Uv(4, 1))).norm(), 8.0 * std::sin(0.5), 1e-12);
}

TEST(CylinderSurfaceTest, ClosedCylinderWrapsTheShortWayRound) {
  const double circumference = 2 * kPi * 4.0;
  const CylinderSurface s(4.0, circumference, 4.0);
  EXPECT_TRUE(s.wraps_u());
  EXPECT_NEAR(s.Distance(Uv(0.1, 1.0), Uv(circumference - 0.2, 1.0)), 0.3, 1e-12);
  const Uv d = s.Displacement(Uv(0.1, 1.0), Uv(circumference - 0.2, 1.4));
  EXPECT_NEAR(d.x(), -0.3, 1e-12);
  EXPECT_NEAR(d.y(), 0.4, 1e-12);
  EXPECT_NEAR(s.Normalize(Uv(-0.5, 2.0)).x(), circumference - 0.5, 1e-12);
  EXPECT_NEAR(s.Normalize(Uv(circumference + 0.25, 2.0)).x(), 0.25, 1e-12);
  EXPECT_GE(s.Normalize(Uv(-1e-18, 0.0)).x(), 0.0);
  EXPECT_LT(s.Normalize(Uv(-1e-18, 0.0)).x(), circumference);
  // Across the seam both points are inside and PointAt agrees with the normalized u.
  EXPECT_TRUE(s.Contains(Uv(-0.5, 2.0)));
  EXPECT_TRUE(s.PointAt(Uv(-0.5, 2.0)).isApprox(s.PointAt(s.Normalize(Uv(-0.5, 2.0)))));
  // Project returns u in [0, L).
  const std::optional<Uv> back = s.Project(s.PointAt(Uv(-0.5, 2.0)), 1e-9);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->x(), circumference - 0.5, 1e-9);
  // No walls in u: the nearest wall is in v.
  EXPECT_NEAR(s.WallDistance(Uv(0.01, 2.0)), 2.0, 1e-12);
}

TEST(CylinderSurfaceTest, OpenPatchDoesNotWrap) {
  const CylinderSurface s(4.0, 4.0, 4.0);
  EXPECT_NEAR(s.Distance(Uv(0.1, 0.0), Uv(3.9, 0.0)), 3.8, 1e-12);
  EXPECT_EQ(s.Normalize(Uv(-0.5, 1.0)), Uv(-0.5, 1.0));
  EXPECT_FALSE(s.Contains(Uv(-0.5, 1.0)));
}

TEST(CylinderSurfaceTest, RejectsInvalidDimensionsWithMessages) {
  EXPECT_NE(ErrorMessage([] { CylinderSurface(-1.0, 1.0, 1.0); }).find("radius_m = -1"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([] { CylinderSurface(4.0, NAN, 1.0); }).find("arc_length_m = nan"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([] { CylinderSurface(4.0, 1.0, 0.0); }).find("axial_length_m = 0"),
            std::string::npos);
  const std::string too_long = ErrorMessage([] { CylinderSurface(1.0, 7.0, 1.0); });
  EXPECT_NE(too_long.find("arc_length_m = 7 exceeds the circumference"), std::string::npos)
      << too_long;
}

TEST(PlaneSurfaceTest, EmbeddingFrameAndProjection) {
  const PlaneSurface s(3.0, 2.0);
  EXPECT_EQ(s.kind(), "plane");
  EXPECT_TRUE(s.PointAt(Uv(1.5, 0.5)).isApprox(Eigen::Vector3d(1.5, 0.5, 0.0)));
  const SurfaceFrame f = s.FrameAt(Uv(1.0, 1.0));
  EXPECT_EQ(f.normal_W, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(f.tangent_u_W.cross(f.tangent_v_W).isApprox(f.normal_W));
  for (const Uv& uv : RandomUvs(s, 50, 5)) {
    const std::optional<Uv> back = s.Project(s.PointAt(uv), 0.0);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, uv);
  }
  EXPECT_FALSE(s.Project(Eigen::Vector3d(1.0, 1.0, 0.2), 0.1).has_value());
  EXPECT_FALSE(s.Project(Eigen::Vector3d(3.5, 1.0, 0.0), 0.1).has_value());
  const std::optional<Uv> edge = s.Project(Eigen::Vector3d(3.05, 1.0, 0.0), 0.1);
  ASSERT_TRUE(edge.has_value());
  EXPECT_EQ(*edge, Uv(3.0, 1.0));
  EXPECT_NE(ErrorMessage([&] { s.Project(Eigen::Vector3d::Zero(), -1.0); })
                .find("tolerance_m = -1"),
            std::string::npos);
}

TEST(PlaneSurfaceTest, RejectsInvalidDimensionsWithMessages) {
  EXPECT_NE(ErrorMessage([] { PlaneSurface(0.0, 1.0); }).find("PlaneSurface: u_length_m = 0"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([] { PlaneSurface(1.0, INFINITY); }).find("v_length_m = inf"),
            std::string::npos);
}

TEST(SurfaceTest, ObstaclesAreNotInspectable) {
  PlaneSurface s(4.0, 4.0);
  s.AddObstacle(RectUv{1.0, 2.0, 1.0, 1.5});
  EXPECT_TRUE(s.IsInspectable(Uv(0.5, 0.5)));
  EXPECT_FALSE(s.IsInspectable(Uv(1.5, 1.2)));
  EXPECT_FALSE(s.IsInspectable(Uv(1.0, 1.0)));  // closed: the boundary belongs to the obstacle
  EXPECT_FALSE(s.IsInspectable(Uv(4.1, 1.0)));  // off the patch
  EXPECT_FALSE(s.IsInspectable(Uv(NAN, 1.0)));
  EXPECT_TRUE(s.Contains(Uv(4.0, 4.0)));
  EXPECT_DOUBLE_EQ(s.inspectable_area_m2(), 16.0 - 0.5);
}

TEST(SurfaceTest, ObstacleTouchingTheSeamBlocksBothSides) {
  CylinderSurface s(1.0, 2 * kPi, 1.0);
  s.AddObstacle(RectUv{2 * kPi - 0.5, 2 * kPi, 0.2, 0.4});
  EXPECT_FALSE(s.IsInspectable(Uv(0.0, 0.3)));     // u = 0 is u = L
  EXPECT_FALSE(s.IsInspectable(Uv(-0.25, 0.3)));   // the same point as L - 0.25
  EXPECT_TRUE(s.IsInspectable(Uv(0.01, 0.3)));
}

TEST(SurfaceTest, CountsTheObstaclesASegmentCrossesEachOnceAndGrownByAMargin) {
  PlaneSurface s(4.0, 4.0);
  s.AddObstacle(RectUv{1.0, 2.0, 1.0, 1.5});
  s.AddObstacle(RectUv{2.5, 3.0, 1.0, 1.5});
  EXPECT_EQ(s.ObstaclesCrossed(Uv(0.5, 1.2), Uv(3.5, 1.2)), 2);
  EXPECT_EQ(s.ObstaclesCrossed(Uv(0.5, 1.2), Uv(1.5, 1.2)), 1);  // ends inside the first
  EXPECT_EQ(s.ObstaclesCrossed(Uv(0.5, 1.5), Uv(2.2, 1.5)), 1);  // along its boundary
  // Passing 0.05 m above the first: clear of it, but not of it grown by 0.1 m.
  EXPECT_EQ(s.ObstaclesCrossed(Uv(0.5, 1.55), Uv(2.2, 1.55)), 0);
  EXPECT_EQ(s.ObstaclesCrossed(Uv(0.5, 1.55), Uv(2.2, 1.55), 0.1), 1);
  EXPECT_EQ(s.ObstaclesCrossed(Uv(0.5, 1.55), Uv(2.2, 1.55), 0.04), 0);
}

TEST(SurfaceTest, ObstacleGrownByAMarginIsCrossedAcrossTheSeam) {
  CylinderSurface s(1.0, 2 * kPi, 1.0);
  s.AddObstacle(RectUv{0.1, 0.3, 0.2, 0.4});
  // From just left of the seam the short way round passes 0.05 m below the obstacle.
  EXPECT_EQ(s.ObstaclesCrossed(Uv(2 * kPi - 0.2, 0.15), Uv(0.6, 0.15)), 0);
  EXPECT_EQ(s.ObstaclesCrossed(Uv(2 * kPi - 0.2, 0.15), Uv(0.6, 0.15), 0.1), 1);
}

TEST(SurfaceTest, RejectsInvalidObstaclesWithMessages) {
  PlaneSurface s(4.0, 4.0);
  const std::string inverted = ErrorMessage([&] { s.AddObstacle(RectUv{2.0, 1.0, 0.0, 1.0}); });
  EXPECT_NE(inverted.find("Surface::AddObstacle: obstacle [2, 1] x [0, 1]"), std::string::npos)
      << inverted;
  const std::string outside = ErrorMessage([&] { s.AddObstacle(RectUv{3.0, 5.0, 0.0, 1.0}); });
  EXPECT_NE(outside.find("lies outside the patch [0, 4] x [0, 4]"), std::string::npos) << outside;
  EXPECT_TRUE(s.obstacles().empty());
}

TEST(RectUvTest, NearestPointIsTheClampedPoint) {
  const RectUv r{1.0, 2.0, 3.0, 5.0};
  EXPECT_EQ(r.NearestPoint(Uv(0.0, 4.0)), Uv(1.0, 4.0));
  EXPECT_EQ(r.NearestPoint(Uv(3.0, 6.0)), Uv(2.0, 5.0));
  EXPECT_EQ(r.NearestPoint(Uv(1.5, 4.0)), Uv(1.5, 4.0));  // inside: itself
  EXPECT_DOUBLE_EQ(r.area_m2(), 2.0);
  EXPECT_TRUE(r.Contains(Uv(2.0, 5.0)));
  EXPECT_FALSE(r.Contains(Uv(2.0001, 5.0)));
}

TEST(SurfaceTest, NearestWallPointIsOnTheClosestWall) {
  const PlaneSurface s(4.0, 4.0);
  EXPECT_EQ(s.NearestWallPoint(Uv(0.3, 2.0)), Uv(0.0, 2.0));
  EXPECT_EQ(s.NearestWallPoint(Uv(3.9, 2.0)), Uv(4.0, 2.0));
  EXPECT_EQ(s.NearestWallPoint(Uv(2.0, 0.2)), Uv(2.0, 0.0));
  EXPECT_EQ(s.NearestWallPoint(Uv(2.0, 3.7)), Uv(2.0, 4.0));
  EXPECT_EQ(s.NearestWallPoint(Uv(5.0, -1.0)), Uv(4.0, 0.0));  // outside: nearest boundary point
  EXPECT_NEAR(s.WallDistance(Uv(2.0, 3.7)), 0.3, 1e-12);
  EXPECT_NEAR(s.WallDistance(Uv(5.0, 5.0)), std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace swarmtwin
