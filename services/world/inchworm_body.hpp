#pragma once
/// A simulated inchworm robot body on the surface: executes one gait step per tick within its
/// kinematic limits, never enters an obstacle or leaves the patch, and senses the vibration
/// amplitude at its own position through a seeded VibrationSensor.
/// Thread-compatible, not thread-safe.

#include <cstdint>

#include "services/controller/motion.hpp"
#include "services/geometry/surface.hpp"
#include "services/world/vibration_field.hpp"

namespace swarmtwin {

/// Defaults are the paper's robot: 20 × 100 × 7 mm, a ~5 cm step (half its length) per ~3 s
/// gait cycle, steering at most 0.8 rad per step.
struct BodyParams {
  double step_length_m{0.05};
  double max_turn_rad{0.8};
  double gait_cycle_s{3.0};  ///< one simulation tick
  /// The body's centre keeps this distance from walls and obstacles: half the 2 cm body width
  /// plus 1 cm for the swing of the feet.
  double clearance_m{0.02};
  double collision_check_m{0.005};  ///< a step is checked for collisions every 5 mm
  /// The limits the controller plans with: step_length_m and max_turn_rad.
  MotionLimits limits() const { return MotionLimits{step_length_m, max_turn_rad}; }
  /// @throws swarmtwin::Error (kInvalidArgument) naming the field for a non-finite or
  /// non-positive value, or max_turn_rad > π.
  void Validate() const;
};

/// True if the body's centre may be at uv_S: on the patch and at least clearance_m from every
/// wall (none in u on a wrapping cylinder) and obstacle.
bool BodyFits(const Surface& surface, const Uv& uv_S, double clearance_m);

/// What a gait step did.
struct StepOutcome {
  double moved_m{0.0};
  bool shortened{false};  ///< the step was cut short (or refused) to avoid a wall or obstacle
};

class InchwormBody {
 public:
  /// surface and field must outlive the body.
  /// @throws swarmtwin::Error (kInvalidArgument) for invalid params or a start pose where the
  /// body does not fit.
  InchwormBody(const Surface& surface, const VibrationField& field, BodyParams params,
               SensorParams sensor, std::uint64_t sensor_seed, const Uv& start_uv_S,
               double start_heading_rad);

  /// The sensor's reading (peak amplitude, m/s², with noise) at the current position.
  double Sense();
  /// Turns by command.turn_rad clamped to ±max_turn_rad, then moves up to
  /// min(command.step_m, step_length_m) along the new heading, stopping at the last checked
  /// point where the body still fits. Negative steps are treated as 0.
  StepOutcome Execute(const MotionCommand& command);

  const Uv& uv_S() const { return uv_S_; }
  double heading_rad() const { return heading_rad_; }
  const BodyParams& params() const { return params_; }

 private:
  const Surface& surface_;
  BodyParams params_;
  VibrationSensor sensor_;
  Uv uv_S_;
  double heading_rad_;
};

}  // namespace swarmtwin
