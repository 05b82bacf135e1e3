#include "services/sim/scenario.hpp"

#include "services/common/error.hpp"
#include "services/controller/parameters.hpp"
#include "services/scenario/json_reader.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>

namespace swarmtwin {
namespace {

using namespace scenario_json;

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
    VibrationSource parsed;
    parsed.uv_S = scenario.site.ground_truth_uv_S.at(i);  // checked by the site's parser
    parsed.peak_mps2 = source.Number("peak_mps2", defaults.peak_mps2, Positive(100.0));
    parsed.sigma_u_m = source.Number("sigma_u_m", defaults.sigma_u_m, Positive(100.0));
    parsed.sigma_v_m = source.Number("sigma_v_m", defaults.sigma_v_m, Positive(100.0));
    scenario.field.sources.push_back(parsed);
  }
}

ShellFieldParams ParseShellField(const Object& field, const Scenario& scenario);  // at the end

void ParseField(const Object& root, const std::string& base_dir, Scenario& scenario) {
  const json* item = root.Find("field");
  if (item == nullptr) return;
  const Object field(*item, root.PathOf("field"),
                     {"model", "background_mps2", "obstacle_transmission", "grid_file", "shell"});
  const std::string model = field.String("model").value_or("gaussian");
  if (model != "gaussian" && model != "gridded" && model != "shell") {
    Fail(field.PathOf("model"),
         "expected \"gaussian\", \"gridded\" or \"shell\", got " + Got(*field.Find("model")));
  }
  scenario.field.background_mps2 =
      field.Number("background_mps2", scenario.field.background_mps2, Closed(0.0, 100.0));
  scenario.field.obstacle_transmission =
      field.Number("obstacle_transmission", scenario.field.obstacle_transmission, Closed(0.0, 1.0));
  const std::optional<std::string> grid_file = field.String("grid_file");
  if (model != "gridded" && grid_file) {
    Fail(field.PathOf("grid_file"), "only allowed with \"model\": \"gridded\"");
  }
  if (model != "shell" && field.Find("shell") != nullptr) {
    Fail(field.PathOf("shell"), "only allowed with \"model\": \"shell\"");
  }
  if (model == "shell") scenario.shell_field = ParseShellField(field, scenario);
  if (model == "gridded") {
    if (!grid_file || grid_file->empty()) {
      Fail(field.PathOf("grid_file"), "missing (expected the path of a gridded field file)");
    }
    std::filesystem::path file(*grid_file);
    if (file.is_relative() && !base_dir.empty()) file = std::filesystem::path(base_dir) / file;
    scenario.grid_field_path = file.lexically_normal().string();
  }
}

