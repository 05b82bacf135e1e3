#include "services/wire/wire_geometry.hpp"

namespace swarmtwin::wire {

msg::Vec3 ToMsg(const Eigen::Vector3d& p_W) {
  msg::Vec3 out;
  out.x(p_W.x());
  out.y(p_W.y());
  out.z(p_W.z());
  return out;
}

Eigen::Vector3d FromMsg(const msg::Vec3& p_W) { return {p_W.x(), p_W.y(), p_W.z()}; }

msg::SurfacePoint ToMsg(const Uv& uv_S) {
  msg::SurfacePoint out;
  out.u_m(uv_S.x());
  out.v_m(uv_S.y());
  return out;
}

Uv FromMsg(const msg::SurfacePoint& uv_S) { return {uv_S.u_m(), uv_S.v_m()}; }

msg::SurfaceRect ToMsg(const RectUv& rect) {
  msg::SurfaceRect out;
  out.u_min_m(rect.u_min_m);
  out.u_max_m(rect.u_max_m);
  out.v_min_m(rect.v_min_m);
  out.v_max_m(rect.v_max_m);
  return out;
}

RectUv FromMsg(const msg::SurfaceRect& rect) {
  return {.u_min_m = rect.u_min_m(), .u_max_m = rect.u_max_m(), .v_min_m = rect.v_min_m(),
          .v_max_m = rect.v_max_m()};
}

}  // namespace swarmtwin::wire
