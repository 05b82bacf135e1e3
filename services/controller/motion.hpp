#pragma once
/// Kinematic limits of an inchworm gait step and the conversion of a desired velocity (metres per
/// gait step, in the (u, v) plane) into a step command the body can execute.

#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// What one gait cycle can do. Defaults are the paper's robot: ~5 cm per ~3 s gait cycle
/// (half its 10 cm body), steering at most 0.8 rad per step.
struct MotionLimits {
  double max_step_m{0.05};
  double max_turn_rad{0.8};
  /// @throws swarmtwin::Error (kInvalidArgument) naming the field unless both are finite and > 0
  /// and max_turn_rad <= π.
  void Validate() const;
};

/// One gait step: first turn by turn_rad (positive towards +v), then move step_m along the new
/// heading.
struct MotionCommand {
  double turn_rad{0.0};
  double step_m{0.0};
};

/// Wraps an angle into (-π, π].
double WrapAngle(double angle_rad);

/// Unit vector of a heading in the (u, v) plane.
Uv HeadingVector(double heading_rad);

/// v scaled down to length max_m if longer; unchanged otherwise.
Uv LimitLength(const Uv& v, double max_m);

/// The step that best realises velocity v_S (metres per step) from heading_rad within the
/// limits: the heading turns towards v_S by at most max_turn_rad, then the robot moves the
/// component of v_S along its new heading (never backwards), at most max_step_m.
/// A zero velocity gives a zero command.
MotionCommand CommandForVelocity(double heading_rad, const Uv& v_S, const MotionLimits& limits);

}  // namespace swarmtwin
