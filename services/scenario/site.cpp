#include "services/scenario/site.hpp"

#include "services/scenario/json_reader.hpp"

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace swarmtwin {
namespace {

using namespace scenario_json;

void ParseSurface(const Object& root, MissionSite& site) {
  const json* item = root.Find("surface");
  if (item == nullptr) return;
  const std::string kind_path = root.PathOf("surface") + "/kind";
  std::string kind = "cylinder";
  if (item->is_object() && item->contains("kind")) {
    if (!(*item)["kind"].is_string())
      Fail(kind_path, "expected \"cylinder\" or \"plane\", got " + Got((*item)["kind"]));
    kind = (*item)["kind"].get<std::string>();
  }
  SurfaceSpec& spec = site.surface;
  if (kind == "cylinder") {
    const Object surface(*item, root.PathOf("surface"),
                         {"kind", "radius_m", "arc_length_m", "axial_length_m"});
    spec.kind = kind;
    spec.radius_m = surface.Number("radius_m", spec.radius_m, Positive(1000.0));
    spec.u_length_m = surface.Number("arc_length_m", spec.u_length_m,
                                     Positive(2.0 * std::numbers::pi * spec.radius_m + 1e-9));
    spec.v_length_m = surface.Number("axial_length_m", spec.v_length_m, Positive(1000.0));
  } else if (kind == "plane") {
    const Object surface(*item, root.PathOf("surface"), {"kind", "u_length_m", "v_length_m"});
    spec.kind = kind;
    spec.u_length_m = surface.Number("u_length_m", spec.u_length_m, Positive(1000.0));
    spec.v_length_m = surface.Number("v_length_m", spec.v_length_m, Positive(1000.0));
  } else {
    Fail(kind_path, "expected \"cylinder\" or \"plane\", got " + Got((*item)["kind"]));
  }
}

void ParseObstacles(const Object& root, MissionSite& site) {
  const json* item = root.Find("obstacles");
  if (item == nullptr) return;
  const std::string path = root.PathOf("obstacles");
  const json& list = RequireArray(*item, path);
  const double u_length = site.surface.u_length_m;
  const double v_length = site.surface.v_length_m;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Object obstacle(list[i], path + "/" + std::to_string(i),
                          {"u_min_m", "u_max_m", "v_min_m", "v_max_m", "label"});
    for (const char* key : {"u_min_m", "u_max_m", "v_min_m", "v_max_m"}) {
      if (obstacle.Find(key) == nullptr) Fail(obstacle.PathOf(key), "missing (expected a number)");
    }
    (void)obstacle.String("label");
    RectUv rect;
    rect.u_min_m = obstacle.Number("u_min_m", 0.0, Range{0.0, u_length, false, true});
    rect.u_max_m = obstacle.Number("u_max_m", 0.0, Range{rect.u_min_m, u_length, true, false});
    rect.v_min_m = obstacle.Number("v_min_m", 0.0, Range{0.0, v_length, false, true});
    rect.v_max_m = obstacle.Number("v_max_m", 0.0, Range{rect.v_min_m, v_length, true, false});
    for (std::size_t j = 0; j < site.obstacles.size(); ++j) {
      const RectUv& other = site.obstacles[j];
      const bool overlap = rect.u_min_m < other.u_max_m && other.u_min_m < rect.u_max_m &&
                           rect.v_min_m < other.v_max_m && other.v_min_m < rect.v_max_m;
      if (overlap) Fail(obstacle.path(), "overlaps " + path + "/" + std::to_string(j));
    }
    site.obstacles.push_back(rect);
  }
}

// Only the positions: the field's keys of each source (peak, widths) are the simulator's.
void ParseSourcePositions(const Object& root, MissionSite& site) {
  const json* item = root.Find("sources");
  if (item == nullptr) return;
  const std::string path = root.PathOf("sources");
  const json& list = RequireArray(*item, path);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string source_path = path + "/" + std::to_string(i);
    if (!list[i].is_object()) Fail(source_path, "expected an object, got " + Got(list[i]));
    const auto uv = list[i].find("uv_m");
    if (uv == list[i].end()) Fail(source_path + "/uv_m", "missing (expected 2 numbers [u, v] in metres)");
    const Uv uv_S = ParsePair(*uv, source_path + "/uv_m");
    const SurfaceSpec& spec = site.surface;
    const bool on_patch = uv_S.x() >= 0.0 && uv_S.x() <= spec.u_length_m && uv_S.y() >= 0.0 &&
                          uv_S.y() <= spec.v_length_m;
    if (!on_patch) {
      Fail(source_path + "/uv_m", "expected a point of the patch [0, " +
                                      FormatNumber(spec.u_length_m) + "] x [0, " +
                                      FormatNumber(spec.v_length_m) + "], got " + Got(*uv));
    }
    for (std::size_t j = 0; j < site.obstacles.size(); ++j) {
      if (site.obstacles[j].Contains(uv_S)) {
        Fail(source_path + "/uv_m",
             "source " + UvText(uv_S) + " lies inside /obstacles/" + std::to_string(j));
      }
    }
    site.ground_truth_uv_S.push_back(uv_S);
  }
}

