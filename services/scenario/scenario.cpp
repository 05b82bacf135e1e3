#include "services/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw Error(ErrorCode::kInvalidArgument,
              (path.empty() ? std::string("/") : path) + ": " + message);
}

std::string Got(const json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// An interval of allowed values, printed like "in (0, 1]".
struct Range {
  double min;
  double max;
  bool min_open;
  bool max_open;
  bool Contains(double x) const {
    return (min_open ? x > min : x >= min) && (max_open ? x < max : x <= max);
  }
  std::string Text() const {
    return std::string("in ") + (min_open ? "(" : "[") + FormatNumber(min) + ", " +
           FormatNumber(max) + (max_open ? ")" : "]");
  }
};

Range Closed(double min, double max) { return Range{min, max, false, false}; }
Range Positive(double max) { return Range{0.0, max, true, false}; }

/// A JSON object at a path that may contain only the given keys.
class Object {
 public:
  Object(const json& value, std::string path, std::initializer_list<const char*> allowed)
      : value_(value), path_(std::move(path)) {
    if (!value_.is_object()) Fail(path_, "expected an object, got " + Got(value_));
    for (const auto& [key, item] : value_.items()) {
      const bool known = std::any_of(allowed.begin(), allowed.end(),
                                     [&](const char* name) { return key == name; });
      if (!known) {
        std::string expected;
        for (const char* name : allowed)
          expected += (expected.empty() ? "" : ", ") + std::string(name);
        Fail(PathOf(key), "unknown key (expected one of: " + expected + ")");
      }
    }
  }

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& key) const { return path_ + "/" + key; }
  const json* Find(const char* key) const {
    const auto it = value_.find(key);
    return it == value_.end() ? nullptr : &*it;
  }

  double Number(const char* key, double fallback, const Range& range) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    return CheckNumber(*item, PathOf(key), range);
  }

  static double CheckNumber(const json& item, const std::string& path, const Range& range) {
    if (!item.is_number() || !range.Contains(item.get<double>())) {
      Fail(path, "expected a number " + range.Text() + ", got " + Got(item));
    }
    return item.get<double>();
  }

  std::int64_t Integer(const char* key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    const std::string expected =
        "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got ";
    if (!item->is_number_integer()) Fail(PathOf(key), expected + Got(*item));
    if (item->is_number_unsigned() &&
        item->get<std::uint64_t>() > static_cast<std::uint64_t>(max)) {
      Fail(PathOf(key), expected + Got(*item));
    }
    const auto value = item->get<std::int64_t>();
    if (value < min || value > max) Fail(PathOf(key), expected + Got(*item));
    return value;
  }

  std::uint64_t Unsigned(const char* key, std::uint64_t fallback) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    if (!item->is_number_unsigned()) {
      Fail(PathOf(key), "expected an integer in [0, 18446744073709551615], got " + Got(*item));
    }
    return item->get<std::uint64_t>();
  }

  bool Bool(const char* key, bool fallback) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    if (!item->is_boolean()) Fail(PathOf(key), "expected true or false, got " + Got(*item));
    return item->get<bool>();
  }

  std::optional<std::string> String(const char* key) const {
    const json* item = Find(key);
    if (item == nullptr) return std::nullopt;
    if (!item->is_string()) Fail(PathOf(key), "expected a string, got " + Got(*item));
    return item->get<std::string>();
  }

  std::string RequiredString(const char* key) const {
    std::optional<std::string> text = String(key);
    if (!text) Fail(PathOf(key), "missing (expected a string)");
    if (text->empty()) Fail(PathOf(key), "expected a non-empty string, got \"\"");
    return *text;
  }

 private:
  const json& value_;
  std::string path_;
};

Uv ParsePair(const json& item, const std::string& path) {
  if (!item.is_array() || item.size() != 2 || !item[0].is_number() || !item[1].is_number()) {
    Fail(path, "expected 2 numbers [u, v] in metres, got " + Got(item));
  }
  const Uv uv_S(item[0].get<double>(), item[1].get<double>());
  if (!uv_S.allFinite()) Fail(path, "expected 2 finite numbers, got " + Got(item));
  return uv_S;
}

const json& RequireArray(const json& item, const std::string& path) {
  if (!item.is_array()) Fail(path, "expected an array, got " + Got(item));
  return item;
}