void ParseSensor(const Object& root, Scenario& scenario) {
  MissionConfig& config = scenario.config;
  if (const json* item = root.Find("sensor")) {
    const Object sensor(*item, root.PathOf("sensor"), {"noise_sigma_mps2"});
    config.sensor.noise_sigma_mps2 =
        sensor.Number("noise_sigma_mps2", config.sensor.noise_sigma_mps2, Closed(0.0, 100.0));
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

// The rows of the controller's parameter table (services/controller/parameters.hpp) in the object
// at prefix: a key "a.b" is "b" in the object "a", and an object holds only the table's names
// under its prefix. Integer rows have closed ranges.
void ReadParameters(const Object& object, const std::string& prefix, ControllerParams& params) {
  for (const ControllerParameter& parameter : ControllerParameters()) {
    if (!parameter.key.starts_with(prefix)) continue;
    const std::string name(parameter.key.substr(prefix.size()));
    if (name.find('.') != std::string::npos || object.Find(name.c_str()) == nullptr) continue;
    const double current = parameter.get(params);
    const Range& range = parameter.range;
    switch (parameter.kind) {
      case ParameterKind::kNumber:
        parameter.set(params, object.Number(name.c_str(), current, range));
        break;
      case ParameterKind::kInteger:
        parameter.set(params, static_cast<double>(object.Integer(
                                  name.c_str(), static_cast<std::int64_t>(current),
                                  static_cast<std::int64_t>(range.min), static_cast<std::int64_t>(range.max))));
        break;
      case ParameterKind::kBool:
        parameter.set(params, object.Bool(name.c_str(), current != 0.0) ? 1.0 : 0.0);
        break;
    }
  }
  for (const std::string& name : ControllerParameterNamesUnder(prefix)) {
    const std::string nested_prefix = prefix + name + ".";
    const std::vector<std::string> names = ControllerParameterNamesUnder(nested_prefix);
    const json* item = object.Find(name.c_str());
    if (names.empty() || item == nullptr) continue;  // a value (read above), or not given
    ReadParameters(Object(*item, object.PathOf(name), names), nested_prefix, params);
  }
}

// "controller": the parameter table's rows, the strategy's name and coverage_threshold (the
// mission site's: Finish copies it). A bound that another value sets (levy.max_length_m above
// levy.min_length_m, pso.min_step_m within the body's step) is checked once every value is read.
void ParseController(const Object& root, Scenario& scenario) {
  ControllerParams& params = scenario.config.controller;
  params.motion = scenario.config.body.limits();
  const json* item = root.Find("controller");
  if (item == nullptr) return;
  std::vector<std::string> names = ControllerParameterNamesUnder("");
  names.insert(names.end(), {"strategy", "coverage_threshold"});
  const Object controller(*item, root.PathOf("controller"), names);
  ReadParameters(controller, "", params);
  for (const ControllerParameter& parameter : ControllerParameters()) {
    if (const std::string problem = parameter.Check(params); !problem.empty()) {
      std::string path = root.PathOf("controller") + "/" + std::string(parameter.key);
      std::replace(path.begin(), path.end(), '.', '/');
      Fail(path, problem);
    }
  }
  if (const std::optional<std::string> name = controller.String("strategy")) {
    const std::optional<Strategy> strategy = StrategyFromString(*name);
    if (!strategy) {
      Fail(controller.PathOf("strategy"),
           "expected one of " + std::string(kStrategyNames) + ", got \"" + *name + "\"");
    }
    params.strategy = *strategy;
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
  config.coverage = scenario.site.coverage;
  config.controller.coverage_threshold = scenario.site.completion_coverage;
  if (!cue_background_given) config.controller.cue.background_mps2 = scenario.field.background_mps2;
  if (!cue_noise_given) config.controller.cue.noise_sigma_mps2 = config.sensor.noise_sigma_mps2;
  config.mission.ground_truth_uv_S = scenario.site.ground_truth_uv_S;
  config.body.Validate();
  config.controller.Validate();
  config.mission.Validate();
}

}  // namespace

Scenario ParseScenarioText(std::string_view text, const std::string& base_dir) {
  const json document = ParseDocument(text);
  Scenario scenario;
  scenario.site = ParseSiteDocument(document);
  const Object root(document, "", kScenarioKeys);
  ParseSources(root, scenario);
  ParseField(root, base_dir, scenario);
  ParseSensor(root, scenario);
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
  const std::string text = ReadScenarioFile(path, "LoadScenarioFile");
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  try {
    return ParseScenarioText(text, base_dir);
  } catch (const Error& e) {
    throw Error(e.code(), path + ": " + e.what());
  }
}

std::unique_ptr<VibrationField> BuildField(const Scenario& scenario, const Surface& surface) {
  if (scenario.shell_field) {
    std::vector<Uv> sources;
    for (const VibrationSource& source : scenario.field.sources) sources.push_back(source.uv_S);
    return std::make_unique<GriddedVibrationField>(
        ToGriddedField(SolveShellField(surface, sources, *scenario.shell_field)));
  }
  if (scenario.grid_field_path) {
    return std::make_unique<GriddedVibrationField>(
        GriddedVibrationField::FromFile(*scenario.grid_field_path));
  }
  return std::make_unique<GaussianVibrationField>(surface, scenario.field);
}

// ----------------------------------------------------------------------------------------------
// field.model "shell": the physical parameters of services/world/shell_field.hpp.

namespace {

ShellFieldParams ParseShellField(const Object& field, const Scenario& scenario) {
  ShellFieldParams params;
  params.background_mps2 = scenario.field.background_mps2;
  const std::string path = field.PathOf("shell");
  if (scenario.site.surface.kind != "cylinder") {
    Fail(field.PathOf("model"), "\"shell\" needs a cylinder surface, got \"" +
                                    scenario.site.surface.kind + "\"");
  }
  if (const json* item = field.Find("shell")) {
    const Object shell(*item, path,
                       {"length_m", "axial_offset_m", "arc_offset_m", "thickness_m",
                        "youngs_modulus_pa", "poisson_ratio", "density_kgpm3", "foundation_npm3",
                        "load_n", "frequency_hz", "resolution_m", "cutoff_factor", "obstacles"});
    ShellParams& s = params.shell;
    s.length_m = shell.Number("length_m", s.length_m, Positive(1000.0));
    const double centred_m = 0.5 * (s.length_m - scenario.site.surface.v_length_m);
    params.axial_offset_m = shell.Number("axial_offset_m", centred_m, Closed(0.0, 1000.0));
    params.arc_offset_m = shell.Number("arc_offset_m", params.arc_offset_m, Closed(0.0, 1e4));
    s.thickness_m = shell.Number("thickness_m", s.thickness_m, Positive(1.0));
    s.youngs_modulus_pa = shell.Number("youngs_modulus_pa", s.youngs_modulus_pa, Positive(1e13));
    s.poisson_ratio = shell.Number("poisson_ratio", s.poisson_ratio, Range{-1.0, 0.5, true, true});
    s.density_kgpm3 = shell.Number("density_kgpm3", s.density_kgpm3, Positive(1e5));
    s.foundation_npm3 = shell.Number("foundation_npm3", s.foundation_npm3, Closed(0.0, 1e12));
    params.load_n = shell.Number("load_n", params.load_n, Positive(1e6));
    s.frequency_hz = shell.Number("frequency_hz", s.frequency_hz, Closed(0.0, 1e5));
    params.resolution_m = shell.Number("resolution_m", params.resolution_m, Closed(0.002, 1.0));
    params.series.cutoff_factor =
        shell.Number("cutoff_factor", params.series.cutoff_factor, Closed(1.0, 100.0));
    const std::string obstacles = shell.String("obstacles").value_or("rigid");
    if (obstacles != "rigid" && obstacles != "none") {
      Fail(shell.PathOf("obstacles"), "expected \"rigid\" or \"none\", got " +
                                          Got(*shell.Find("obstacles")));
    }
    params.obstacles = obstacles == "rigid" ? ShellFieldParams::Obstacles::kRigid
                                            : ShellFieldParams::Obstacles::kNone;
  }
  if (params.axial_offset_m < 0.0 ||
      params.axial_offset_m + scenario.site.surface.v_length_m > params.shell.length_m + 1e-9) {
    Fail(path, "the patch (axial length " + FormatNumber(scenario.site.surface.v_length_m) +
                   " m from axial_offset_m " + FormatNumber(params.axial_offset_m) +
                   ") does not fit on the shell of length_m " +
                   FormatNumber(params.shell.length_m));
  }
  // The rest (a frequency at or above the first resonance, sources on an end) is the solver's
  // to say; it is said here, under the JSON path, rather than when the field is built.
  ShellParams check = params.shell;
  check.radius_m = scenario.site.surface.radius_m;
  try {
    const ShellSolver solver(check, params.series);
  } catch (const Error& e) {
    Fail(path, e.what());
  }
  return params;
}

}  // namespace

}  // namespace swarmtwin
