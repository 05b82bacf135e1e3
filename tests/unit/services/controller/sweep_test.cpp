#include "services/controller/sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

TEST(SweepPlanTest, LanesCoverThePatchAtMostOneSpacingApartAndKeepClearance) {
  const PlaneSurface surface(4.0, 4.0);
  const SweepPlan plan(surface, SweepPlanParams{});
  EXPECT_EQ(plan.lane_count(), 19);  // 3.76 m between the side clearances / 0.22 m, rounded up, + 1
  EXPECT_LE(plan.lane_spacing_m(), 0.22);
  for (const SweepPoint& point : plan.points()) {
    EXPECT_GE(point.uv_S.x(), 0.12 - 1e-9);
    EXPECT_LE(point.uv_S.x(), 4.0 - 0.12 + 1e-9);
    EXPECT_GE(point.uv_S.y(), 0.15 - 1e-9);
    EXPECT_LE(point.uv_S.y(), 4.0 - 0.15 + 1e-9);
  }
  // A snake: lane 0 runs towards +v, lane 1 back.
  EXPECT_LT(plan.points().front().uv_S.y(), plan.points()[1].uv_S.y());
  EXPECT_EQ(plan.points().back().lane, 18);
}

TEST(SweepPlanTest, AnObstacleCutsTheLanesThatCrossIt) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{1.0, 2.0, 1.5, 2.5});
  const SweepPlan plan(surface, SweepPlanParams{});
  for (const SweepPoint& point : plan.points()) {
    const Uv nearest = surface.obstacles()[0].NearestPoint(point.uv_S);
    EXPECT_GE((nearest - point.uv_S).norm(), 0.12 - 1e-9) << point.uv_S.transpose();
  }
}

TEST(SweepPlanTest, PartitionGivesContiguousSharesOfEqualLength) {
  const PlaneSurface surface(4.0, 4.0);
  const SweepPlan plan(surface, SweepPlanParams{});
  const auto shares = plan.Partition(8);
  ASSERT_EQ(shares.size(), 8u);
  EXPECT_EQ(shares.front().first, 0u);
  EXPECT_EQ(shares.back().second, plan.points().size());
  for (std::size_t r = 0; r + 1 < shares.size(); ++r) EXPECT_EQ(shares[r].second, shares[r + 1].first);
  for (const auto& [first, last] : shares) {
    const double length = plan.points()[last - 1].s_m - plan.points()[first].s_m;
    EXPECT_NEAR(length, plan.length_m() / 8.0, 0.25);
  }
}

TEST(SweepPlanTest, PartitionRejectsZeroShares) {
  const PlaneSurface surface(4.0, 4.0);
  const SweepPlan plan(surface, SweepPlanParams{});
  try {
    plan.Partition(0);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "SweepPlan::Partition: expected shares >= 1, got 0");
  }
}

TEST(SweepPlanTest, ClosedCylinderLanesGoAllTheWayRound) {
  const CylinderSurface surface(1.0, 2.0 * M_PI, 2.0);
  const SweepPlan plan(surface, SweepPlanParams{});
  EXPECT_NEAR(plan.lane_spacing_m() * plan.lane_count(), 2.0 * M_PI, 1e-9);
}

TEST(RightOfWayTest, WaitsForARobotWithPriorityAheadButNotForever) {
  const PlaneSurface surface(4.0, 4.0);
  const RightOfWayParams params;
  const std::vector<NearbyRobot> ahead{{Uv(2.1, 2.0), true}};
  const RightOfWayOutcome wait = ApplyRightOfWay(surface, Uv(2.0, 2.0), Uv(0.05, 0.0), ahead, 0, params);
  EXPECT_TRUE(wait.waited);
  EXPECT_EQ(wait.velocity_S, Uv::Zero());
  const RightOfWayOutcome go =
      ApplyRightOfWay(surface, Uv(2.0, 2.0), Uv(0.05, 0.0), ahead, params.max_wait_steps, params);
  EXPECT_FALSE(go.waited);
  EXPECT_TRUE(go.acted);
  EXPECT_LT(go.velocity_S.dot(Uv(1.0, 0.0)), 1e-12);  // never towards it
  EXPECT_NEAR(go.velocity_S.norm(), 0.05, 1e-12);    // keeps right at full speed
}

