#pragma once
/// A whole inspection mission in lockstep simulated time: N robots (controller + inchworm body)
/// on one surface and field, one tick per gait cycle, messages through a SwarmTransport. Runs as
/// fast as the CPU allows or at a real-time factor, and returns its outcome as data.
///
/// Coverage replica: every robot's controller reads the same CoverageMap, into which the mission
/// observes all samples published in a tick after the tick (before the next one). With loss-free
/// delivery each robot's own replica would receive exactly these samples, and observing is an
/// order-free max, so every robot's replica would be identical to this shared one at every tick.
/// One map instead of N is purely a saving.
/// Thread-compatible, not thread-safe.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "services/common/control_state.hpp"
#include "services/common/id.hpp"
#include "services/controller/controller.hpp"
#include "services/messages/swarm_messages.hpp"
#include "services/sim/in_process_transport.hpp"
#include "services/world/inchworm_body.hpp"
#include "services/sim/swarm_transport.hpp"
#include "services/coverage/coverage_map.hpp"
#include "services/geometry/surface.hpp"
#include "services/world/vibration_field.hpp"

namespace swarmtwin {

struct MissionParams {
  int robot_count{8};     ///< the paper's swarm
  std::uint64_t seed{1};  ///< start poses, controllers' and sensors' randomness
  /// Explicit start positions (robot i at start_uv_S[i]); empty: drawn from the seed, uniformly
  /// over the patch with start_clearance_m from walls and obstacles and start_separation_m
  /// between robots (outside every collision-avoidance threshold).
  std::vector<Uv> start_uv_S;
  double start_clearance_m{0.2};
  double start_separation_m{0.3};
  double time_limit_s{14400.0};  ///< 4 h of mission time
  /// 0: as fast as possible; f > 0: f simulated seconds per wall-clock second.
  double real_time_factor{0.0};
  double coverage_record_period_s{30.0};  ///< sampling period of MissionResult::coverage
  int track_every_ticks{1};               ///< robot tracks keep every k-th tick
  /// Ground truth source positions, for the result only (robots never see them).
  std::vector<Uv> ground_truth_uv_S;
  /// A declaration counts for the nearest ground-truth source if within this distance.
  double source_match_radius_m{0.5};
  /// The robots this process simulates (ids in 1..robot_count); empty: all of them. The others
  /// run elsewhere (another process, a real robot): their messages arrive through the transport,
  /// and their samples and declarations enter the replica and the result from the inboxes.
  std::vector<RobotId> local_robots;
  /// @throws swarmtwin::Error (kInvalidArgument) naming the field and value.
  void Validate() const;
};

/// Everything a mission is configured with besides the surface and the field.
struct MissionConfig {
  SensorParams sensor;
  CoverageMapParams coverage;
  ControllerParams controller;
  BodyParams body;
  MissionParams mission;
};

struct StartPose {
  Uv uv_S{0.0, 0.0};
  double heading_rad{0.0};
};

/// The start poses of a mission: params.start_uv_S if given (headings from the seed), else drawn
/// from the seed as documented on MissionParams.
/// @throws swarmtwin::Error (kInvalidArgument) if an explicit start does not fit a body, or no
/// valid placement is found in 10000 draws per robot.
std::vector<StartPose> DrawStartPoses(const Surface& surface, const MissionParams& params,
                                      double body_clearance_m);

struct TrackPoint {
  double time_s{0.0};
  Uv uv_S{0.0, 0.0};
  ControlState state{ControlState::kRandomWalk};
};

struct RobotOutcome {
  RobotId robot_id;
  StartPose start;
  SecondsPerState seconds_in_state{};
  ControlState final_state{ControlState::kRandomWalk};
  std::vector<TrackPoint> track;
};

struct SourceOutcome {
  Uv truth_uv_S{0.0, 0.0};
  bool found{false};
  Uv found_uv_S{0.0, 0.0};  ///< first matching declaration, where its last refinement put it
  double error_m{0.0};
  double time_found_s{0.0};
  RobotId declared_by;
  std::vector<RobotId> niche_members;
};

struct CoveragePoint {
  double time_s{0.0};
  double covered_fraction{0.0};
};

struct MissionResult {
  std::uint64_t seed{0};
  std::int64_t ticks{0};
  double end_time_s{0.0};
  bool all_robots_done{false};  ///< false: stopped by the time limit
  std::optional<double> time_to_threshold_s;
  double final_covered_fraction{0.0};
  std::vector<SourceOutcome> sources;  ///< one per ground-truth source, in its order
  std::vector<SourceDeclaration> declarations;  ///< as sent, refinements included
  int refinements{0};             ///< declarations that refine an earlier one (refines_seq)
  int duplicate_declarations{0};  ///< matched a source that was already found
  int unmatched_declarations{0};  ///< not within the match radius of any source
  std::vector<RobotOutcome> robots;
  std::vector<CoveragePoint> coverage;
  bool AllSourcesFound() const;
};

/// What the host sees after every tick (e.g. to publish to the twin or print progress).
struct TickReport {
  std::int64_t tick{0};
  double time_s{0.0};
  double covered_fraction{0.0};
  const std::vector<SwarmOutbox>* outboxes{nullptr};  ///< one per robot, in robot order
};

class Mission {
 public:
  using TickHook = std::function<void(const TickReport&)>;

