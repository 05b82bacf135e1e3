#pragma once
/// The coverage-efficient strategy's walking behaviour (`controller.strategy: "sweep"`): every
/// robot builds the same SweepPlan, the swarm's robots are ranked by where their first reported
/// positions project onto the snake, and robot of rank r sweeps share r of the plan, from the end
/// nearer to it. Lane points that the coverage replica already holds as covered are skipped, so
/// ground swept by anyone (also during PSO) is not swept again. A robot whose share is done helps
/// the share with the most uncovered points left, sweeping the half of it farther from that
/// share's owner towards the middle. When no uncovered lane point is left, the sweep is exhausted
/// and the controller falls back to the paper's directed walk.
///
/// Right of way replaces the potential-field dance between robots: a robot whose step heads
/// towards a robot closer than distance_m waits if that robot has priority (it is localising a
/// source and this one is not, or both are alike and it has the lower id), at most
/// max_wait_steps steps, and otherwise slides past it (the step's component towards it removed;
/// head-on, to the right, or to the left where a wall or obstacle nearer than distance_m lies on
/// the right). The walls' and obstacles' repulsion is added after right of way.
///
/// Sees only what a robot has: the map (surface), its own position, its peers' states and the
/// coverage replica. Thread-compatible, not thread-safe.

#include <cstddef>
#include <map>
#include <optional>
#include <vector>

#include "services/common/id.hpp"
#include "services/controller/declared_field.hpp"
#include "services/controller/path_planner.hpp"
#include "services/messages/swarm_messages.hpp"
#include "services/controller/sweep_plan.hpp"
#include "services/coverage/coverage_map.hpp"
#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// Defaults and why:
/// - distance_m = 0.15: the paper's robot–robot CA threshold; less than the lane spacing, so
///   robots on neighbouring lanes pass without interfering.
/// - cone_rad = 1.2: a peer counts as "ahead" within ±69° of the step's direction.
/// - max_wait_steps = 3: a yielding robot slides past after 9 s of waiting (never still long).
struct RightOfWayParams {
  double distance_m{0.15};
  double cone_rad{1.2};
  int max_wait_steps{3};
};

/// Defaults and why:
/// - arrival_radius_m = 0.06: a lane point is reached when the robot is a step from it.
/// - direct_m = 0.3: targets closer than this are walked to straight (the next lane point, the
///   turn into the next lane); farther ones (after PSO, across an obstacle) via the planner.
/// - point_timeout_steps = 60: a lane point not reached in 3 min (a peer parked on it) is
///   skipped.
/// - cue_fall_sigmas, track_steps: see below.
struct SweepParams {
  SweepPlanParams plan;
  RightOfWayParams right_of_way;
  double arrival_radius_m{0.06};
  double direct_m{0.3};
  int point_timeout_steps{60};
  /// A sweeping robot that picks up a cue follows its lane while the reading rises and starts
  /// PSO from the lane's best reading once a reading falls cue_fall_sigmas noise σ below it
  /// (3: a 3 σ drop is no noise), or after track_steps steps (a lane is 4 m: 80 steps).
  double cue_fall_sigmas{3.0};
  int track_steps{40};
  /// Replaces ControllerParams::exclusion_radius_m under the sweep. 1.5 m: sweeping robots cross
  /// every cue region, and the paper field's reaches ~1.3 m along the cylinder from its source
  /// (k_sigma = 20); at 1.0 m, sweepers kept starting PSO on the flanks of declared sources.
  /// Two sources closer than this are found as one.
  double exclusion_radius_m{1.5};
  /// Replaces exclusion_radius_m for declared sources only (cues and PSO near them). 0.5 m, below
  /// the 0.8 m of the closest generated pairs: with explain_declared a declared source's flank
  /// is explained away, so a cue this close to it is a second source's. (1.5 m, the exclusion
  /// radius, without explain_declared.)
  double declared_exclusion_m{0.5};
  /// The initiator of a niche recruits after this many PSO steps (0: at once, as the paper).
  int recruit_delay_steps{0};
  /// The declared position is the centroid of the niche's readings within this many noise σ of
  /// its best reading (and within the bracket's probe_max_m of it), not the best reading itself.
  double peak_band_sigmas{2.0};
  /// true: the readings are taken minus what the declared sources' fitted models explain
  /// (services/controller/declared_field.hpp) for cues, PSO and confirmation, so a second
  /// source next to a declared one stands out of its flank. Use with a declared_exclusion_m
  /// below the distance of close sources. false: the raw readings, as the paper. On by default
  /// with joint_fit: over 700 generated scenarios they find every source in 90-92 % of them
  /// against 55-60 % without, at 0.013-0.020 false declarations per mission against
  /// 0.007-0.015 (EXPERIMENTS.md §4).
  bool explain_declared{true};
  DeclaredFieldParams declared_field;
  /// With explain_declared: a peak with a declared source within
  /// 2 x declared_field.radius_m is declared only if the joint fit of the readings around it
  /// (DeclaredField::FitCandidate) needs a source there: one that lowers chi2 by at least
  /// joint_min_chi2_drop (1000: a second source's drop is 10^4-10^6, a misfit's 1-100), whose
  /// fitted centre did not stop at the limit of its shift (the readings pull it elsewhere) and
  /// lies at least declared_exclusion_m from every other source of the fit. The declaration
  /// is then made at the fitted centre.
  bool joint_fit{true};
  double joint_min_chi2_drop{1000.0};
  JointFitParams joint;
  /// With explain_declared: a robot whose share of the plan is done walks, once the coverage
  /// threshold is reached and before it stops, to the nearest kept reading that the declared
  /// models leave above a cue (DeclaredField::UnexplainedCues) and that lies more than
  /// revisit_radius_m from every one it went to before, at most max_revisits times; a cue on its
  /// way starts a climb as anywhere else, and the joint fit of a niche begun so must also explain
  /// its readings (JointFitParams::adequate_chi2). A source with no peak of its own, on the flank of one
  /// declared after the lanes had passed it, shows only in the residuals of readings already
  /// taken, and no lane comes back to it (EXPERIMENTS.md §4, "Revisits").
  bool revisit{true};
  double revisit_radius_m{0.5};
  int max_revisits{4};
  /// With explain_declared: a peak about to be declared is fitted as one source and as two
  /// (DeclaredField::SplitPeak); where two lower chi2 by joint_min_chi2_drop, lie at least
  /// declared_exclusion_m apart and the weaker is a cue's worth (k_sigma noise σ), the
  /// declaration is made at the centre of the one nearer the peak. Two sources 0.9-1.2 m apart
  /// merge into one maximum between them; declared there, one model explained both.
  bool split_peaks{true};
  /// With explain_declared: a robot whose sweep is done refits the sources it declared jointly
  /// with their declared neighbours (DeclaredField::RefineSource) and, where a fit explains the
  /// readings (JointFitParams::adequate_chi2) and puts the centre more than refine_min_shift_m
  /// from where it was last published, declares it again there (SourceDeclaration::
  /// refines_seq); again whenever a new declaration arrives while it is done. A declaration made
  /// between two close sources, or pulled by a neighbour undeclared then, moves to its own source
  /// once the neighbour is declared. The robots' models stay where the sources were declared, so
  /// the mission runs as without it (EXPERIMENTS.md §4, "Refining declarations").
  bool refine_declarations{true};
  /// 0.1 m: two gait steps; a smaller move is within a declaration's own noise.
  double refine_min_shift_m{0.1};
  /// With refine_declarations: an undeclared neighbour that a refinement's fit added
  /// (SourceRefinement::extras) is declared at its fitted centre, without a niche, where the fit
  /// explains the readings, this robot's source is the declared one nearest to it, it lowers chi2
  /// by joint_min_chi2_drop, stands two cues above the background, lies
  /// declared_exclusion_m from every other source, did not stop at its shift limit, and at least
  /// two robots have readings within its 1σ ellipse (those robots are named as the niche). A
  /// source with no peak of its own, whose readings the lanes took but no climb can reach
  /// (EXPERIMENTS.md §4, "Declaring what the refinement's fit needs").
  bool declare_fitted{true};
  /// With explain_declared: the models are refitted at most once per this many steps.
  int refit_period_steps{10};
};

