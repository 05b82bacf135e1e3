#pragma once
/// The inspected surface: a developable 2.5D patch described by surface coordinates uv_S = (u, v) in
/// metres (u = arc length around the cylinder, v = axial position), embedded in the world frame W.
/// Both implementations are developable, so distances along the surface are Euclidean in (u, v)
/// (exact, not an approximation); a closed cylinder (arc length = 2πR) wraps around in u.
/// Obstacles are axis-aligned rectangles in (u, v): not inspectable, never entered.
/// Immutable after construction; thread-safe for concurrent reads.

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin {

using Uv = Eigen::Vector2d;  ///< surface coordinates (u, v) in metres

/// An axis-aligned rectangle in surface coordinates, closed on all sides.
struct RectUv {
  double u_min_m{0.0};
  double u_max_m{0.0};
  double v_min_m{0.0};
  double v_max_m{0.0};
  bool Contains(const Uv& uv_S) const;
  /// The point of the rectangle (boundary or interior) nearest to uv_S, in plain (u, v) metric.
  Uv NearestPoint(const Uv& uv_S) const;
  double area_m2() const { return (u_max_m - u_min_m) * (v_max_m - v_min_m); }
};

/// Position and orthonormal tangent frame of a surface point, world frame W, metres.
struct SurfaceFrame {
  Eigen::Vector3d p_W;        ///< the point
  Eigen::Vector3d normal_W;   ///< outward unit normal
  Eigen::Vector3d tangent_u_W;  ///< unit tangent along increasing u
  Eigen::Vector3d tangent_v_W;  ///< unit tangent along increasing v
};

class Surface {
 public:
  virtual ~Surface() = default;

  /// Extent of the patch: u in [0, u_length_m], v in [0, v_length_m].
  virtual double u_length_m() const = 0;
  virtual double v_length_m() const = 0;
  /// True for a closed cylinder: u wraps around and there is no wall at u = 0 or u = u_length.
  virtual bool wraps_u() const { return false; }
  virtual std::string kind() const = 0;  ///< "cylinder" or "plane"

  /// Embedding uv_S -> p_W. uv_S need not be inside the patch.
  virtual Eigen::Vector3d PointAt(const Uv& uv_S) const = 0;
  virtual SurfaceFrame FrameAt(const Uv& uv_S) const = 0;
  /// Inverse embedding: the surface coordinates of p_W if p_W lies within tolerance_m of the patch
  /// (including its boundary); std::nullopt otherwise (also for a non-finite p_W). The result is
  /// the patch point nearest p_W, so it is always inside the patch (u in [0, L) when u wraps).
  /// @throws swarmtwin::Error (kInvalidArgument) for a negative or non-finite tolerance_m.
  virtual std::optional<Uv> Project(const Eigen::Vector3d& p_W, double tolerance_m) const = 0;

  /// Distance along the surface between two points of the patch (exact geodesic; shortest way
  /// around for a wrapping cylinder).
  double Distance(const Uv& a_S, const Uv& b_S) const;
  /// b_S - a_S as a tangent vector in (u, v), taking the short way around when u wraps.
  Uv Displacement(const Uv& a_S, const Uv& b_S) const;
  /// Maps u into [0, u_length) when u wraps; identity otherwise.
  Uv Normalize(const Uv& uv_S) const;

  /// Inside the patch (boundary included); false for non-finite coordinates. When u wraps every
  /// finite u is inside.
  bool Contains(const Uv& uv_S) const;
  /// Inside the patch and not inside any obstacle.
  bool IsInspectable(const Uv& uv_S) const;
  /// Nearest point of the patch's walls (u = 0, u = u_length unless it wraps, v = 0, v = v_length).
  /// For a point outside the patch: the nearest point of the patch's boundary.
  Uv NearestWallPoint(const Uv& uv_S) const;
  /// Distance from uv_S to its nearest wall point.
  double WallDistance(const Uv& uv_S) const;
  /// How many obstacles the straight (u, v) segment from a_S to b_S (the short way round when u
  /// wraps) crosses, each counted once; touching an obstacle's boundary counts as crossing. With
  /// margin_m > 0 every obstacle is taken as grown by margin_m on each side (metres).
  int ObstaclesCrossed(const Uv& a_S, const Uv& b_S, double margin_m = 0.0) const;

  /// Adds an obstacle (a builder step: call before sharing the surface with readers).
  /// @throws swarmtwin::Error (kInvalidArgument) unless its bounds are finite, u_min < u_max,
  /// v_min < v_max, and it lies inside [0, u_length] x [0, v_length] (an obstacle across a closed
  /// cylinder's seam is given as two rectangles).
  void AddObstacle(const RectUv& obstacle);
  const std::vector<RectUv>& obstacles() const { return obstacles_; }
  double area_m2() const { return u_length_m() * v_length_m(); }
  /// Area minus the area of obstacles (obstacles are assumed not to overlap).
  double inspectable_area_m2() const;

 private:
  std::vector<RectUv> obstacles_;
};

/// A patch of a cylinder of radius radius_m around the world z axis. u = radius * angle, with angle
/// measured from the +x axis towards +y; v = z. Closed (wrapping) when arc_length = 2π radius.
class CylinderSurface final : public Surface {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) unless radius, arc and axial length are finite and
  /// positive and arc_length_m <= 2π radius_m (within 1e-9).
  CylinderSurface(double radius_m, double arc_length_m, double axial_length_m);
  double radius_m() const { return radius_m_; }
  double u_length_m() const override { return arc_length_m_; }
  double v_length_m() const override { return axial_length_m_; }
  bool wraps_u() const override { return wraps_; }
  std::string kind() const override { return "cylinder"; }
  Eigen::Vector3d PointAt(const Uv& uv_S) const override;
  SurfaceFrame FrameAt(const Uv& uv_S) const override;
  std::optional<Uv> Project(const Eigen::Vector3d& p_W, double tolerance_m) const override;

 private:
  double radius_m_;
  double arc_length_m_;
  double axial_length_m_;
  bool wraps_;
};

/// A flat rectangle in the world z = 0 plane: p_W = (u, v, 0), normal +z.
class PlaneSurface final : public Surface {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) unless both lengths are finite and positive.
  PlaneSurface(double u_length_m, double v_length_m);
  double u_length_m() const override { return u_length_m_; }
  double v_length_m() const override { return v_length_m_; }
  std::string kind() const override { return "plane"; }
  Eigen::Vector3d PointAt(const Uv& uv_S) const override;
  SurfaceFrame FrameAt(const Uv& uv_S) const override;
  std::optional<Uv> Project(const Eigen::Vector3d& p_W, double tolerance_m) const override;

 private:
  double u_length_m_;
  double v_length_m_;
};

}  // namespace swarmtwin
