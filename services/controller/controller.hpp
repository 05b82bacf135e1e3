#pragma once
/// The inspection algorithm of the paper (Algorithm 1) for one robot: Lévy random walk (RW),
/// cue detection, multi-modal PSO in two-robot niches, source confirmation and declaration,
/// directed walk (DW) to the least covered area, collision avoidance (CA) by potential fields,
/// termination at the coverage threshold, operator pause/resume/abort.
///
/// The controller owns the source search (cue, PSO, niche, confirmation) and composes two parts
/// chosen once at construction: a walk behaviour per Strategy for the walking states and
/// collision avoidance (services/controller/walk_behaviour.hpp: PaperWalk, SweepWalk), and a
/// declaration policy that judges readings against the declared sources and decides whether and
/// where to declare (services/controller/declaration_policy.hpp). Neither knows the other's
/// parameters.
///
/// The controller sees only what a real robot has: its own pose and reading, the messages of the
/// swarm (SwarmInbox) and its coverage replica. It is stepped once per gait cycle and returns the
/// step to execute and the messages to publish. Thread-compatible, not thread-safe.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "services/common/control_state.hpp"
#include "services/common/id.hpp"
#include "services/controller/cue.hpp"
#include "services/controller/declaration_policy.hpp"
#include "services/controller/directed_walk.hpp"
#include "services/controller/levy_walk.hpp"
#include "services/controller/motion.hpp"
#include "services/controller/path_planner.hpp"
#include "services/controller/peak_bracket.hpp"
#include "services/controller/potential_field.hpp"
#include "services/controller/pso.hpp"
#include "services/controller/strategy.hpp"
#include "services/controller/sweep.hpp"
#include "services/controller/walk_behaviour.hpp"
#include "services/coverage/coverage_map.hpp"
#include "services/geometry/surface.hpp"
#include "services/messages/swarm_messages.hpp"

namespace swarmtwin {

/// Niche formation. Replies arrive one step after a request (lockstep), so a request that has no
/// reply after recruit_retry_steps is dropped and the next nearest free neighbour is asked.
struct NicheParams {
  int recruit_retry_steps{3};
  int approach_timeout_steps{150};        ///< 7.5 min: crossing the 4 m patch takes ~80 steps
  double approach_arrival_radius_m{0.1};  ///< two steps from the target: start PSO anyway
  /// 15 min without confirmation: abandon the niche. Under Strategy::kSweep the robot then starts
  /// no climb within sweep.declared_exclusion_m of that niche's best again, and ends one whose
  /// best comes there: a peak that no niche can confirm (beside an obstacle, or pushed off by a
  /// declared neighbour's model) would otherwise be climbed again and again until the mission's
  /// time limit.
  int max_pso_steps{300};
};

/// Source confirmation rule (checked by the niche initiator each step): the source is declared
/// when (a) the niche's best reading (own and partner's readings since the niche formed) is
/// bracketed — clearly lower readings lie on every side of it (see PeakBracket) — and (b)
/// both members' own best readings lie within radius_m of each other (two robots converged on
/// the same peak independently). The declared position is the niche's best reading's position, the
/// peak its amplitude. radius_m = 0.25: both robots on the flat top of one peak (sensor noise
/// hides ±0.1 m around it), far less than the distance between sources.
struct ConfirmationParams {
  double radius_m{0.25};
  PeakBracketParams bracket;
};

/// Every parameter of the algorithm; defaults are the paper's values where it gives them.
struct ControllerParams {
  MotionLimits motion;
  LevyWalkParams levy;
  CueParams cue;
  PsoParams pso;
  NicheParams niche;
  ConfirmationParams confirmation;
  /// Cues within this distance of a declared source, or of a robot already in a niche, are
  /// ignored (that peak is known or being localised) — unless the reading is clearly (3 noise
  /// sigmas) above the declared peak: then the declaration was a weaker neighbour peak (a shell's
  /// side lobe, services/world) and the cue is followed. It is also the niche's radius: a recruit's
  /// readings farther than this from the initiator's pbest belong to another peak and are not used
  /// (a recruit uses all of its initiator's readings),
  /// and of two niches within this distance of each other the one whose lowest member id is
  /// higher dissolves (two niches formed on one peak in the same step). 1.0 m: about the cue
  /// region's half-length along the cylinder at k_sigma = 20, and less than half the distance
  /// between the paper's sources (≥ 2.2 m).
  double exclusion_radius_m{1.0};
  DirectedWalkParams directed_walk;
  PathPlannerParams planner;  ///< for directed walks and niche approaches
  CollisionAvoidanceParams collision;
  double coverage_threshold{0.8};  ///< stop (kDone) when the replica's covered fraction reaches it
  bool wait_for_start{false};      ///< start in kPaused until a kStart command
  /// The walking behaviour: the paper's (default) or the sweep (services/controller/sweep.hpp).
  /// Under the sweep, sweeping a share and walking to it is reported as kDirectedWalk, and CA is
  /// the potential field against walls and obstacles plus right of way between robots.
  Strategy strategy{Strategy::kPaper};
  SweepParams sweep;  ///< used by Strategy::kSweep only
  /// Checks every row of the parameter table (parameters.hpp), the motion limits and the
  /// coverage threshold. @throws swarmtwin::Error (kInvalidArgument) "controller.<key>: expected
  /// a number in <range>, got <value>" for the first value out of its range.
  void Validate() const;
};

/// What the robot knows about itself at the start of a step.
struct RobotObservation {
  double time_s{0.0};
  Uv uv_S{0.0, 0.0};
  double heading_rad{0.0};
  double amplitude_mps2{0.0};  ///< its sensor's reading at uv_S
};

struct ControllerOutput {
  MotionCommand command;  ///< the gait step to execute now
  SwarmOutbox outbox;     ///< what to publish this step
};

class Controller {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) if params.Validate() throws.
  Controller(RobotId id, const Surface& surface, ControllerParams params, std::uint64_t seed);