  /// Uses `transport` (which must know robot ids 1..N and outlive the mission). surface and
  /// field must outlive the mission.
  /// @throws swarmtwin::Error (kInvalidArgument) for invalid params or start poses.
  Mission(const Surface& surface, const VibrationField& field, MissionConfig config,
          SwarmTransport& transport);
  /// Uses its own InProcessTransport.
  Mission(const Surface& surface, const VibrationField& field, MissionConfig config);
  ~Mission();

  /// Called after every tick, on the mission's thread.
  void SetTickHook(TickHook hook) { hook_ = std::move(hook); }
  /// Advances one tick. Returns false (and does nothing) once finished: every robot is done or
  /// the time limit is reached.
  bool Step();
  /// Steps until finished, pacing by the real-time factor if one is set; returns Result().
  MissionResult Run();
  MissionResult Result() const;

  bool finished() const { return finished_; }
  std::int64_t tick() const { return tick_; }
  double time_s() const;
  const CoverageMap& replica() const { return replica_; }
  std::size_t robot_count() const { return controllers_.size(); }
  RobotId robot_id(std::size_t i) const { return controllers_.at(i).id(); }
  const Controller& controller(std::size_t i) const { return controllers_.at(i); }
  const InchwormBody& body(std::size_t i) const { return bodies_.at(i); }
  /// The in-process transport when the mission owns one (to inject commands), else nullptr.
  InProcessTransport* in_process_transport() { return owned_transport_.get(); }

 private:
  Mission(const Surface& surface, const VibrationField& field, MissionConfig config,
          SwarmTransport* transport);
  void Record(double time_s);

  const Surface& surface_;
  MissionConfig config_;
  std::unique_ptr<InProcessTransport> owned_transport_;
  SwarmTransport* transport_;
  CoverageMap replica_;
  bool IsLocal(RobotId robot) const;
  void ObserveRemote(const SwarmInbox& inbox);

  std::vector<StartPose> starts_;  // of the local robots, in controller order
  std::vector<RobotId> local_;     // sorted
  std::set<std::pair<RobotId, std::uint64_t>> remote_declarations_;
  std::vector<Controller> controllers_;
  std::vector<InchwormBody> bodies_;
  std::vector<SwarmOutbox> outboxes_;
  std::vector<std::vector<TrackPoint>> tracks_;
  std::vector<SourceDeclaration> declarations_;
  std::vector<CoveragePoint> coverage_;
  std::optional<double> time_to_threshold_s_;
  double next_coverage_record_s_{0.0};
  std::int64_t tick_{0};
  bool finished_{false};
  TickHook hook_;
};

/// Derives independent seeds from one mission seed (SplitMix64 of seed, robot index, stream).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream);

}  // namespace swarmtwin