std::string UvText(const Uv& uv_S) {
  return "[" + FormatNumber(uv_S.x()) + ", " + FormatNumber(uv_S.y()) + "]";
}

void ParseSurface(const Object& root, Scenario& scenario) {
  const json* item = root.Find("surface");
  if (item == nullptr) return;
  const std::string kind_path = root.PathOf("surface") + "/kind";
  std::string kind = "cylinder";
  if (item->is_object() && item->contains("kind")) {
    if (!(*item)["kind"].is_string())
      Fail(kind_path, "expected \"cylinder\" or \"plane\", got " + Got((*item)["kind"]));
    kind = (*item)["kind"].get<std::string>();
  }
  SurfaceSpec& spec = scenario.surface;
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

void ParseObstacles(const Object& root, Scenario& scenario) {
  const json* item = root.Find("obstacles");
  if (item == nullptr) return;
  const std::string path = root.PathOf("obstacles");
  const json& list = RequireArray(*item, path);
  const double u_length = scenario.surface.u_length_m;
  const double v_length = scenario.surface.v_length_m;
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
    for (std::size_t j = 0; j < scenario.obstacles.size(); ++j) {
      const RectUv& other = scenario.obstacles[j];
      const bool overlap = rect.u_min_m < other.u_max_m && other.u_min_m < rect.u_max_m &&
                           rect.v_min_m < other.v_max_m && other.v_min_m < rect.v_max_m;
      if (overlap) Fail(obstacle.path(), "overlaps " + path + "/" + std::to_string(j));
    }
    scenario.obstacles.push_back(rect);
  }
}

void ParseSources(const Object& root, Scenario& scenario) {
  const json* item = root.Find("sources");
  if (item == nullptr) return;
  const std::string path = root.PathOf("sources");
  const json& list = RequireArray(*item, path);
  const VibrationSource defaults;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Object source(list[i], path + "/" + std::to_string(i),
                        {"uv_m", "peak_mps2", "sigma_u_m", "sigma_v_m", "label"});
    (void)source.String("label");
    const json* uv = source.Find("uv_m");
    if (uv == nullptr) Fail(source.PathOf("uv_m"), "missing (expected 2 numbers [u, v] in metres)");
    VibrationSource parsed;
    parsed.uv_S = ParsePair(*uv, source.PathOf("uv_m"));
    const SurfaceSpec& spec = scenario.surface;
    const bool on_patch = parsed.uv_S.x() >= 0.0 && parsed.uv_S.x() <= spec.u_length_m &&
                          parsed.uv_S.y() >= 0.0 && parsed.uv_S.y() <= spec.v_length_m;
    if (!on_patch) {
      Fail(source.PathOf("uv_m"), "expected a point of the patch [0, " +
                                      FormatNumber(spec.u_length_m) + "] x [0, " +
                                      FormatNumber(spec.v_length_m) + "], got " + Got(*uv));
    }
    for (std::size_t j = 0; j < scenario.obstacles.size(); ++j) {
      if (scenario.obstacles[j].Contains(parsed.uv_S)) {
        Fail(source.PathOf("uv_m"),
             "source " + UvText(parsed.uv_S) + " lies inside /obstacles/" + std::to_string(j));
      }
    }
    parsed.peak_mps2 = source.Number("peak_mps2", defaults.peak_mps2, Positive(100.0));
    parsed.sigma_u_m = source.Number("sigma_u_m", defaults.sigma_u_m, Positive(100.0));
    parsed.sigma_v_m = source.Number("sigma_v_m", defaults.sigma_v_m, Positive(100.0));
    scenario.field.sources.push_back(parsed);
  }
}