  /// One gait cycle. replica must be built for the same surface; the caller observes every
  /// published sample (own and peers') into it. time_s must not decrease.
  /// @throws swarmtwin::Error (kInvalidArgument) for a non-finite observation or decreasing time.
  ControllerOutput Step(const RobotObservation& observation, const SwarmInbox& inbox,
                        const CoverageMap& replica);

  RobotId id() const { return id_; }
  /// The state of the last step as published (kCollisionAvoidance while CA overrides).
  ControlState state() const { return reported_; }
  /// The behaviour underneath CA (RW, PSO, DW, niche approach, paused, done).
  ControlState mode() const { return mode_; }
  std::optional<RobotId> niche_partner() const { return partner_; }
  bool is_niche_initiator() const { return initiator_; }
  const BestReading& pbest() const { return pbest_; }
  /// The niche's confirmation evidence (meaningful while initiating a niche).
  const PeakBracket& niche_bracket() const { return niche_bracket_; }
  const std::vector<SourceDeclaration>& known_sources() const { return known_sources_; }
  const SecondsPerState& seconds_in_state() const { return seconds_; }
  const ControllerParams& params() const { return params_; }

 private:
  void AccountTime(double time_s);
  void HandleCommands(const std::vector<MissionCommand>& commands, ControllerOutput& out);
  void HandlePeerStates(const std::vector<PeerState>& states);
  void HandleDeclarations(const std::vector<SourceDeclaration>& declarations,
                          const CoverageMap& replica, ControllerOutput& out);
  void HandleSamples(const std::vector<Sample>& samples);
  void HandleNicheMessages(const std::vector<NicheMessage>& messages, ControllerOutput& out);
  /// Accepts the nearest request if free, declines the others.
  void AnswerNicheRequests(const std::vector<const NicheMessage*>& requests, ControllerOutput& out);
  void UpdateMode(const RobotObservation& observation, const CoverageMap& replica,
                  ControllerOutput& out);
  /// UpdateMode in a walking state, in a niche approach, and in PSO; amplitude as Effective.
  void WalkStep(double amplitude, const CoverageMap& replica, ControllerOutput& out);
  void ApproachStep(double amplitude, ControllerOutput& out);
  void ClimbStep(double amplitude, const CoverageMap& replica, ControllerOutput& out);
  Uv ModeVelocity(bool ca_active);
  /// What the walk says once the replica's coverage reaches the threshold.
  void ReachedCoverageThreshold(ControllerOutput& out);
  /// The step's behaviour, motion command and sample; returns whether CA acted.
  bool Move(const RobotObservation& observation, const CoverageMap& replica, ControllerOutput& out);

