#pragma once
/// The sweep's walk (Strategy::kSweep): each robot sweeps its share of a boustrophedon plan
/// (Sweeper, services/controller/sweep.hpp), reported as kDirectedWalk; a cue picked up on a lane
/// is followed along the lane while the reading rises, and the climb starts from the lane's best
/// reading. Between robots, right of way replaces the potential field (the walls' and obstacles'
/// repulsion stays). Once no lane point is left the robot walks as the paper's (PaperWalk), and
/// once the coverage threshold is reached it revisits the cues the declaration policy leaves
/// unexplained before it stops. Positions in surface (u, v) metres. Thread-compatible, not
/// thread-safe.

#include <random>
#include <vector>

#include "services/controller/paper_walk.hpp"
#include "services/controller/sweep.hpp"

namespace swarmtwin {

/// The sweep's NicheRules: ControllerParams's under the sweep (`exclusion_radius_m` replaced by
/// sweep.exclusion_radius_m, and the rest from SweepParams).
NicheRules SweepNicheRules(const SweepParams& sweep);

class SweepWalk final : public WalkBehaviour {
 public:
  /// surface, goal and rng must outlive the walk (goal: see PaperWalk). noise_sigma_mps2 is the robot's sensor
  /// noise (CueParams). sweep as
  /// ControllerParams::Validate allows.
  SweepWalk(RobotId id, const Surface& surface, const SweepParams& sweep, double noise_sigma_mps2,
            const PaperWalkParams& paper, GoalWalk& goal, std::mt19937_64& rng);

  const NicheRules& rules() const override { return rules_; }
  ControlState Start() override;
  ControlState Wander() override;
  ControlState Redirect(const Uv& uv_S, const CoverageMap& replica) override;
  Decision Walk(ControlState mode, const Uv& uv_S, double amplitude_mps2, bool cue, const Excluded& excluded,
                const std::map<RobotId, PeerState>& peers, const CoverageMap& replica) override;
  Uv Velocity(ControlState mode, const Uv& uv_S, double heading_rad, const AvoidanceHistory& history) override;
  bool BeginClimb() override;
  void BeginApproach() override { revisiting_ = false; }
  std::vector<Uv> PeersToRepel(const std::map<RobotId, PeerState>&) const override { return {}; }
  GiveWayOutcome GiveWay(RobotId id, const Uv& uv_S, const Uv& velocity_S, bool localising,
                         const std::map<RobotId, PeerState>& peers) override;
  Uv ExplorationStep(double heading_rad, double step_m, std::mt19937_64& rng) const override;
  AtThreshold AtCoverageThreshold(bool localising, const Uv& uv_S, DeclarationPolicy& policy,
                                  double threshold_mps2, const Excluded& excluded) override;

  const Sweeper& sweeper() const { return sweeper_; }

 private:
  /// Back to sweeping, unless the sweep is exhausted. Returns whether it did.
  bool EnterSweep();
  /// revisit: walks to the nearest unexcluded unexplained cue not yet revisited. Returns whether
  /// there was one.
  bool StartRevisit(const Uv& uv_S, DeclarationPolicy& policy, double threshold_mps2, const Excluded& excluded);

  SweepParams params_;
  double noise_sigma_mps2_;
  NicheRules rules_;
  Sweeper sweeper_;
  PaperWalk paper_;  // once the sweep is exhausted, and for revisits
  const Surface& surface_;
  double max_step_m_;
  double max_turn_rad_;
  bool sweeping_{false};
  std::optional<Uv> sweep_aim_S_;
  int waited_steps_{0};
  std::optional<BestReading> cue_track_;  // the lane's best reading while following a cue
  int cue_track_steps_{0};
  // revisit: walking to an unexplained cue, and the cues walked to so far.
  bool revisiting_{false};
  std::vector<Uv> revisited_S_;
};

}  // namespace swarmtwin
