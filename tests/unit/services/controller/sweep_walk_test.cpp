// The sweep's walk on small inputs: a patch, a replica, the robot's readings along its lane, its
// peers and the cues a declaration policy leaves unexplained.
#include "services/controller/sweep_walk.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmtwin {
namespace {

constexpr double kNoise = 5e-6;
constexpr double kCue = 3e-4;

// A declaration policy that leaves the given cues unexplained.
class CuesPolicy final : public DeclarationPolicy {
 public:
  explicit CuesPolicy(std::vector<std::pair<Uv, double>> cues) : cues_(std::move(cues)) {}
  void Observe(const std::vector<Sample>&, const Sample&) override {}
  void AddSource(const SourceDeclaration&) override {}
  double Effective(const Uv&, double amplitude_mps2) const override { return amplitude_mps2; }
  double CueMargin(const Uv&) const override { return 0.0; }
  std::vector<std::pair<Uv, double>> UnexplainedCues(double) override { return cues_; }
  bool NeedsSource(const NichePeak&) override { return true; }
  Uv DeclaredPosition(const NichePeak&, const Uv& proposed_uv_S) const override { return proposed_uv_S; }
  std::vector<SourceDeclaration> Refine(RobotId, double, std::uint64_t&) override { return {}; }

 private:
  std::vector<std::pair<Uv, double>> cues_;
};

PeerState Peer(std::uint32_t id, const Uv& uv, ControlState state, std::optional<RobotId> partner = std::nullopt) {
  PeerState peer;
  peer.robot_id = RobotId(id);
  peer.uv_S = uv;
  peer.control_state = state;
  peer.niche_partner = partner;
  return peer;
}

class SweepWalkTest : public ::testing::Test {
 protected:
  SweepWalk MakeWalk(RobotId id = RobotId(1)) {
    return SweepWalk(id, surface_, sweep_, kNoise, PaperWalkParams{}, goal_, rng_);
  }
  void CoverEverything() {
    for (std::size_t i = 0; i < replica_.cell_count(); ++i) replica_.Raise(i, 1.0);
  }

  PlaneSurface surface_{4.0, 4.0};
  CoverageMap replica_{surface_, CoverageMapParams{}};
  SweepParams sweep_;
  GoalWalk goal_{surface_, PathPlannerParams{}};
  std::mt19937_64 rng_{7};
  const WalkBehaviour::Excluded nothing_excluded_ = [](const Uv&, double) { return false; };
};

TEST_F(SweepWalkTest, SweepsItsShareReportedAsDirectedWalk) {
  SweepWalk walk = MakeWalk();
  ASSERT_EQ(walk.Start(), ControlState::kDirectedWalk);
  const WalkBehaviour::Decision decision =
      walk.Walk(ControlState::kDirectedWalk, Uv(0.2, 0.3), 2e-5, false, nothing_excluded_, {}, replica_);
  EXPECT_EQ(decision.mode, ControlState::kDirectedWalk);
  EXPECT_FALSE(decision.climb_from.has_value());
  const Uv step = walk.Velocity(ControlState::kDirectedWalk, Uv(0.2, 0.3), 0.0, AvoidanceHistory{});
  EXPECT_GT(step.norm(), 0.0);
  EXPECT_LE(step.norm(), 0.05 + 1e-12);
}

TEST_F(SweepWalkTest, FollowsACueAlongItsLaneAndClimbsFromTheLanesBestOnceTheReadingFalls) {
  SweepWalk walk = MakeWalk();
  walk.Start();
  const auto step = [&](double v, double amplitude) {
    return walk.Walk(ControlState::kDirectedWalk, Uv(0.12, v), amplitude, true, nothing_excluded_, {}, replica_);
  };
  EXPECT_FALSE(step(0.55, kCue).climb_from.has_value()) << "rising: keep to the lane";
  EXPECT_FALSE(step(0.6, 2.0 * kCue).climb_from.has_value());
  EXPECT_FALSE(step(0.65, 2.0 * kCue - 2.0 * kNoise).climb_from.has_value()) << "within 3 σ: noise";
  const WalkBehaviour::Decision fallen = step(0.7, kCue);
  ASSERT_TRUE(fallen.climb_from.has_value());
  EXPECT_EQ(fallen.climb_from->uv_S, Uv(0.12, 0.6));
  EXPECT_EQ(fallen.climb_from->amplitude_mps2, 2.0 * kCue);
}

TEST_F(SweepWalkTest, StartsNoClimbFromAnExcludedLaneBestAndKeepsSweeping) {
  SweepWalk walk = MakeWalk();
  walk.Start();
  const WalkBehaviour::Excluded near_declared = [](const Uv& uv_S, double) { return uv_S.y() < 1.0; };
  walk.Walk(ControlState::kDirectedWalk, Uv(0.12, 0.6), 2.0 * kCue, true, near_declared, {}, replica_);
  const WalkBehaviour::Decision fallen =
      walk.Walk(ControlState::kDirectedWalk, Uv(0.12, 0.65), kCue, true, near_declared, {}, replica_);
  EXPECT_FALSE(fallen.climb_from.has_value());
  EXPECT_EQ(fallen.mode, ControlState::kDirectedWalk);
}

TEST_F(SweepWalkTest, GivesWayToALowerIdAheadAndToALocalisingRobot) {
  SweepWalk walk = MakeWalk(RobotId(2));
  const Uv down(0.0, -0.05);
  const std::map<RobotId, PeerState> lower_ahead{{RobotId(1), Peer(1, Uv(0.12, 0.92), ControlState::kDirectedWalk)}};
  const GiveWayOutcome waits = walk.GiveWay(RobotId(2), Uv(0.12, 0.97), down, false, lower_ahead);
  EXPECT_TRUE(waits.acted);
  EXPECT_EQ(waits.velocity_S, Uv::Zero());
  // Robot 3 ahead has no priority by its id, but it is climbing.
  SweepWalk other = MakeWalk(RobotId(2));
  const std::map<RobotId, PeerState> climbing_ahead{{RobotId(3), Peer(3, Uv(0.12, 0.92), ControlState::kPso)}};
  EXPECT_EQ(other.GiveWay(RobotId(2), Uv(0.12, 0.97), down, false, climbing_ahead).velocity_S, Uv::Zero());
  // Localising itself, it does not wait for a sweeping robot.
  SweepWalk localising = MakeWalk(RobotId(2));
  EXPECT_NE(localising.GiveWay(RobotId(2), Uv(0.12, 0.97), down, true, lower_ahead).velocity_S, Uv::Zero());
}

TEST_F(SweepWalkTest, RepelsNoPeerAndExploresWithinTheSteeringLimit) {
  SweepWalk walk = MakeWalk();
  const std::map<RobotId, PeerState> peers{{RobotId(2), Peer(2, Uv(1.0, 1.0), ControlState::kDirectedWalk)}};
  EXPECT_TRUE(walk.PeersToRepel(peers).empty());
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Uv step = walk.ExplorationStep(0.5, 0.02, rng);
    EXPECT_NEAR(step.norm(), 0.02, 1e-12);
    EXPECT_LE(std::abs(std::atan2(step.y(), step.x()) - 0.5), 0.8 + 1e-9);
  }
}

