#pragma once
/// What the page needs to draw the mission besides the live topics: the surface (kind, size, a
/// vertex grid of its embedding in the world frame W), obstacles, the scenario's true sources,
/// and the certainty colour map of surface.svg (clients/cli/surface_svg.hpp) sampled at every
/// tile level, so the page colours cells exactly as the SVG does. Served as /api/scene.

#include "services/scenario/site.hpp"

#include <nlohmann/json.hpp>

namespace swarmtwin::gateway {

/// The scene of a mission site (surface from BuildSurface, so the mesh is the twin's own embedding).
/// Without a site: only the colour map and {"surface": null}; the page then draws the tiles
/// on a plane. @throws swarmtwin::Error as BuildSurface.
nlohmann::json SceneJson(const MissionSite* site);

}  // namespace swarmtwin::gateway
