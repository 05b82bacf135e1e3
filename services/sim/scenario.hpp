#pragma once
/// Scenario files, the simulator's view: the strict JSON description of a mission (the site of
/// site.hpp, plus field, sensor, robots, controller and mission limits). Unknown keys, wrong
/// types and out-of-range values are errors whose message starts with the JSON path, e.g.
/// `/robots/count: expected an integer in [1, 1000], got 0`. Every key but `name` is optional and
/// defaults to the value documented on the params struct it fills. See README.md for the keys.
/// JSON stays inside this component: nothing in this header names nlohmann.

#include "services/scenario/site.hpp"
#include "services/sim/mission.hpp"
#include "services/world/shell_field.hpp"
#include "services/world/vibration_field.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin {

/// A loaded scenario: the mission site (shared with the twin and the clients) and what only the
/// simulator needs. config.mission.ground_truth_uv_S and config.coverage are the site's, the
/// controller's completion threshold is the site's completion_coverage, its cue background and
/// noise the field's and sensor's (unless overridden), its motion limits the body's.
struct Scenario {
  MissionSite site;
  GaussianFieldParams field;                   ///< sources = ground truth (model "gaussian")
  std::optional<std::string> grid_field_path;  ///< model "gridded": resolved file path
  std::optional<ShellFieldParams> shell_field;  ///< model "shell": solved at BuildField
  MissionConfig config;
};

/// Parses a scenario document. Relative file paths in it are resolved against base_dir.
/// @throws swarmtwin::Error (kInvalidArgument) with a message starting with the JSON path
/// ("/" for the document itself, e.g. for a syntax error).
Scenario ParseScenarioText(std::string_view text, const std::string& base_dir);

/// Reads and parses a scenario file; relative paths inside resolve against the file's folder.
/// @throws swarmtwin::Error (kNotFound) if the file cannot be read; otherwise as
/// ParseScenarioText, with the message prefixed by the file path.
Scenario LoadScenarioFile(const std::string& path);

/// The scenario's vibration field on `surface` (which must outlive it): the Gaussian model, the
/// gridded file, or the shell solver's field of the sources (model "shell").
/// @throws swarmtwin::Error as GriddedVibrationField::FromFile or SolveShellField.
std::unique_ptr<VibrationField> BuildField(const Scenario& scenario, const Surface& surface);

}  // namespace swarmtwin