void ParseCoverage(const Object& root, MissionSite& site) {
  if (const json* item = root.Find("coverage")) {
    const Object coverage(*item, root.PathOf("coverage"),
                          {"resolution_m", "covered_threshold", "sensor_sigma_m",
                           "sensor_peak_certainty", "sensor_cutoff_sigmas"});
    CoverageMapParams& map = site.coverage;
    map.resolution_m = coverage.Number("resolution_m", map.resolution_m, Positive(10.0));
    map.covered_threshold =
        coverage.Number("covered_threshold", map.covered_threshold, Positive(1.0));
    map.sensor.sigma_m = coverage.Number("sensor_sigma_m", map.sensor.sigma_m, Positive(10.0));
    map.sensor.peak_certainty =
        coverage.Number("sensor_peak_certainty", map.sensor.peak_certainty, Positive(1.0));
    map.sensor.cutoff_sigmas =
        coverage.Number("sensor_cutoff_sigmas", map.sensor.cutoff_sigmas, Positive(10.0));
  }
}

// The one key of the controller's section that is the mission's, not the robots'.
void ParseCompletion(const Object& root, MissionSite& site) {
  const json* item = root.Find("controller");
  if (item == nullptr) return;
  const std::string path = root.PathOf("controller");
  if (!item->is_object()) Fail(path, "expected an object, got " + Got(*item));
  const auto threshold = item->find("coverage_threshold");
  if (threshold == item->end()) return;
  site.completion_coverage =
      Object::CheckNumber(*threshold, path + "/coverage_threshold", Positive(1.0));
}

}  // namespace

namespace scenario_json {
MissionSite ParseSiteDocument(const json& document) {
  const Object root(document, "", kScenarioKeys);
  MissionSite site;
  site.name = root.RequiredString("name");
  site.description = root.String("description").value_or("");
  ParseSurface(root, site);
  ParseObstacles(root, site);
  ParseSourcePositions(root, site);
  ParseCoverage(root, site);
  ParseCompletion(root, site);
  return site;
}
}  // namespace scenario_json

MissionSite ParseMissionSiteText(std::string_view text) {
  return ParseSiteDocument(ParseDocument(text));
}

std::string ReadScenarioFile(const std::string& path, const char* caller) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kNotFound,
                std::string(caller) + ": cannot read scenario file '" + path + "'");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

MissionSite LoadMissionSiteFile(const std::string& path) {
  const std::string text = ReadScenarioFile(path, "LoadMissionSiteFile");
  try {
    return ParseMissionSiteText(text);
  } catch (const Error& e) {
    throw Error(e.code(), path + ": " + e.what());
  }
}

std::unique_ptr<Surface> BuildSurface(const MissionSite& site) {
  std::unique_ptr<Surface> surface;
  if (site.surface.kind == "plane") {
    surface = std::make_unique<PlaneSurface>(site.surface.u_length_m, site.surface.v_length_m);
  } else {
    surface = std::make_unique<CylinderSurface>(site.surface.radius_m, site.surface.u_length_m,
                                                site.surface.v_length_m);
  }
  for (const RectUv& obstacle : site.obstacles) surface->AddObstacle(obstacle);
  return surface;
}

}  // namespace swarmtwin