TEST_F(SweepWalkTest, AtTheThresholdFinishesItsPlanAndLocalisationFirst) {
  SweepWalk walk = MakeWalk();
  walk.Start();
  CuesPolicy policy({});
  EXPECT_EQ(walk.AtCoverageThreshold(false, Uv(1.0, 1.0), policy, 1e-4, nothing_excluded_),
            WalkBehaviour::AtThreshold::kKeepGoing)
      << "lanes are left";
  CoverEverything();
  walk.Walk(ControlState::kDirectedWalk, Uv(1.0, 1.0), 2e-5, false, nothing_excluded_, {}, replica_);
  ASSERT_TRUE(walk.sweeper().exhausted());
  EXPECT_EQ(walk.AtCoverageThreshold(true, Uv(1.0, 1.0), policy, 1e-4, nothing_excluded_),
            WalkBehaviour::AtThreshold::kKeepGoing)
      << "a localisation is in progress";
  EXPECT_EQ(walk.AtCoverageThreshold(false, Uv(1.0, 1.0), policy, 1e-4, nothing_excluded_),
            WalkBehaviour::AtThreshold::kFinished);
}

TEST_F(SweepWalkTest, RevisitsTheNearestUnexplainedCueNotExcludedOnceEach) {
  SweepWalk walk = MakeWalk();
  walk.Start();
  CoverEverything();
  walk.Walk(ControlState::kDirectedWalk, Uv(1.0, 1.0), 2e-5, false, nothing_excluded_, {}, replica_);
  ASSERT_TRUE(walk.sweeper().exhausted());
  // The nearest cue is excluded (say, near a declared source); the next is 1.5 m away.
  CuesPolicy policy({{Uv(1.2, 1.0), 2e-4}, {Uv(2.5, 1.0), 2e-4}, {Uv(3.5, 3.5), 2e-4}});
  const WalkBehaviour::Excluded excluded = [](const Uv& uv_S, double) { return uv_S.x() < 2.0; };
  ASSERT_EQ(walk.AtCoverageThreshold(false, Uv(1.0, 1.0), policy, 1e-4, excluded),
            WalkBehaviour::AtThreshold::kRevisit);
  EXPECT_EQ(goal_.goal_uv_S, Uv(2.5, 1.0));
  EXPECT_EQ(walk.AtCoverageThreshold(false, Uv(1.5, 1.0), policy, 1e-4, excluded),
            WalkBehaviour::AtThreshold::kKeepGoing)
      << "revisiting";
  // Arrived, it wanders (the sweep is exhausted: a random walk) and goes to the next cue.
  EXPECT_EQ(walk.Walk(ControlState::kDirectedWalk, Uv(2.5, 1.0), 2e-5, false, excluded, {}, replica_).mode,
            ControlState::kRandomWalk);
  ASSERT_EQ(walk.AtCoverageThreshold(false, Uv(2.5, 1.0), policy, 1e-4, excluded),
            WalkBehaviour::AtThreshold::kRevisit);
  EXPECT_EQ(goal_.goal_uv_S, Uv(3.5, 3.5));
  // A climb begun on the way is a revisit's.
  EXPECT_TRUE(walk.BeginClimb());
  EXPECT_FALSE(walk.BeginClimb());
  EXPECT_EQ(walk.AtCoverageThreshold(false, Uv(3.5, 3.5), policy, 1e-4, excluded),
            WalkBehaviour::AtThreshold::kFinished)
      << "every cue revisited";
}

TEST_F(SweepWalkTest, ChangesThePapersNicheByItsRules) {
  sweep_.exclusion_radius_m = 1.4;
  sweep_.declared_exclusion_m = 0.6;
  const NicheRules rules = MakeWalk().rules();
  EXPECT_EQ(rules.exclusion_radius_m, 1.4);
  EXPECT_EQ(rules.declared_exclusion_m, 0.6);
  EXPECT_EQ(rules.rejoin_distance_m, std::optional<double>(0.5));
  EXPECT_TRUE(rules.avoids_abandoned_peaks);
  EXPECT_EQ(rules.peak_band_sigmas, std::optional<double>(sweep_.peak_band_sigmas));
}

}  // namespace
}  // namespace swarmtwin
