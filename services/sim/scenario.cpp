#include "services/sim/scenario.hpp"

#include "services/common/error.hpp"
#include "services/scenario/json_reader.hpp"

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
  // coverage_threshold is the mission site's (site.cpp); Finish copies it.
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
                        "declared_exclusion_m", "recruit_delay_steps",
                        "explain_declared", "model_uncertainty", "joint_fit",
                        "joint_min_chi2_drop", "joint_max_shift_m", "revisit", "max_revisits", "split_peaks",
                        "refine_declarations", "refine_min_shift_m", "declare_fitted"});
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
    w.explain_declared = sweep.Bool("explain_declared", w.explain_declared);
    w.joint_fit = sweep.Bool("joint_fit", w.joint_fit);
    w.joint_min_chi2_drop = sweep.Number("joint_min_chi2_drop", w.joint_min_chi2_drop, Closed(0.0, 1e12));
    w.joint.max_shift_m = sweep.Number("joint_max_shift_m", w.joint.max_shift_m, Positive(100.0));
    w.revisit = sweep.Bool("revisit", w.revisit);
    w.split_peaks = sweep.Bool("split_peaks", w.split_peaks);
    w.refine_declarations = sweep.Bool("refine_declarations", w.refine_declarations);
    w.refine_min_shift_m = sweep.Number("refine_min_shift_m", w.refine_min_shift_m, Positive(10.0));
    w.declare_fitted = sweep.Bool("declare_fitted", w.declare_fitted);
    w.max_revisits = static_cast<int>(sweep.Integer("max_revisits", w.max_revisits, 0, 1000));
    w.declared_field.model_uncertainty =
        sweep.Number("model_uncertainty", w.declared_field.model_uncertainty, Closed(0.0, 100.0));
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
  config.controller.motion = config.body.limits();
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
