// The paper's walk on small inputs: a patch, a replica, the robot's pose and its peers.
#include "services/controller/paper_walk.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swarmtwin {
namespace {

class PaperWalkTest : public ::testing::Test {
 protected:
  PaperWalk MakeWalk() { return PaperWalk(surface_, params_, NicheRules{}, goal_, rng_); }

  PlaneSurface surface_{4.0, 4.0};
  CoverageMap replica_{surface_, CoverageMapParams{}};
  PaperWalkParams params_;
  GoalWalk goal_{surface_, PathPlannerParams{}};
  std::mt19937_64 rng_{7};
  const AvoidanceHistory no_ca_{};
  const WalkBehaviour::Excluded nothing_excluded_ = [](const Uv&, double) { return false; };
};

double HeadingOf(const Uv& v) { return std::atan2(v.y(), v.x()); }

TEST_F(PaperWalkTest, RandomWalkStepsAGaitStepAlongOneHeadingUntilCollisionAvoidanceEnds) {
  PaperWalk walk = MakeWalk();
  ASSERT_EQ(walk.Wander(), ControlState::kRandomWalk);
  const Uv first = walk.Velocity(ControlState::kRandomWalk, Uv(2.0, 2.0), 0.0, no_ca_);
  EXPECT_NEAR(first.norm(), params_.motion.max_step_m, 1e-12);
  const Uv second = walk.Velocity(ControlState::kRandomWalk, Uv(2.0, 2.0), 0.0, no_ca_);
  EXPECT_EQ(second, first) << "the segment's budget is not used up";
  // A CA episode has just ended: the old heading led into what CA avoided.
  const Uv after_ca = walk.Velocity(ControlState::kRandomWalk, Uv(2.0, 2.0), 0.0,
                                    AvoidanceHistory{false, true, Uv(2.0, 2.0)});
  EXPECT_NE(HeadingOf(after_ca), HeadingOf(first));
}

TEST_F(PaperWalkTest, DrawsANewHeadingWhenCollisionAvoidanceCancelledTheLastStep) {
  PaperWalk walk = MakeWalk();
  walk.Wander();
  const Uv first = walk.Velocity(ControlState::kRandomWalk, Uv(2.0, 2.0), 0.0, no_ca_);
  // CA acts now and acted before, and the robot did not move: a corner balances the heading.
  const Uv moved = walk.Velocity(ControlState::kRandomWalk, Uv(2.0, 2.0), 0.0,
                                 AvoidanceHistory{true, true, Uv(1.9, 2.0)});
  EXPECT_EQ(moved, first);
  const Uv stuck = walk.Velocity(ControlState::kRandomWalk, Uv(2.0, 2.0), 0.0,
                                 AvoidanceHistory{true, true, Uv(2.0, 2.0)});
  EXPECT_NE(HeadingOf(stuck), HeadingOf(first));
}

TEST_F(PaperWalkTest, RedirectWalksByThePlannerToTheLeastCoveredAreaThenWandersOnArrival) {
  // The left half covered: the goal lies in the right half.
  for (double u = 0.05; u < 2.0; u += 0.05) {
    for (double v = 0.05; v < 4.0; v += 0.05) replica_.Observe(Uv(u, v));
  }
  PaperWalk walk = MakeWalk();
  ASSERT_EQ(walk.Redirect(Uv(1.0, 2.0), replica_), ControlState::kDirectedWalk);
  const Uv goal = goal_.goal_uv_S;
  EXPECT_GT(goal.x(), 2.0);
  EXPECT_GT(goal_.steps_left, 0);
  const Uv step = walk.Velocity(ControlState::kDirectedWalk, Uv(1.0, 2.0), 0.0, no_ca_);
  EXPECT_NEAR(step.norm(), params_.motion.max_step_m, 1e-9);
  EXPECT_GT(step.x(), 0.0) << "towards the goal";
  const WalkBehaviour::Decision on_the_way =
      walk.Walk(ControlState::kDirectedWalk, Uv(1.5, 2.0), 0.0, false, nothing_excluded_, {}, replica_);
  EXPECT_EQ(on_the_way.mode, ControlState::kDirectedWalk);
  const WalkBehaviour::Decision arrived =
      walk.Walk(ControlState::kDirectedWalk, goal, 0.0, false, nothing_excluded_, {}, replica_);
  EXPECT_EQ(arrived.mode, ControlState::kRandomWalk);
  EXPECT_FALSE(arrived.climb_from.has_value());
}

TEST_F(PaperWalkTest, ACueStartsAClimbWhereTheRobotIs) {
  PaperWalk walk = MakeWalk();
  const WalkBehaviour::Decision decision =
      walk.Walk(ControlState::kRandomWalk, Uv(1.2, 3.4), 3e-4, true, nothing_excluded_, {}, replica_);
  ASSERT_TRUE(decision.climb_from.has_value());
  EXPECT_EQ(decision.climb_from->uv_S, Uv(1.2, 3.4));
  EXPECT_EQ(decision.climb_from->amplitude_mps2, 3e-4);
}

TEST_F(PaperWalkTest, AvoidsEveryPeerByItsPotentialFieldAndGivesNoRightOfWay) {
  PaperWalk walk = MakeWalk();
  std::map<RobotId, PeerState> peers;
  peers[RobotId(2)].uv_S = Uv(1.0, 1.0);
  peers[RobotId(3)].uv_S = Uv(3.0, 1.0);
  EXPECT_EQ(walk.PeersToRepel(peers), (std::vector<Uv>{Uv(1.0, 1.0), Uv(3.0, 1.0)}));
  const GiveWayOutcome way = walk.GiveWay(RobotId(1), Uv(1.0, 0.95), Uv(0.0, 0.05), false, peers);
  EXPECT_EQ(way.velocity_S, Uv(0.0, 0.05));
  EXPECT_FALSE(way.acted);
}

TEST_F(PaperWalkTest, ExploresInAnyDirection) {
  PaperWalk walk = MakeWalk();
  std::mt19937_64 rng(3);
  int behind = 0;
  for (int i = 0; i < 200; ++i) {
    const Uv step = walk.ExplorationStep(0.0, 0.02, rng);
    EXPECT_NEAR(step.norm(), 0.02, 1e-12);
    behind += std::abs(HeadingOf(step)) > params_.motion.max_turn_rad;
  }
  EXPECT_GT(behind, 50) << "directions beyond the steering limit are drawn too";
}

TEST_F(PaperWalkTest, StopsAtTheCoverageThresholdWhateverTheRobotIsDoing) {
  PaperWalk walk = MakeWalk();
  RawReadingsPolicy policy;
  EXPECT_EQ(walk.AtCoverageThreshold(true, Uv(1.0, 1.0), policy, 1e-4, nothing_excluded_),
            WalkBehaviour::AtThreshold::kStop);
}

}  // namespace
}  // namespace swarmtwin
