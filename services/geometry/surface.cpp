#include "services/geometry/surface.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarmtwin {
namespace {

// Equality tolerance for "arc length equals the full circumference" (header contract: 1e-9).
constexpr double kWrapTolerance_m = 1e-9;

bool IsFinite(const Uv& uv_S) { return std::isfinite(uv_S.x()) && std::isfinite(uv_S.y()); }

void RequirePositive(const char* function, const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument, std::string(function) + ": " + name + " = " +
                                                 FormatNumber(value) + " is not valid; expected a finite "
                                                 "value > 0");
  }
}

void RequireTolerance(const char* function, double tolerance_m) {
  if (!std::isfinite(tolerance_m) || tolerance_m < 0.0) {
    throw Error(ErrorCode::kInvalidArgument, std::string(function) + ": tolerance_m = " +
                                                 FormatNumber(tolerance_m) +
                                                 " is not valid; expected a finite value >= 0");
  }
}

// Liang-Barsky clipping of the segment a + t (b - a), t in [0, 1], against a closed rectangle.
// Touching the boundary counts as crossing.
bool SegmentIntersectsRect(const Uv& a, const Uv& b, const RectUv& rect) {
  const Uv d = b - a;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - rect.u_min_m, rect.u_max_m - a.x(), a.y() - rect.v_min_m,
                       rect.v_max_m - a.y()};
  double t_enter = 0.0;
  double t_leave = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;  // parallel to this side and outside it
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t_enter = std::max(t_enter, t);
    } else {
      t_leave = std::min(t_leave, t);
    }
    if (t_enter > t_leave) return false;
  }
  return true;
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// RectUv

bool RectUv::Contains(const Uv& uv_S) const {
  return uv_S.x() >= u_min_m && uv_S.x() <= u_max_m && uv_S.y() >= v_min_m &&
         uv_S.y() <= v_max_m;
}

Uv RectUv::NearestPoint(const Uv& uv_S) const {
  return Uv(std::clamp(uv_S.x(), u_min_m, u_max_m), std::clamp(uv_S.y(), v_min_m, v_max_m));
}

// ----------------------------------------------------------------------------------------------
// Surface

Uv Surface::Displacement(const Uv& a_S, const Uv& b_S) const {
  Uv d = b_S - a_S;
  if (wraps_u()) d.x() = std::remainder(d.x(), u_length_m());  // in [-L/2, L/2]
  return d;
}

int Surface::ObstaclesCrossed(const Uv& a_S, const Uv& b_S, double margin_m) const {
  // The segment runs from a_S the short way round; on a wrapping cylinder it may leave [0, L),
  // so obstacles are also tested shifted by one turn.
  const Uv end = a_S + Displacement(a_S, b_S);
  int crossed = 0;
  for (const RectUv& bounds : obstacles_) {
    const RectUv obstacle{bounds.u_min_m - margin_m, bounds.u_max_m + margin_m, bounds.v_min_m - margin_m,
                          bounds.v_max_m + margin_m};
    bool hit = SegmentIntersectsRect(a_S, end, obstacle);
    if (!hit && wraps_u()) {
      for (const double shift : {-u_length_m(), u_length_m()}) {
        const RectUv shifted{obstacle.u_min_m + shift, obstacle.u_max_m + shift, obstacle.v_min_m,
                             obstacle.v_max_m};
        hit = hit || SegmentIntersectsRect(a_S, end, shifted);
      }
    }
    if (hit) ++crossed;
  }
  return crossed;
}

double Surface::Distance(const Uv& a_S, const Uv& b_S) const {
  return Displacement(a_S, b_S).norm();
}

Uv Surface::Normalize(const Uv& uv_S) const {
  if (!wraps_u() || !std::isfinite(uv_S.x())) return uv_S;
  const double length = u_length_m();
  double u = std::fmod(uv_S.x(), length);
  if (u < 0.0) u += length;
  if (u >= length) u = 0.0;  // -tiny + L rounds to L
  return Uv(u, uv_S.y());
}

bool Surface::Contains(const Uv& uv_S) const {
  if (!IsFinite(uv_S)) return false;
  const bool v_inside = uv_S.y() >= 0.0 && uv_S.y() <= v_length_m();
  if (wraps_u()) return v_inside;
  return v_inside && uv_S.x() >= 0.0 && uv_S.x() <= u_length_m();
}

