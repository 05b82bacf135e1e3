#include "services/experiments/trial_metrics.hpp"

#include "services/common/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace swarmtwin::experiments {
namespace {

void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string("CoverageLowerBound: ") + name + " = " + std::to_string(value) +
                    " is not a finite number > 0");
  }
}

bool Active(ControlState state) {
  return state != ControlState::kPaused && state != ControlState::kDone;
}

}  // namespace

void StuckParams::Validate() const {
  if (still_ticks < 1) {
    throw Error(ErrorCode::kInvalidArgument, "StuckParams::still_ticks: expected an integer >= 1, got " +
                                                 std::to_string(still_ticks));
  }
  if (!std::isfinite(still_distance_m) || still_distance_m <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                "StuckParams::still_distance_m: expected a finite number > 0, got " +
                    std::to_string(still_distance_m));
  }
}

int LongestStillRun(const std::vector<TrackPoint>& track, const Surface& surface,
                    double still_distance_m) {
  int longest = 0;
  int run = 0;
  for (std::size_t i = 1; i < track.size(); ++i) {
    const bool still = Active(track[i].state) &&
                       surface.Distance(track[i - 1].uv_S, track[i].uv_S) < still_distance_m;
    run = still ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return longest;
}

double CoverageBound::seconds() const {
  return coverage_threshold * inspectable_area_m2 /
         (static_cast<double>(robot_count) * sweep_width_m * speed_mps);
}

CoverageBound CoverageLowerBound(const MissionConfig& config, const Surface& surface) {
  CoverageBound bound;
  bound.coverage_threshold = config.controller.coverage_threshold;
  bound.inspectable_area_m2 = surface.inspectable_area_m2();
  bound.robot_count = config.mission.robot_count;
  bound.sweep_width_m = config.coverage.sensor.SweepWidth(config.coverage.covered_threshold);
  bound.speed_mps = config.body.step_length_m / config.body.gait_cycle_s;
  RequirePositive(bound.coverage_threshold, "coverage_threshold");
  RequirePositive(bound.inspectable_area_m2, "inspectable_area_m2");
  RequirePositive(bound.robot_count, "robot_count");
  RequirePositive(bound.sweep_width_m, "sweep width at the covered threshold");
  RequirePositive(bound.speed_mps, "speed (step_length_m / gait_cycle_s)");
  return bound;
}

Uv ClimbToPeak(const VibrationField& field, const Surface& surface, const Uv& start_uv_S) {
  Uv at_S = surface.Normalize(start_uv_S);
  double value = field.AmplitudeAt(at_S);
  constexpr int kMaxSteps = 100000;  // 2 cm steps: far more than any patch needs
  int steps = 0;
  for (double step_m = 0.02; step_m >= 0.0025 && steps < kMaxSteps; step_m /= 2.0) {
    bool moved = true;
    while (moved && ++steps < kMaxSteps) {
      moved = false;
      Uv best_S = at_S;
      for (int k = 0; k < 8; ++k) {
        const double angle = k * std::numbers::pi / 4.0;
        const Uv next_S = surface.Normalize(at_S + step_m * Uv(std::cos(angle), std::sin(angle)));
        if (!surface.IsInspectable(next_S)) continue;
        const double next = field.AmplitudeAt(next_S);
        if (next > value) {
          value = next;
          best_S = next_S;
          moved = true;
        }
      }
      at_S = best_S;
    }
  }
  return at_S;
}

std::vector<bool> SourcesWithOwnPeak(const VibrationField& field, const Surface& surface,
                                     const std::vector<Uv>& sources_uv_S, double radius_m) {
  std::vector<bool> own;
  for (const Uv& source_S : sources_uv_S) {
    own.push_back(surface.Distance(ClimbToPeak(field, surface, source_S), surface.Normalize(source_S)) <=
                  radius_m);
  }
  return own;
}

bool TrialMetrics::all_sources_found() const {
  return std::all_of(sources.begin(), sources.end(), [](const SourceMetrics& s) { return s.found; });
}

double TrialMetrics::mean_seconds_in(std::size_t reported_state) const {
  if (robot_seconds.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& row : robot_seconds) sum += row.at(reported_state);
  return sum / static_cast<double>(robot_seconds.size());
}

TrialMetrics MeasureTrial(const std::string& scenario, const MissionResult& result,
                          const Surface& surface, const CoverageBound& bound,
                          const StuckParams& stuck) {
  stuck.Validate();
  TrialMetrics m;
  m.scenario = scenario;
  m.seed = result.seed;
  m.robots = static_cast<int>(result.robots.size());
  m.ticks = result.ticks;
  m.end_time_s = result.end_time_s;
  m.all_robots_done = result.all_robots_done;
  m.time_to_threshold_s = result.time_to_threshold_s;
  m.coverage_lower_bound_s = bound.seconds();
  if (m.time_to_threshold_s) m.threshold_to_bound_ratio = *m.time_to_threshold_s / m.coverage_lower_bound_s;
  m.final_covered_fraction = result.final_covered_fraction;
  for (const SourceOutcome& s : result.sources) {
    m.sources.push_back(SourceMetrics{s.truth_uv_S, s.found, s.error_m, s.time_found_s});
  }
  m.duplicate_declarations = result.duplicate_declarations;
  m.unmatched_declarations = result.unmatched_declarations;
  m.refinements = result.refinements;
  for (const RobotOutcome& robot : result.robots) {
    std::array<double, kReportedStates.size()> row{};
    for (std::size_t i = 0; i < kReportedStates.size(); ++i) {
      row[i] = robot.seconds_in_state[static_cast<std::size_t>(kReportedStates[i])];
    }
    m.robot_seconds.push_back(row);
    const int still = LongestStillRun(robot.track, surface, stuck.still_distance_m);
    m.longest_still_ticks = std::max(m.longest_still_ticks, still);
    if (still >= stuck.still_ticks) ++m.stuck_robots;
  }
  return m;
}

}  // namespace swarmtwin::experiments
