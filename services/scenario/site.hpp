#pragma once
/// The mission site: what every part of a mission agrees on about the place, read from the
/// scenario file — the surface, its obstacles, the coverage map's parameters, the coverage at which
/// the mission is complete, and the scenario's source positions (for evaluating what the robots
/// found; empty when a real mission has none). The twin and the clients need only this part; the
/// simulator's part (field, robots, controller, mission limits) is scenario.hpp.
/// Strict like the rest of the loader: errors start with the JSON path. No nlohmann in this header.

#include "services/coverage/coverage_map.hpp"
#include "services/geometry/surface.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin {

struct SurfaceSpec {
  std::string kind{"cylinder"};  ///< "cylinder" or "plane"
  double radius_m{4.0};          ///< cylinder only
  double u_length_m{4.0};        ///< arc length (cylinder) or width (plane)
  double v_length_m{4.0};        ///< axial length (cylinder) or height (plane)
};

struct MissionSite {
  std::string name;
  std::string description;
  SurfaceSpec surface;
  std::vector<RectUv> obstacles;
  CoverageMapParams coverage;
  /// Covered fraction at which the mission is complete (key /controller/coverage_threshold: the
  /// robots stop there, and the twin declares the mission COMPLETE there).
  double completion_coverage{0.8};
  /// The scenario's source positions (/sources/*/uv_m), surface coordinates in metres.
  std::vector<Uv> ground_truth_uv_S;
};

/// Parses the site out of a scenario document; the simulator's keys are not looked at (their
/// parser, ParseScenarioText, checks them), but unknown top-level keys are errors.
/// @throws swarmtwin::Error (kInvalidArgument) with a message starting with the JSON path.
MissionSite ParseMissionSiteText(std::string_view text);

/// Reads and parses a scenario file's site.
/// @throws swarmtwin::Error (kNotFound) if the file cannot be read; otherwise as
/// ParseMissionSiteText, with the message prefixed by the file path.
MissionSite LoadMissionSiteFile(const std::string& path);

/// The site's surface with its obstacles.
std::unique_ptr<Surface> BuildSurface(const MissionSite& site);

/// The whole text of a scenario file. @throws swarmtwin::Error (kNotFound) "<caller>: cannot read
/// scenario file '<path>'".
std::string ReadScenarioFile(const std::string& path, const char* caller);

}  // namespace swarmtwin
