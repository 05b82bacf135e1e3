#pragma once
/// Messages for Foxglove's own panels, built from what the twin published: a `foxglove.Grid` of
/// the unrolled certainty raster (frame "surface_uv": x = u, y = v, metres; FLOAT32 certainty in
/// [0, 1], NaN where there is no cell) and `foxglove.SceneUpdate`s in the world frame W
/// ("spacecraft"): each coverage tile as a triangle list coloured with surface.svg's colour map,
/// each robot as an arrow along its heading, each confirmed source as a sphere. JSON encoding
/// (bytes as base64), field names of @foxglove/schemas. Pure: no DDS.

#include "clients/gateway/channels.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace swarmtwin::gateway {

/// The surface embedding (u, v) [m] -> p_W [m]: the twin's own (Surface::PointAt).
using PointAtFn = std::function<std::array<double, 3>(double u_m, double v_m)>;

struct SceneStyle {
  PointAtFn point_at;                               ///< empty: the plane (u, v, 0)
  std::vector<std::array<double, 3>> level_rgb;     ///< colour of tile level 0..250, components in [0, 1]
};

/// RFC 4648 base64 of bytes.
std::string Base64(const std::string& bytes);

/// The whole raster from every tile (tiles may arrive in any order).
nlohmann::json GridMessage(const std::map<std::uint32_t, TileData>& tiles, std::uint64_t time_ns);
/// Entity "tile-<id>": two triangles per cell with a cell, coloured by its level.
nlohmann::json TileSceneUpdate(const TileData& tile, const SceneStyle& style, std::uint64_t time_ns);
/// Entity "robot-<id>": an arrow at p_W along the heading, grey when LOST. robot: the RobotState JSON.
nlohmann::json RobotSceneUpdate(const nlohmann::json& robot, const SceneStyle& style, std::uint64_t time_ns);
/// Entity "source-<id>": a red sphere of the source's uncertainty (at least 5 cm) at p_W.
nlohmann::json SourceSceneUpdate(const nlohmann::json& source, std::uint64_t time_ns);

}  // namespace swarmtwin::gateway