bool Surface::IsInspectable(const Uv& uv_S) const {
  if (!Contains(uv_S)) return false;
  const Uv n = Normalize(uv_S);
  // On a wrapping cylinder u = 0 and u = L are the same line: test both copies.
  const Uv n_shifted(n.x() + u_length_m(), n.y());
  for (const RectUv& obstacle : obstacles_) {
    if (obstacle.Contains(n)) return false;
    if (wraps_u() && obstacle.Contains(n_shifted)) return false;
  }
  return true;
}

Uv Surface::NearestWallPoint(const Uv& uv_S) const {
  const double u_length = u_length_m();
  const double v_length = v_length_m();
  if (wraps_u()) {
    const Uv n = Normalize(uv_S);
    const double v_wall = (std::abs(n.y()) <= std::abs(v_length - n.y())) ? 0.0 : v_length;
    return Uv(n.x(), v_wall);
  }
  const Uv clamped(std::clamp(uv_S.x(), 0.0, u_length), std::clamp(uv_S.y(), 0.0, v_length));
  if (clamped != uv_S) return clamped;  // outside: the clamped point lies on the boundary
  // Inside: the nearest of the four walls (ties: u = 0, u = L, v = 0, v = V in that order).
  const double to_wall[4] = {uv_S.x(), u_length - uv_S.x(), uv_S.y(), v_length - uv_S.y()};
  const int nearest =
      static_cast<int>(std::min_element(std::begin(to_wall), std::end(to_wall)) - to_wall);
  switch (nearest) {
    case 0: return Uv(0.0, uv_S.y());
    case 1: return Uv(u_length, uv_S.y());
    case 2: return Uv(uv_S.x(), 0.0);
    default: return Uv(uv_S.x(), v_length);
  }
}

double Surface::WallDistance(const Uv& uv_S) const {
  return Distance(uv_S, NearestWallPoint(uv_S));
}

void Surface::AddObstacle(const RectUv& obstacle) {
  const bool finite = std::isfinite(obstacle.u_min_m) && std::isfinite(obstacle.u_max_m) &&
                      std::isfinite(obstacle.v_min_m) && std::isfinite(obstacle.v_max_m);
  const std::string text = "[" + FormatNumber(obstacle.u_min_m) + ", " + FormatNumber(obstacle.u_max_m) + "] x [" +
                           FormatNumber(obstacle.v_min_m) + ", " + FormatNumber(obstacle.v_max_m) + "]";
  if (!finite || obstacle.u_min_m >= obstacle.u_max_m || obstacle.v_min_m >= obstacle.v_max_m) {
    throw Error(ErrorCode::kInvalidArgument,
                "Surface::AddObstacle: obstacle " + text +
                    " is not valid; expected finite bounds with u_min < u_max and v_min < v_max");
  }
  if (obstacle.u_min_m < 0.0 || obstacle.u_max_m > u_length_m() || obstacle.v_min_m < 0.0 ||
      obstacle.v_max_m > v_length_m()) {
    throw Error(ErrorCode::kInvalidArgument,
                "Surface::AddObstacle: obstacle " + text + " lies outside the patch [0, " +
                    FormatNumber(u_length_m()) + "] x [0, " + FormatNumber(v_length_m()) +
                    "] (an obstacle across a cylinder's seam is given as two rectangles)");
  }
  obstacles_.push_back(obstacle);
}

double Surface::inspectable_area_m2() const {
  double area = area_m2();
  for (const RectUv& obstacle : obstacles_) area -= obstacle.area_m2();
  return area;
}

// ----------------------------------------------------------------------------------------------
// CylinderSurface

CylinderSurface::CylinderSurface(double radius_m, double arc_length_m, double axial_length_m)
    : radius_m_(radius_m), arc_length_m_(arc_length_m), axial_length_m_(axial_length_m),
      wraps_(false) {
  RequirePositive("CylinderSurface", "radius_m", radius_m);
  RequirePositive("CylinderSurface", "arc_length_m", arc_length_m);
  RequirePositive("CylinderSurface", "axial_length_m", axial_length_m);
  const double circumference_m = 2.0 * std::numbers::pi * radius_m;
  if (arc_length_m > circumference_m + kWrapTolerance_m) {
    throw Error(ErrorCode::kInvalidArgument,
                "CylinderSurface: arc_length_m = " + FormatNumber(arc_length_m) +
                    " exceeds the circumference 2*pi*radius_m = " + FormatNumber(circumference_m) +
                    "; expected arc_length_m <= 2*pi*radius_m");
  }
  if (arc_length_m >= circumference_m - kWrapTolerance_m) {
    wraps_ = true;
    arc_length_m_ = circumference_m;  // exactly, so that u wraps where the geometry closes
  }
}

