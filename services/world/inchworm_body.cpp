#include "services/world/inchworm_body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "services/common/error.hpp"
#include "services/common/range.hpp"

namespace swarmtwin {
namespace {

}  // namespace

void BodyParams::Validate() const {
  RequireIn(step_length_m, Above(0.0), "BodyParams::step_length_m");
  RequireIn(max_turn_rad, Above(0.0), "BodyParams::max_turn_rad");
  RequireIn(gait_cycle_s, Above(0.0), "BodyParams::gait_cycle_s");
  RequireIn(collision_check_m, Above(0.0), "BodyParams::collision_check_m");
  if (max_turn_rad > std::numbers::pi) {
    throw Error(ErrorCode::kInvalidArgument,
                "BodyParams::max_turn_rad: expected a number in (0, pi], got " +
                    std::to_string(max_turn_rad));
  }
  if (!std::isfinite(clearance_m) || clearance_m < 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                "BodyParams::clearance_m: expected a finite number >= 0, got " +
                    std::to_string(clearance_m));
  }
}

bool BodyFits(const Surface& surface, const Uv& uv_S, double clearance_m) {
  if (!uv_S.allFinite() || !surface.IsInspectable(uv_S)) return false;
  if (!surface.wraps_u() &&
      (uv_S.x() < clearance_m || uv_S.x() > surface.u_length_m() - clearance_m)) {
    return false;
  }
  if (uv_S.y() < clearance_m || uv_S.y() > surface.v_length_m() - clearance_m) return false;
  for (const RectUv& obstacle : surface.obstacles()) {
    if ((obstacle.NearestPoint(uv_S) - uv_S).norm() < clearance_m) return false;
  }
  return true;
}

InchwormBody::InchwormBody(const Surface& surface, const VibrationField& field, BodyParams params,
                           SensorParams sensor, std::uint64_t sensor_seed, const Uv& start_uv_S,
                           double start_heading_rad)
    : surface_(surface),
      params_(params),
      sensor_(field, sensor, sensor_seed),
      uv_S_(surface.Normalize(start_uv_S)),
      heading_rad_(start_heading_rad) {
  params_.Validate();
  if (!std::isfinite(start_heading_rad) || !BodyFits(surface_, uv_S_, params_.clearance_m)) {
    throw Error(ErrorCode::kInvalidArgument,
                "InchwormBody: start pose (" + std::to_string(start_uv_S.x()) + ", " +
                    std::to_string(start_uv_S.y()) + ") heading " +
                    std::to_string(start_heading_rad) + " rad does not fit: the body needs " +
                    std::to_string(params_.clearance_m) +
                    " m clearance from walls and obstacles and a finite heading");
  }
}

double InchwormBody::Sense() { return sensor_.Read(uv_S_); }

StepOutcome InchwormBody::Execute(const MotionCommand& command) {
  const double turn_rad =
      std::isfinite(command.turn_rad)
          ? std::clamp(command.turn_rad, -params_.max_turn_rad, params_.max_turn_rad)
          : 0.0;
  heading_rad_ = std::remainder(heading_rad_ + turn_rad, 2.0 * std::numbers::pi);
  const double step_m =
      std::isfinite(command.step_m) ? std::clamp(command.step_m, 0.0, params_.step_length_m) : 0.0;
  StepOutcome outcome;
  if (step_m == 0.0) return outcome;
  const Uv direction_S = HeadingVector(heading_rad_);
  const int checks = std::max(1, static_cast<int>(std::ceil(step_m / params_.collision_check_m)));
  Uv reached_S = uv_S_;
  double reached_m = 0.0;
  for (int i = 1; i <= checks; ++i) {
    const double along_m = step_m * i / checks;
    const Uv candidate_S = surface_.Normalize(uv_S_ + along_m * direction_S);
    if (!BodyFits(surface_, candidate_S, params_.clearance_m)) {
      outcome.shortened = true;
      break;
    }
    reached_S = candidate_S;
    reached_m = along_m;
  }
  uv_S_ = reached_S;
  outcome.moved_m = reached_m;
  return outcome;
}

}  // namespace swarmtwin
