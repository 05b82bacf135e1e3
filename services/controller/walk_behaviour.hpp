#pragma once
/// How a robot walks between source localisations: the walk behaviour that the controller
/// (services/controller/controller.hpp) composes with its declaration policy. One implementation
/// per Strategy (services/controller/strategy.hpp), chosen once at construction:
/// - PaperWalk (services/controller/paper_walk.hpp): Lévy random walk, directed walk to the least
///   covered area, potential-field avoidance of walls, obstacles and robots.
/// - SweepWalk (services/controller/sweep_walk.hpp): lanes of a shared boustrophedon plan, a cue
///   followed along its lane, right of way between robots, revisits of unexplained cues; the
///   paper's walk once no lane point is left.
/// The walk owns the walking states (kRandomWalk, kDirectedWalk); the controller owns the source
/// search (PSO, niche, confirmation) and asks the walk's NicheRules where a strategy changes it.
///
/// Positions are surface (u, v) metres; velocities are steps in metres per gait cycle. A walk
/// draws its random numbers from the controller's generator, in the order the controller calls
/// it. Thread-compatible, not thread-safe.

#include <functional>
#include <map>
#include <optional>
#include <random>
#include <vector>

#include "services/common/control_state.hpp"
#include "services/common/id.hpp"
#include "services/controller/declaration_policy.hpp"
#include "services/controller/motion.hpp"
#include "services/controller/path_planner.hpp"
#include "services/coverage/coverage_map.hpp"
#include "services/geometry/surface.hpp"
#include "services/messages/swarm_messages.hpp"

namespace swarmtwin {

/// A best reading.
struct BestReading {
  Uv uv_S{0.0, 0.0};
  double amplitude_mps2{0.0};
};

/// Where a strategy changes the paper's source localisation (cue, PSO, niche, declaration).
struct NicheRules {
  /// Cues within this of a declared source or an active niche are ignored; also the niche's
  /// radius (ControllerParams::exclusion_radius_m).
  double exclusion_radius_m{1.0};
  /// Replaces exclusion_radius_m for declared sources (cues and PSO near them).
  double declared_exclusion_m{1.0};
  /// A recruit rejoins its niche: the initiator takes the recruit's readings only from where it
  /// comes within this distance of the niche's best, a recruit starts its climb within it of its
  /// target (rather than within exclusion_radius_m), and a recruit still farther than this
  /// from the niche's best a minute into its climb walks there by the planner. nullopt: the
  /// paper's niche, whose recruit's readings all count.
  std::optional<double> rejoin_distance_m;
  /// A niche abandoned after NicheParams::max_pso_steps keeps new climbs off its best (within
  /// declared_exclusion_m).
  bool avoids_abandoned_peaks{false};
  /// The initiator of a niche recruits after this many PSO steps (0: at once, as the paper).
  int recruit_delay_steps{0};
  /// The declared position is the centroid of the niche's readings within this many noise σ of
  /// its best reading; nullopt: the best reading itself (the paper's).
  std::optional<double> peak_band_sigmas;
};

/// A goal walked to by the planner within a budget of gait steps. The controller's niche approach
/// and the walk's directed walks share one, as they share the planner: each sets it on entry.
struct GoalWalk {
  GoalWalk(const Surface& surface, const PathPlannerParams& params) : planner(surface, params) {}
  void SetGoal(const Uv& goal_S) {
    goal_uv_S = goal_S;
    planner.SetGoal(goal_uv_S);
  }
  /// The step from uv_S towards the goal (at most step_m); spends one step of the budget.
  Uv Step(const Surface& surface, const Uv& uv_S, double step_m) {
    --steps_left;
    const Uv aim_S = planner.NextWaypoint(uv_S).value_or(goal_uv_S);
    return LimitLength(surface.Displacement(uv_S, aim_S), step_m);
  }

  WavefrontPlanner planner;
  Uv goal_uv_S{0.0, 0.0};
  int steps_left{0};
};

/// The collision-avoidance history a random walk reacts to.
struct AvoidanceHistory {
  bool ca_active{false};          ///< CA acts this step
  bool last_ca{false};            ///< CA acted in the last step
  std::optional<Uv> last_uv_S;    ///< where the robot was in the last step
};

/// The step of a robot after right of way, and whether it was changed (reported as CA).
struct GiveWayOutcome {
  Uv velocity_S{0.0, 0.0};
  bool acted{false};
};

class WalkBehaviour {
 public:
  /// What a walk says once the coverage threshold is reached.
  enum class AtThreshold {
    kStop,       ///< stop now, whatever the robot is doing
    kKeepGoing,  ///< carry on (the walk, or a localisation in progress)
    kRevisit,    ///< walking (kDirectedWalk) to a cue left to revisit
    kFinished,   ///< the walk is done: stop, and refine the declarations
  };
  /// A walking step's outcome: the walking state, and where to start a climb if there is a cue.
  struct Decision {
    ControlState mode{ControlState::kRandomWalk};
    std::optional<BestReading> climb_from;
  };
  /// Whether a reading (position, amplitude as the declaration policy's Effective) may not start
  /// a climb: near a declared source, an active niche or an abandoned peak.
  using Excluded = std::function<bool(const Uv&, double)>;

  virtual ~WalkBehaviour() = default;

  virtual const NicheRules& rules() const = 0;
  /// The walking state a started robot begins in.
  virtual ControlState Start() = 0;
  /// Walks on without a goal: at the start, or after a niche was released or given up.
  virtual ControlState Wander() = 0;
  /// Walks to where it is most useful, from uv_S: after a declaration or a niche's end.
  virtual ControlState Redirect(const Uv& uv_S, const CoverageMap& replica) = 0;
  /// One step in a walking state `mode`, at uv_S, with the reading `amplitude_mps2` (as Effective),
  /// `cue` whether it is a cue (the controller's CueDetected).
  virtual Decision Walk(ControlState mode, const Uv& uv_S, double amplitude_mps2, bool cue,
                        const Excluded& excluded, const std::map<RobotId, PeerState>& peers,
                        const CoverageMap& replica) = 0;
  /// The step of a walking state `mode` (before collision avoidance).
  virtual Uv Velocity(ControlState mode, const Uv& uv_S, double heading_rad, const AvoidanceHistory& history) = 0;
  /// The robot leaves its walk to climb (PSO). Returns whether the walk was a revisit.
  virtual bool BeginClimb() = 0;
  /// The robot leaves its walk to join a niche.
  virtual void BeginApproach() = 0;

  /// The peers whose potential field repels the robot.
  virtual std::vector<Uv> PeersToRepel(const std::map<RobotId, PeerState>& peers) const = 0;
  /// The step after right of way between robots (before the walls' and obstacles' repulsion);
  /// `localising` whether this robot is in a niche or climbing.
  virtual GiveWayOutcome GiveWay(RobotId id, const Uv& uv_S, const Uv& velocity_S, bool localising,
                                 const std::map<RobotId, PeerState>& peers) = 0;
  /// The PSO's exploration step of length step_m, for a robot heading heading_rad.
  virtual Uv ExplorationStep(double heading_rad, double step_m, std::mt19937_64& rng) const = 0;

  /// The coverage threshold is reached; `localising` whether the robot is in a niche or climbing.
  /// A walk may revisit the cues that `policy` leaves unexplained (above threshold_mps2), those
  /// not `excluded`.
  virtual AtThreshold AtCoverageThreshold(bool localising, const Uv& uv_S, DeclarationPolicy& policy,
                                          double threshold_mps2, const Excluded& excluded) = 0;
};

}  // namespace swarmtwin