Eigen::Vector3d CylinderSurface::PointAt(const Uv& uv_S) const {
  const double angle_rad = uv_S.x() / radius_m_;
  return Eigen::Vector3d(radius_m_ * std::cos(angle_rad), radius_m_ * std::sin(angle_rad),
                         uv_S.y());
}

SurfaceFrame CylinderSurface::FrameAt(const Uv& uv_S) const {
  const double angle_rad = uv_S.x() / radius_m_;
  const double c = std::cos(angle_rad);
  const double s = std::sin(angle_rad);
  SurfaceFrame frame;
  frame.p_W = Eigen::Vector3d(radius_m_ * c, radius_m_ * s, uv_S.y());
  frame.normal_W = Eigen::Vector3d(c, s, 0.0);
  frame.tangent_u_W = Eigen::Vector3d(-s, c, 0.0);
  frame.tangent_v_W = Eigen::Vector3d(0.0, 0.0, 1.0);
  return frame;
}

std::optional<Uv> CylinderSurface::Project(const Eigen::Vector3d& p_W, double tolerance_m) const {
  RequireTolerance("CylinderSurface::Project", tolerance_m);
  if (!p_W.allFinite()) return std::nullopt;
  const double two_pi = 2.0 * std::numbers::pi;
  double angle_rad = std::atan2(p_W.y(), p_W.x());
  if (angle_rad < 0.0) angle_rad += two_pi;
  double u = radius_m_ * angle_rad;
  const double v = std::clamp(p_W.z(), 0.0, axial_length_m_);
  if (wraps_) {
    if (u >= arc_length_m_) u = 0.0;
  } else if (u > arc_length_m_) {
    // In the gap outside the patch: the nearest patch point is on the edge u = 0 or u = L.
    const Uv at_start(0.0, v);
    const Uv at_end(arc_length_m_, v);
    const double d_start = (PointAt(at_start) - p_W).norm();
    const double d_end = (PointAt(at_end) - p_W).norm();
    const Uv& nearest = d_start <= d_end ? at_start : at_end;
    if (std::min(d_start, d_end) > tolerance_m) return std::nullopt;
    return nearest;
  }
  const Uv uv_S(u, v);
  if ((PointAt(uv_S) - p_W).norm() > tolerance_m) return std::nullopt;
  return uv_S;
}

// ----------------------------------------------------------------------------------------------
// PlaneSurface

PlaneSurface::PlaneSurface(double u_length_m, double v_length_m)
    : u_length_m_(u_length_m), v_length_m_(v_length_m) {
  RequirePositive("PlaneSurface", "u_length_m", u_length_m);
  RequirePositive("PlaneSurface", "v_length_m", v_length_m);
}

Eigen::Vector3d PlaneSurface::PointAt(const Uv& uv_S) const {
  return Eigen::Vector3d(uv_S.x(), uv_S.y(), 0.0);
}

SurfaceFrame PlaneSurface::FrameAt(const Uv& uv_S) const {
  SurfaceFrame frame;
  frame.p_W = PointAt(uv_S);
  frame.normal_W = Eigen::Vector3d::UnitZ();
  frame.tangent_u_W = Eigen::Vector3d::UnitX();
  frame.tangent_v_W = Eigen::Vector3d::UnitY();
  return frame;
}

std::optional<Uv> PlaneSurface::Project(const Eigen::Vector3d& p_W, double tolerance_m) const {
  RequireTolerance("PlaneSurface::Project", tolerance_m);
  if (!p_W.allFinite()) return std::nullopt;
  const Uv uv_S(std::clamp(p_W.x(), 0.0, u_length_m_), std::clamp(p_W.y(), 0.0, v_length_m_));
  if ((PointAt(uv_S) - p_W).norm() > tolerance_m) return std::nullopt;
  return uv_S;
}

}  // namespace swarmtwin