TEST(RightOfWayTest, PassesOnTheSideAwayFromAWall) {
  // Heading +v along the wall u = 4 with a robot ahead: keeping to the right would be +u, into
  // the wall, where the body cannot step.
  const PlaneSurface surface(4.0, 4.0);
  const RightOfWayParams params;
  const std::vector<NearbyRobot> ahead{{Uv(3.9, 2.1), true}};
  const RightOfWayOutcome go =
      ApplyRightOfWay(surface, Uv(3.9, 2.0), Uv(0.0, 0.05), ahead, params.max_wait_steps, params);
  EXPECT_TRUE(go.acted);
  EXPECT_LT(go.velocity_S.x(), 0.0) << "away from the wall";
  EXPECT_NEAR(go.velocity_S.norm(), 0.05, 1e-12);
  // Away from every wall it keeps to the right, as before.
  const RightOfWayOutcome open = ApplyRightOfWay(surface, Uv(2.0, 2.0), Uv(0.0, 0.05),
                                                 {{Uv(2.0, 2.1), true}}, params.max_wait_steps, params);
  EXPECT_GT(open.velocity_S.x(), 0.0);
}

TEST(RightOfWayTest, IgnoresRobotsBehindAndFarAway) {
  const PlaneSurface surface(4.0, 4.0);
  const std::vector<NearbyRobot> others{{Uv(1.9, 2.0), true}, {Uv(2.5, 2.0), true}};
  const RightOfWayOutcome outcome =
      ApplyRightOfWay(surface, Uv(2.0, 2.0), Uv(0.05, 0.0), others, 0, RightOfWayParams{});
  EXPECT_FALSE(outcome.acted);
  EXPECT_EQ(outcome.velocity_S, Uv(0.05, 0.0));
}

TEST(SweeperTest, SharesSplitTheSwarmAndEveryRobotSweepsItsOwn) {
  const PlaneSurface surface(4.0, 4.0);
  const CoverageMap replica(surface, CoverageMapParams{});
  std::map<RobotId, PeerState> peers;
  PeerState other;
  other.robot_id = RobotId(2);
  other.uv_S = Uv(3.8, 2.0);
  peers[RobotId(2)] = other;
  Sweeper sweeper(RobotId(1), surface, SweepParams{});
  const std::optional<Uv> aim = sweeper.Aim(Uv(0.2, 0.3), peers, replica);
  ASSERT_TRUE(aim.has_value());
  // Robot 1 is at the low-u end: it gets the first half of the snake and starts at the end of
  // it that is nearer (the snake starts at (0.12, 0.15)).
  EXPECT_EQ(sweeper.share().first, 0u);
  EXPECT_LT(sweeper.share().second, sweeper.plan().points().size());
  EXPECT_LT((*aim - Uv(0.12, 0.15)).norm(), 1e-9);
  EXPECT_FALSE(sweeper.exhausted());
}

TEST(SweeperTest, IsExhaustedWhenEveryLanePointIsCovered) {
  const PlaneSurface surface(2.0, 2.0);
  CoverageMap replica(surface, CoverageMapParams{});
  for (std::size_t i = 0; i < replica.cell_count(); ++i) replica.Raise(i, 1.0);
  Sweeper sweeper(RobotId(1), surface, SweepParams{});
  EXPECT_FALSE(sweeper.Aim(Uv(1.0, 1.0), {}, replica).has_value());
  EXPECT_TRUE(sweeper.exhausted());
}

}  // namespace
}  // namespace swarmtwin