void ParseField(const Object& root, const std::string& base_dir, Scenario& scenario) {
  const json* item = root.Find("field");
  if (item == nullptr) return;
  const Object field(*item, root.PathOf("field"),
                     {"model", "background_mps2", "obstacle_transmission", "grid_file"});
  const std::string model = field.String("model").value_or("gaussian");
  if (model != "gaussian" && model != "gridded") {
    Fail(field.PathOf("model"),
         "expected \"gaussian\" or \"gridded\", got " + Got(*field.Find("model")));
  }
  scenario.field.background_mps2 =
      field.Number("background_mps2", scenario.field.background_mps2, Closed(0.0, 100.0));
  scenario.field.obstacle_transmission =
      field.Number("obstacle_transmission", scenario.field.obstacle_transmission, Closed(0.0, 1.0));
  const std::optional<std::string> grid_file = field.String("grid_file");
  if (model == "gaussian" && grid_file) {
    Fail(field.PathOf("grid_file"), "only allowed with \"model\": \"gridded\"");
  }
  if (model == "gridded") {
    if (!grid_file || grid_file->empty()) {
      Fail(field.PathOf("grid_file"), "missing (expected the path of a gridded field file)");
    }
    std::filesystem::path file(*grid_file);
    if (file.is_relative() && !base_dir.empty()) file = std::filesystem::path(base_dir) / file;
    scenario.grid_field_path = file.lexically_normal().string();
  }
}

