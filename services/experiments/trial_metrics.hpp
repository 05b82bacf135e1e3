#pragma once
/// The paper's Fig. 6 metrics of one mission (one trial), taken from its MissionResult: per
/// source the localization error and the time to find it, the time to reach the coverage
/// threshold and its ratio to a physical lower bound, the time each robot spent in each control
/// state, and the three success criteria of paper §5.1 (all sources found, threshold reached, no
/// robot stuck). Pure functions, no DDS, no JSON.

#include "services/common/control_state.hpp"
#include "services/sim/mission.hpp"
#include "services/geometry/surface.hpp"
#include "services/world/vibration_field.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::experiments {

/// The control states the campaign reports, in the paper's order (Fig. 6c/f: CA, PSO, RW, DW),
/// plus NICHE (recruited into a niche, walking to the partner's cue), which the paper does not
/// plot separately.
inline constexpr std::array<ControlState, 5> kReportedStates{
    ControlState::kCollisionAvoidance, ControlState::kPso, ControlState::kRandomWalk,
    ControlState::kDirectedWalk, ControlState::kNicheApproach};

/// When a robot counts as stuck (paper §5.1, "maneuverability success"): its position changed by
/// less than still_distance_m from one tick to the next for still_ticks consecutive ticks while
/// its state was neither PAUSED nor DONE. A moving inchworm advances up to one 5 cm step per tick
/// and the body only stands still when every candidate step is refused (a wall, an obstacle) or
/// the controller commands no step, so 20 ticks (60 s of mission time, 20 refused or empty gait
/// cycles in a row) is far beyond any planned pause and well below the mission length.
struct StuckParams {
  int still_ticks{20};
  /// Below 1 mm per tick counts as no movement (a step is 5 cm; float noise is far below 1 mm).
  double still_distance_m{1e-3};
  /// @throws swarmtwin::Error (kInvalidArgument) for still_ticks < 1 or a non-positive distance.
  void Validate() const;
};

/// The longest run of consecutive ticks (track points) over which the robot moved less than
/// still_distance_m per tick while active (not PAUSED or DONE). A track keeps one point per tick
/// (MissionParams::track_every_ticks = 1) for this to count ticks; the run length is the number of
/// still tick-to-tick transitions. 0 for a track of fewer than two points.
int LongestStillRun(const std::vector<TrackPoint>& track, const Surface& surface,
                    double still_distance_m);

/// What bounds the time to reach the coverage threshold from below: N robots that each sweep a
/// fresh strip as wide as the sensor model's effective sweep width at the covered-cell threshold,
/// never overlapping, at full speed (step length / gait cycle), must cover
/// coverage_threshold × inspectable area: t >= threshold × A / (N × w × v).
struct CoverageBound {
  double coverage_threshold{0.0};  ///< fraction of the inspectable area that ends the mission
  double inspectable_area_m2{0.0};
  int robot_count{0};
  double sweep_width_m{0.0};       ///< SensorModelParams::SweepWidth(covered_threshold)
  double speed_mps{0.0};           ///< step_length_m / gait_cycle_s
  double seconds() const;
};

/// The bound of a mission configuration on a surface.
/// @throws swarmtwin::Error (kInvalidArgument) if any factor is not positive (e.g. a sensor model
/// whose peak certainty is below the covered threshold: no cell could ever be covered).
CoverageBound CoverageLowerBound(const MissionConfig& config, const Surface& surface);

/// Where the noise-free field leads from start_uv_S: steepest ascent over the inspectable patch
/// (8 directions, steps of 2 cm refined to 2.5 mm), the local maximum it ends on.
Uv ClimbToPeak(const VibrationField& field, const Surface& surface, const Uv& start_uv_S);

/// Whether each source has a peak of its own: the climb from its position ends within radius_m
/// (the mission's source match radius) of it. Two sources closer than about two widths of their
/// fields sum to a single maximum between them (two equal Gaussians merge below 2σ apart); a
/// swarm that follows the field finds one peak there, and a declaration on it matches neither.
std::vector<bool> SourcesWithOwnPeak(const VibrationField& field, const Surface& surface,
                                     const std::vector<Uv>& sources_uv_S, double radius_m);

struct SourceMetrics {
  Uv truth_uv_S{0.0, 0.0};
  bool found{false};
  double error_m{0.0};       ///< valid if found
  double time_found_s{0.0};  ///< valid if found
  bool own_peak{true};       ///< SourcesWithOwnPeak (set by the campaign)
};

struct TrialMetrics {
  std::string scenario;
  std::uint64_t seed{0};
  int robots{0};
  std::int64_t ticks{0};
  double end_time_s{0.0};
  bool all_robots_done{false};
  std::optional<double> time_to_threshold_s;
  double coverage_lower_bound_s{0.0};
  std::optional<double> threshold_to_bound_ratio;  ///< time_to_threshold_s / lower bound
  double final_covered_fraction{0.0};
  std::vector<SourceMetrics> sources;  ///< one per ground-truth source, in scenario order
  int duplicate_declarations{0};
  int unmatched_declarations{0};
  int refinements{0};  ///< declarations refined (MissionResult::refinements)
  /// Mission seconds per robot in each of kReportedStates (same order), one row per robot.
  std::vector<std::array<double, kReportedStates.size()>> robot_seconds;
  int longest_still_ticks{0};  ///< over all robots
  int stuck_robots{0};

  bool all_sources_found() const;
  bool threshold_reached() const { return time_to_threshold_s.has_value(); }
  bool no_robot_stuck() const { return stuck_robots == 0; }
  /// Mean over robots of the seconds in kReportedStates[i].
  double mean_seconds_in(std::size_t reported_state) const;
};

/// The metrics of one mission result. bound is CoverageLowerBound of the trial's config.
/// @throws swarmtwin::Error (kInvalidArgument) for invalid stuck params.
TrialMetrics MeasureTrial(const std::string& scenario, const MissionResult& result,
                          const Surface& surface, const CoverageBound& bound,
                          const StuckParams& stuck);

}  // namespace swarmtwin::experiments
