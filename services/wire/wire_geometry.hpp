#pragma once
/// Geometry between the wire types and Eigen: world points (msg::Vec3 <-> Eigen::Vector3d) and
/// surface coordinates (msg::SurfacePoint <-> Uv, msg::SurfaceRect <-> RectUv). Shared by every
/// service's conversions file.

#include "services/dds/topic_traits.hpp"
#include "services/geometry/surface.hpp"

namespace swarmtwin::wire {

msg::Vec3 ToMsg(const Eigen::Vector3d& p_W);
Eigen::Vector3d FromMsg(const msg::Vec3& p_W);
msg::SurfacePoint ToMsg(const Uv& uv_S);
Uv FromMsg(const msg::SurfacePoint& uv_S);
msg::SurfaceRect ToMsg(const RectUv& rect);
RectUv FromMsg(const msg::SurfaceRect& rect);

}  // namespace swarmtwin::wire
