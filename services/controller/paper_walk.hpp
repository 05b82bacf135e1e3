#pragma once
/// The paper's walk (Strategy::kPaper): a Lévy random walk (RW), and after a declaration a
/// directed walk (DW) by the planner to the least covered area (roulette over sliding windows);
/// collision avoidance by potential fields against walls, obstacles and other robots. The robot
/// stops at the coverage threshold. Also the sweep's walk once its plan is exhausted
/// (services/controller/sweep_walk.hpp). Positions in surface (u, v) metres.
/// Thread-compatible, not thread-safe.

#include <random>

#include "services/controller/directed_walk.hpp"
#include "services/controller/levy_walk.hpp"
#include "services/controller/motion.hpp"
#include "services/controller/path_planner.hpp"
#include "services/controller/walk_behaviour.hpp"

namespace swarmtwin {

struct PaperWalkParams {
  MotionLimits motion;
  LevyWalkParams levy;
  DirectedWalkParams directed_walk;
};

class PaperWalk final : public WalkBehaviour {
 public:
  /// surface, goal and rng must outlive the walk; goal is shared with the controller's niche
  /// approach. Params are validated by the controller.
  PaperWalk(const Surface& surface, const PaperWalkParams& params, const NicheRules& rules, GoalWalk& goal,
            std::mt19937_64& rng);

  const NicheRules& rules() const override { return rules_; }
  ControlState Start() override { return ControlState::kRandomWalk; }
  ControlState Wander() override;
  ControlState Redirect(const Uv& uv_S, const CoverageMap& replica) override;
  Decision Walk(ControlState mode, const Uv& uv_S, double amplitude_mps2, bool cue, const Excluded& excluded,
                const std::map<RobotId, PeerState>& peers, const CoverageMap& replica) override;
  Uv Velocity(ControlState mode, const Uv& uv_S, double heading_rad, const AvoidanceHistory& history) override;
  bool BeginClimb() override { return false; }
  void BeginApproach() override {}
  std::vector<Uv> PeersToRepel(const std::map<RobotId, PeerState>& peers) const override;
  GiveWayOutcome GiveWay(RobotId, const Uv&, const Uv& velocity_S, bool,
                         const std::map<RobotId, PeerState>&) override {
    return GiveWayOutcome{velocity_S, false};
  }
  Uv ExplorationStep(double heading_rad, double step_m, std::mt19937_64& rng) const override;
  AtThreshold AtCoverageThreshold(bool, const Uv&, DeclarationPolicy&, double, const Excluded&) override {
    return AtThreshold::kStop;
  }

  /// A directed walk to goal_uv_S by the planner, from uv_S (kDirectedWalk).
  ControlState WalkTo(const Uv& uv_S, const Uv& goal_uv_S);
  /// Whether the current directed walk is over at uv_S: arrived, or out of steps.
  bool DirectedWalkOver(const Uv& uv_S) const;

 private:
  void StartWalkSegment(double heading_rad);

  const Surface& surface_;
  PaperWalkParams params_;
  NicheRules rules_;
  GoalWalk& goal_;  // DW
  std::mt19937_64& rng_;
  // RW: the current walk as a heading and a budget of gait steps.
  double walk_heading_rad_{0.0};
  int walk_steps_left_{0};
};

}  // namespace swarmtwin
