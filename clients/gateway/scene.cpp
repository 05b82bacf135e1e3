#include "clients/gateway/scene.hpp"

#include "clients/cli/surface_svg.hpp"
#include "services/dds/topic_traits.hpp"

#include <algorithm>
#include <cmath>

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;
// The mesh follows the map's cells, but never with more than this many segments per side.
constexpr int kMaxSegments = 96;

json ColourMap() {
  json levels = json::array();
  for (int level = 0; level <= msg::TILE_MAX_LEVEL; ++level) {
    levels.push_back(cli::CertaintyColour(static_cast<double>(level) / msg::TILE_MAX_LEVEL));
  }
  return {{"levels", levels}, {"max_level", msg::TILE_MAX_LEVEL}, {"no_cell", msg::TILE_NO_CELL},
          {"no_cell_colour", "#d0d0d0"}};
}
}  // namespace

json SceneJson(const MissionSite* site) {
  json scene = {{"colour_map", ColourMap()}, {"surface", nullptr}};
  if (site == nullptr) return scene;
  const auto surface = BuildSurface(*site);
  const double u_len = surface->u_length_m();
  const double v_len = surface->v_length_m();
  const double cell = site->coverage.resolution_m;
  const int nu = std::clamp(static_cast<int>(std::ceil(u_len / cell)), 1, kMaxSegments);
  const int nv = std::clamp(static_cast<int>(std::ceil(v_len / cell)), 1, kMaxSegments);
  json positions = json::array();
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      const Eigen::Vector3d p = surface->PointAt(Uv(u_len * i / nu, v_len * j / nv));
      positions.push_back(p.x());
      positions.push_back(p.y());
      positions.push_back(p.z());
    }
  }
  json obstacles = json::array();
  for (const auto& o : site->obstacles) {
    obstacles.push_back({{"u_min_m", o.u_min_m}, {"u_max_m", o.u_max_m}, {"v_min_m", o.v_min_m}, {"v_max_m", o.v_max_m}});
  }
  json truth = json::array();
  for (const auto& uv : site->ground_truth_uv_S) {
    const Eigen::Vector3d p = surface->PointAt(uv);
    truth.push_back({{"uv", {uv.x(), uv.y()}}, {"p_W", {p.x(), p.y(), p.z()}}});
  }
  scene["name"] = site->name;
  scene["surface"] = {{"kind", surface->kind()},
                      {"radius_m", site->surface.radius_m},
                      {"u_length_m", u_len},
                      {"v_length_m", v_len},
                      {"wraps_u", surface->wraps_u()},
                      {"mesh", {{"segments_u", nu}, {"segments_v", nv}, {"positions_W", positions}}}};
  scene["obstacles"] = obstacles;
  scene["true_sources"] = truth;
  scene["cell_m"] = cell;
  scene["covered_threshold"] = site->coverage.covered_threshold;
  scene["coverage_threshold"] = site->completion_coverage;
  return scene;
}

}  // namespace swarmtwin::gateway