  bool IsActive() const;
  /// In a niche, climbing, or approaching a niche.
  bool Localising() const;
  bool IsFree() const;
  bool CueDetected(double amplitude_mps2) const;
  /// Within exclusion_radius_m of a declared source whose peak is not clearly (3 noise sigmas)
  /// below amplitude_mps2.
  bool NearDeclaredSource(const Uv& uv_S, double amplitude_mps2) const;
  bool NearActiveNiche(const Uv& uv_S) const;
  /// Within NicheRules::declared_exclusion_m of the best of a niche it abandoned after
  /// niche.max_pso_steps (NicheRules::avoids_abandoned_peaks).
  bool NearAbandonedPeak(const Uv& uv_S) const;
  /// The niche's bracket and both bests agree, and the declaration policy needs a source there.
  bool ConfirmationHolds();
  NichePeak CurrentPeak() const;
  /// A reading of the niche (own or partner's, as the policy's Effective) for the confirmation.
  void AddNicheReading(const BestReading& reading);
  bool YieldsToOtherNiche() const;

  /// The walk's Wander and Redirect.
  void EnterRandomWalk();
  void EnterDirectedWalk(const CoverageMap& replica);
  /// The centroid of the niche's readings near its best (NicheRules::peak_band_sigmas).
  Uv PeakCentroid() const;
  /// A recruit walks to target_uv_S by the planner (its niche's cue, or the niche's best).
  void EnterNicheApproach(const Uv& target_uv_S);
  void EnterPso(const BestReading& start, bool initiator, ControllerOutput& out);
  void Recruit(ControllerOutput& out);
  void Declare(const CoverageMap& replica, ControllerOutput& out);
  void LeaveNiche(ControllerOutput& out);
  void ClearNiche();
  void SendNiche(NicheMessageKind kind, RobotId to, std::uint64_t niche_id, const Uv& target_uv_S,
                 ControllerOutput& out);
  static void TrackBest(BestReading& best, const Uv& uv_S, double amplitude_mps2);
  void AddKnownSource(const SourceDeclaration& declaration);
  /// Publishes what the declaration policy refines once the walk is done.
  void RefineDeclarations(ControllerOutput& out);

  RobotId id_;
  const Surface& surface_;
  ControllerParams params_;
  std::mt19937_64 rng_;

  ControlState mode_{ControlState::kRandomWalk};
  ControlState reported_{ControlState::kRandomWalk};
  ControlState mode_before_pause_{ControlState::kRandomWalk};
  bool started_{true};
  SecondsPerState seconds_{};
  std::optional<double> last_time_s_;
  ControlState last_mode_{ControlState::kRandomWalk};
  bool last_ca_{false};
  std::optional<Uv> last_uv_S_;

  // What the robot is doing this step.
  Uv uv_S_{0.0, 0.0};
  double heading_rad_{0.0};
  double time_s_{0.0};

  std::uint64_t state_seq_{0};
  std::uint64_t sample_seq_{0};
  std::uint64_t declaration_seq_{0};
  std::uint64_t niche_seq_{0};
  std::uint64_t niche_counter_{0};

  std::map<RobotId, PeerState> peers_;
  std::vector<SourceDeclaration> known_sources_;
  std::set<std::pair<RobotId, std::uint64_t>> seen_declarations_;
  // The walk is done (not aborted), and the declaration policy's refinement is due.
  bool walk_finished_{false};
  bool refine_due_{false};
  // Judges readings against the declared sources and decides where to declare.
  std::unique_ptr<DeclarationPolicy> policy_;

  // The niche approach's goal, shared with the walk's directed walks (as is the planner).
  GoalWalk goal_walk_;
  // How the robot walks between localisations (constructed after goal_walk_ and rng_, which it
  // holds by reference).
  std::unique_ptr<WalkBehaviour> walk_;

  // PSO and niche.
  BestReading pbest_;
  int pso_steps_{0};
  std::optional<RobotId> partner_;
  std::optional<BestReading> partner_best_;
  bool partner_arrived_{false};  // the initiator's recruit has come to the niche's best (HandleSamples)
  PeakBracket niche_bracket_;
  std::uint64_t niche_id_{0};
  bool initiator_{false};
  std::optional<RobotId> pending_recruit_;
  int recruit_wait_steps_{0};
  std::set<RobotId> declined_;

  // NicheRules::peak_band_sigmas, avoids_abandoned_peaks, and the revisits' joint fit.
  std::vector<BestReading> niche_readings_;  // the niche's readings, for PeakCentroid
  bool revisit_niche_{false};  // the niche it initiates began on a revisit
  std::vector<Uv> abandoned_S_;  // the bests of the niches it abandoned (NearAbandonedPeak)
};

}  // namespace swarmtwin
