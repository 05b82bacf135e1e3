#include "services/controller/motion.hpp"

#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {

void MotionLimits::Validate() const {
  if (!std::isfinite(max_step_m) || max_step_m <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                "MotionLimits::max_step_m: expected a finite number > 0, got " +
                    FormatNumber(max_step_m));
  }
  if (!std::isfinite(max_turn_rad) || max_turn_rad <= 0.0 || max_turn_rad > std::numbers::pi) {
    throw Error(ErrorCode::kInvalidArgument,
                "MotionLimits::max_turn_rad: expected a number in (0, pi], got " +
                    FormatNumber(max_turn_rad));
  }
}

double WrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
  return wrapped;
}

Uv HeadingVector(double heading_rad) { return Uv(std::cos(heading_rad), std::sin(heading_rad)); }

Uv LimitLength(const Uv& v, double max_m) {
  const double length = v.norm();
  if (length <= max_m || length == 0.0) return v;
  return v * (max_m / length);
}

MotionCommand CommandForVelocity(double heading_rad, const Uv& v_S, const MotionLimits& limits) {
  const double speed = v_S.norm();
  if (!(speed > 0.0)) return MotionCommand{};
  const double desired_rad = std::atan2(v_S.y(), v_S.x());
  const double turn_rad =
      std::clamp(WrapAngle(desired_rad - heading_rad), -limits.max_turn_rad, limits.max_turn_rad);
  const double along = v_S.dot(HeadingVector(heading_rad + turn_rad));
  return MotionCommand{turn_rad, std::clamp(along, 0.0, limits.max_step_m)};
}

}  // namespace swarmtwin