/// A peer as right of way sees it.
struct NearbyRobot {
  Uv uv_S{0.0, 0.0};
  bool has_priority{false};
};

struct RightOfWayOutcome {
  Uv velocity_S{0.0, 0.0};
  bool acted{false};   ///< the step was changed (reported as collision avoidance)
  bool waited{false};  ///< the step was withheld
};

/// The step of a robot at uv_S that wants velocity_S, given the robots around it and how many
/// steps in a row it has already waited.
RightOfWayOutcome ApplyRightOfWay(const Surface& surface, const Uv& uv_S, const Uv& velocity_S,
                                  const std::vector<NearbyRobot>& robots, int waited_steps,
                                  const RightOfWayParams& params);

class Sweeper {
 public:
  /// surface must outlive the sweeper; params as ControllerParams::Validate allows.
  Sweeper(RobotId id, const Surface& surface, const SweepParams& params);

  /// Where to head next from uv_S: a lane point of the current work, or a waypoint towards it.
  /// Ranks the swarm on the first call that knows peers (and again when new peers appear), from
  /// each robot's first seen position. nullopt once no uncovered lane point is left anywhere
  /// (exhausted() is then true).
  std::optional<Uv> Aim(const Uv& uv_S, const std::map<RobotId, PeerState>& peers,
                        const CoverageMap& replica);

  bool exhausted() const { return exhausted_; }
  const SweepPlan& plan() const { return plan_; }
  /// This robot's share of the plan (valid after the first Aim), and whether it is helping.
  std::pair<std::size_t, std::size_t> share() const { return share_; }
  bool helping() const { return helping_; }

 private:
  void Rank(const Uv& uv_S, const std::map<RobotId, PeerState>& peers);
  bool Covered(std::size_t point, const CoverageMap& replica) const;
  /// The next work of a robot whose work list is used up: help the share with most points left.
  bool Help(const Uv& uv_S, const std::map<RobotId, PeerState>& peers, const CoverageMap& replica);

  RobotId id_;
  const Surface& surface_;
  SweepParams params_;
  SweepPlan plan_;
  WavefrontPlanner planner_;
  std::optional<Uv> planner_goal_S_;

  std::optional<Uv> first_uv_S_;
  std::map<RobotId, Uv> first_seen_S_;  // peers' first reported positions
  std::vector<RobotId> ranking_;        // robot of share r at ranking_[r]
  std::vector<std::pair<std::size_t, std::size_t>> shares_;
  std::pair<std::size_t, std::size_t> share_{0, 0};
  std::vector<std::size_t> work_;  // lane point indices, in sweep order
  std::size_t cursor_{0};
  int steps_on_point_{0};
  std::vector<bool> visited_;  // lane points this robot reached or gave up (the replica lags a tick)
  bool helping_{false};
  bool exhausted_{false};
};

}  // namespace swarmtwin