void ParseSensorAndCoverage(const Object& root, Scenario& scenario) {
  MissionConfig& config = scenario.config;
  if (const json* item = root.Find("sensor")) {
    const Object sensor(*item, root.PathOf("sensor"), {"noise_sigma_mps2"});
    config.sensor.noise_sigma_mps2 =
        sensor.Number("noise_sigma_mps2", config.sensor.noise_sigma_mps2, Closed(0.0, 100.0));
  }
  if (const json* item = root.Find("coverage")) {
    const Object coverage(*item, root.PathOf("coverage"),
                          {"resolution_m", "covered_threshold", "sensor_sigma_m",
                           "sensor_peak_certainty", "sensor_cutoff_sigmas"});
    CoverageMapParams& map = config.coverage;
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

void ParseRobots(const Object& root, Scenario& scenario) {
  MissionConfig& config = scenario.config;
  const json* item = root.Find("robots");
  if (item == nullptr) return;
  const Object robots(
      *item, root.PathOf("robots"),
      {"count", "seed", "start_uv_m", "start_clearance_m", "start_separation_m", "body"});
  MissionParams& mission = config.mission;
  mission.robot_count = static_cast<int>(robots.Integer("count", mission.robot_count, 1, 1000));
  mission.seed = robots.Unsigned("seed", mission.seed);
  mission.start_clearance_m =
      robots.Number("start_clearance_m", mission.start_clearance_m, Closed(0.0, 10.0));
  mission.start_separation_m =
      robots.Number("start_separation_m", mission.start_separation_m, Closed(0.0, 10.0));
  if (const json* starts = robots.Find("start_uv_m")) {
    const std::string path = robots.PathOf("start_uv_m");
    const json& list = RequireArray(*starts, path);
    if (static_cast<int>(list.size()) != mission.robot_count) {
      Fail(path, "expected one [u, v] per robot (" + std::to_string(mission.robot_count) +
                     "), got " + std::to_string(list.size()));
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      mission.start_uv_S.push_back(ParsePair(list[i], path + "/" + std::to_string(i)));
    }
  }
  if (const json* body_item = robots.Find("body")) {
    const Object body(*body_item, robots.PathOf("body"),
                      {"step_length_m", "max_turn_rad", "gait_cycle_s", "clearance_m"});
    BodyParams& params = config.body;
    params.step_length_m = body.Number("step_length_m", params.step_length_m, Positive(1.0));
    params.max_turn_rad =
        body.Number("max_turn_rad", params.max_turn_rad, Positive(std::numbers::pi));
    params.gait_cycle_s = body.Number("gait_cycle_s", params.gait_cycle_s, Positive(3600.0));
    params.clearance_m = body.Number("clearance_m", params.clearance_m, Closed(0.0, 1.0));
  }
}

void ParseRepulsion(const Object& collision, const char* key, RepulsionParams& params) {
  const json* item = collision.Find(key);
  if (item == nullptr) return;
  const Object kind(*item, collision.PathOf(key), {"weight", "threshold_m"});
  params.weight = kind.Number("weight", params.weight, Closed(0.0, 1.0));
  params.threshold_m = kind.Number("threshold_m", params.threshold_m, Positive(10.0));
}

void ParseController(const Object& root, Scenario& scenario) {
  ControllerParams& params = scenario.config.controller;
  const json* item = root.Find("controller");
  if (item == nullptr) return;
  const Object controller(
      *item, root.PathOf("controller"),
      {"levy", "cue", "pso", "niche", "confirmation", "exclusion_radius_m", "directed_walk",
       "collision_avoidance", "coverage_threshold", "wait_for_start", "strategy", "sweep"});
  if (const json* levy_item = controller.Find("levy")) {
    const Object levy(*levy_item, controller.PathOf("levy"),
                      {"exponent_mu", "min_length_m", "max_length_m"});
    params.levy.exponent_mu =
        levy.Number("exponent_mu", params.levy.exponent_mu, Range{1.0, 3.0, true, false});
    params.levy.min_length_m =
        levy.Number("min_length_m", params.levy.min_length_m, Positive(100.0));
    params.levy.max_length_m = levy.Number("max_length_m", params.levy.max_length_m,
                                           Range{params.levy.min_length_m, 1000.0, true, false});
  }
  if (const json* cue_item = controller.Find("cue")) {
    const Object cue(*cue_item, controller.PathOf("cue"),
                     {"k_sigma", "background_mps2", "noise_sigma_mps2"});
    params.cue.k_sigma = cue.Number("k_sigma", params.cue.k_sigma, Positive(1000.0));
    if (cue.Find("background_mps2") != nullptr) {
      params.cue.background_mps2 = cue.Number("background_mps2", 0.0, Closed(0.0, 100.0));
    }
    if (cue.Find("noise_sigma_mps2") != nullptr) {
      params.cue.noise_sigma_mps2 = cue.Number("noise_sigma_mps2", 0.0, Closed(0.0, 100.0));
    }
  }
  if (const json* pso_item = controller.Find("pso")) {
    const Object pso(*pso_item, controller.PathOf("pso"), {"inertia", "c1", "c2", "min_step_m"});
    params.pso.inertia = pso.Number("inertia", params.pso.inertia, Closed(0.0, 10.0));
    params.pso.c1 = pso.Number("c1", params.pso.c1, Closed(0.0, 10.0));
    params.pso.c2 = pso.Number("c2", params.pso.c2, Closed(0.0, 10.0));
    params.pso.min_step_m = pso.Number("min_step_m", params.pso.min_step_m,
                                       Closed(0.0, scenario.config.body.step_length_m));
  }
  if (const json* niche_item = controller.Find("niche")) {
    const Object niche(*niche_item, controller.PathOf("niche"),
                       {"recruit_retry_steps", "approach_timeout_steps",
                        "approach_arrival_radius_m", "max_pso_steps"});
    NicheParams& n = params.niche;
    n.recruit_retry_steps =
        static_cast<int>(niche.Integer("recruit_retry_steps", n.recruit_retry_steps, 1, 1000000));
    n.approach_timeout_steps = static_cast<int>(
        niche.Integer("approach_timeout_steps", n.approach_timeout_steps, 1, 1000000));
    n.approach_arrival_radius_m =
        niche.Number("approach_arrival_radius_m", n.approach_arrival_radius_m, Positive(10.0));
    n.max_pso_steps = static_cast<int>(niche.Integer("max_pso_steps", n.max_pso_steps, 1, 1000000));
  }
  if (const json* confirmation_item = controller.Find("confirmation")) {
    const Object confirmation(
        *confirmation_item, controller.PathOf("confirmation"),
        {"radius_m", "sectors", "probe_min_m", "probe_max_m", "improvement_margin_mps2",
         "lower_margin_mps2", "blocked_clearance_m"});
    ConfirmationParams& c = params.confirmation;
    PeakBracketParams& b = c.bracket;
    c.radius_m = confirmation.Number("radius_m", c.radius_m, Positive(10.0));
    b.sectors = static_cast<int>(confirmation.Integer("sectors", b.sectors, 3, 32));
    b.probe_min_m = confirmation.Number("probe_min_m", b.probe_min_m, Positive(10.0));
    b.probe_max_m =
        confirmation.Number("probe_max_m", b.probe_max_m, Range{b.probe_min_m, 100.0, true, false});
    b.improvement_margin_mps2 = confirmation.Number("improvement_margin_mps2",
                                                    b.improvement_margin_mps2, Closed(0.0, 100.0));
    b.lower_margin_mps2 =
        confirmation.Number("lower_margin_mps2", b.lower_margin_mps2, Closed(0.0, 100.0));
    b.blocked_clearance_m =
        confirmation.Number("blocked_clearance_m", b.blocked_clearance_m, Closed(0.0, 10.0));
  }
  params.exclusion_radius_m =
      controller.Number("exclusion_radius_m", params.exclusion_radius_m, Closed(0.0, 100.0));
  if (const json* dw_item = controller.Find("directed_walk")) {
    const Object dw(*dw_item, controller.PathOf("directed_walk"),
                    {"window_m", "stride_m", "candidate_windows", "odds_exponent",
                     "arrival_radius_m", "goal_clearance_m", "timeout_factor"});
    DirectedWalkParams& d = params.directed_walk;
    d.window_m = dw.Number("window_m", d.window_m, Positive(100.0));
    d.stride_m = dw.Number("stride_m", d.stride_m, Positive(100.0));
    d.candidate_windows = static_cast<std::size_t>(dw.Integer(
        "candidate_windows", static_cast<std::int64_t>(d.candidate_windows), 1, 1000000));
    d.odds_exponent = dw.Number("odds_exponent", d.odds_exponent, Positive(10.0));
    d.arrival_radius_m = dw.Number("arrival_radius_m", d.arrival_radius_m, Positive(10.0));
    d.goal_clearance_m = dw.Number("goal_clearance_m", d.goal_clearance_m, Closed(0.0, 10.0));
    d.timeout_factor = dw.Number("timeout_factor", d.timeout_factor, Positive(100.0));
  }
  if (const json* ca_item = controller.Find("collision_avoidance")) {
    const Object collision(*ca_item, controller.PathOf("collision_avoidance"),
                           {"wall", "obstacle", "robot"});
    ParseRepulsion(collision, "wall", params.collision.wall);
    ParseRepulsion(collision, "obstacle", params.collision.obstacle);
    ParseRepulsion(collision, "robot", params.collision.robot);
  }
  params.coverage_threshold =
      controller.Number("coverage_threshold", params.coverage_threshold, Positive(1.0));
  params.wait_for_start = controller.Bool("wait_for_start", params.wait_for_start);
  if (const std::optional<std::string> name = controller.String("strategy")) {
    const std::optional<Strategy> strategy = StrategyFromString(*name);
    if (!strategy) {
      Fail(controller.PathOf("strategy"),
           "expected one of " + std::string(kStrategyNames) + ", got \"" + *name + "\"");
    }
    params.strategy = *strategy;
  }
  if (const json* sweep_item = controller.Find("sweep")) {
    const Object sweep(*sweep_item, controller.PathOf("sweep"),
                       {"lane_spacing_m", "side_clearance_m", "end_clearance_m",
                        "right_of_way_distance_m", "max_wait_steps", "exclusion_radius_m",
                        "declared_exclusion_m", "recruit_delay_steps", "flank_band_m"});
    SweepParams& w = params.sweep;
    w.plan.lane_spacing_m = sweep.Number("lane_spacing_m", w.plan.lane_spacing_m, Positive(10.0));
    w.plan.side_clearance_m =
        sweep.Number("side_clearance_m", w.plan.side_clearance_m, Positive(10.0));
    w.plan.end_clearance_m = sweep.Number("end_clearance_m", w.plan.end_clearance_m, Positive(10.0));
    w.right_of_way.distance_m =
        sweep.Number("right_of_way_distance_m", w.right_of_way.distance_m, Positive(10.0));
    w.right_of_way.max_wait_steps = static_cast<int>(
        sweep.Integer("max_wait_steps", w.right_of_way.max_wait_steps, 0, 1000));
    w.exclusion_radius_m = sweep.Number("exclusion_radius_m", w.exclusion_radius_m, Positive(100.0));
    w.declared_exclusion_m =
        sweep.Number("declared_exclusion_m", w.declared_exclusion_m, Positive(100.0));
    w.recruit_delay_steps = static_cast<int>(
        sweep.Integer("recruit_delay_steps", w.recruit_delay_steps, 0, 1000000));
    w.flank_band_m = sweep.Number("flank_band_m", w.flank_band_m, Closed(0.0, 100.0));
  }
}

void ParseMission(const Object& root, Scenario& scenario) {
  MissionParams& mission = scenario.config.mission;
  const json* item = root.Find("mission");
  if (item == nullptr) return;
  const Object m(*item, root.PathOf("mission"),
                 {"time_limit_s", "real_time_factor", "coverage_record_period_s",
                  "track_every_ticks", "source_match_radius_m"});
  mission.time_limit_s = m.Number("time_limit_s", mission.time_limit_s, Positive(1e7));
  mission.real_time_factor =
      m.Number("real_time_factor", mission.real_time_factor, Closed(0.0, 1e6));
  mission.coverage_record_period_s =
      m.Number("coverage_record_period_s", mission.coverage_record_period_s, Positive(1e6));
  mission.track_every_ticks =
      static_cast<int>(m.Integer("track_every_ticks", mission.track_every_ticks, 1, 1000000000));
  mission.source_match_radius_m =
      m.Number("source_match_radius_m", mission.source_match_radius_m, Positive(100.0));
}

// Fills what the robots take from elsewhere in the file, then runs every params struct's own
// validation as a backstop (its message names the struct field).
void Finish(Scenario& scenario, bool cue_background_given, bool cue_noise_given) {
  MissionConfig& config = scenario.config;
  config.controller.motion = config.body.limits();
  if (!cue_background_given) config.controller.cue.background_mps2 = scenario.field.background_mps2;
  if (!cue_noise_given) config.controller.cue.noise_sigma_mps2 = config.sensor.noise_sigma_mps2;
  config.mission.ground_truth_uv_S.clear();
  for (const VibrationSource& source : scenario.field.sources) {
    config.mission.ground_truth_uv_S.push_back(source.uv_S);
  }
  config.body.Validate();
  config.controller.Validate();
  config.mission.Validate();
}

}  // namespace

Scenario ParseScenarioText(std::string_view text, const std::string& base_dir) {
  json document;
  try {
    document = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    Fail("/", std::string("invalid JSON: ") + e.what());
  }
  const Object root(document, "",
                    {"name", "description", "surface", "obstacles", "sources", "field", "sensor",
                     "coverage", "robots", "controller", "mission"});
  Scenario scenario;
  scenario.name = root.RequiredString("name");
  scenario.description = root.String("description").value_or("");
  ParseSurface(root, scenario);
  ParseObstacles(root, scenario);
  ParseSources(root, scenario);
  ParseField(root, base_dir, scenario);
  ParseSensorAndCoverage(root, scenario);
  ParseRobots(root, scenario);
  ParseController(root, scenario);
  ParseMission(root, scenario);
  bool cue_background_given = false;
  bool cue_noise_given = false;
  if (const json* controller = root.Find("controller"); controller && controller->contains("cue")) {
    cue_background_given = (*controller)["cue"].contains("background_mps2");
    cue_noise_given = (*controller)["cue"].contains("noise_sigma_mps2");
  }
  Finish(scenario, cue_background_given, cue_noise_given);
  return scenario;
}

Scenario LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kNotFound, "LoadScenarioFile: cannot read scenario file '" + path + "'");
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  try {
    return ParseScenarioText(text.str(), base_dir);
  } catch (const Error& e) {
    throw Error(e.code(), path + ": " + e.what());
  }
}

std::unique_ptr<Surface> BuildSurface(const Scenario& scenario) {
  std::unique_ptr<Surface> surface;
  if (scenario.surface.kind == "plane") {
    surface =
        std::make_unique<PlaneSurface>(scenario.surface.u_length_m, scenario.surface.v_length_m);
  } else {
    surface = std::make_unique<CylinderSurface>(
        scenario.surface.radius_m, scenario.surface.u_length_m, scenario.surface.v_length_m);
  }
  for (const RectUv& obstacle : scenario.obstacles) surface->AddObstacle(obstacle);
  return surface;
}

std::unique_ptr<VibrationField> BuildField(const Scenario& scenario, const Surface& surface) {
  if (scenario.grid_field_path) {
    return std::make_unique<GriddedVibrationField>(
        GriddedVibrationField::FromFile(*scenario.grid_field_path));
  }
  return std::make_unique<GaussianVibrationField>(surface, scenario.field);
}

}  // namespace swarmtwin
