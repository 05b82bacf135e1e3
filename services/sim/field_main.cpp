// swarmtwin-field: the shell solver's vibration field of a scenario's sources, written as a
// gridded field file (the format GriddedVibrationField reads) with its parameters in a header.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>

#include "services/common/command_line.hpp"
#include "services/common/error.hpp"
#include "services/sim/scenario.hpp"
#include "services/world/shell_field.hpp"

namespace swarmtwin {
namespace {

struct Options {
  std::string scenario_path;
  std::string out_path;
  std::optional<double> resolution_m;
  std::optional<double> cutoff_factor;
  std::string obstacles;
};

int Run(const Options& options) {
  const Scenario scenario = LoadScenarioFile(options.scenario_path);
  // A scenario of another field model still names the sources: solve them with the defaults
  // (the paper's steel shell) and the scenario's background.
  ShellFieldParams params = scenario.shell_field.value_or(ShellFieldParams{});
  if (!scenario.shell_field) params.background_mps2 = scenario.field.background_mps2;
  if (options.resolution_m) params.resolution_m = *options.resolution_m;
  if (options.cutoff_factor) params.series.cutoff_factor = *options.cutoff_factor;
  if (options.obstacles == "rigid") params.obstacles = ShellFieldParams::Obstacles::kRigid;
  if (options.obstacles == "none") params.obstacles = ShellFieldParams::Obstacles::kNone;
  std::vector<Uv> sources;
  for (const VibrationSource& source : scenario.field.sources) sources.push_back(source.uv_S);
  const auto surface = BuildSurface(scenario.site);

  const auto start = std::chrono::steady_clock::now();
  ShellPatchField field = SolveShellField(*surface, sources, params);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  field.header.push_back("scenario = " + scenario.site.name + " (" + options.scenario_path + ")");
  WriteGriddedFieldFile(options.out_path, field);
  std::printf(
      "%s: %d x %d nodes (du %.4g m, dv %.4g m), modes %d x %d, lowest natural frequency "
      "%.2f Hz, peak |w| %.4g mm, peak amplitude %.4g m/s^2, solved in %.3f s\n",
      options.out_path.c_str(), field.nu, field.nv, field.du_m, field.dv_m,
      field.solver.axial_modes, field.solver.circumferential_modes,
      field.solver.lowest_natural_frequency_hz, field.peak_displacement_m * 1e3,
      field.peak_amplitude_mps2, seconds);
  return 0;
}

}  // namespace
}  // namespace swarmtwin

int main(int argc, char** argv) {
  swarmtwin::Options options;
  CLI::App app{
      "Writes the shell solver's vibration field of a scenario's sources as a gridded "
      "field file"};
  app.add_option("--scenario", options.scenario_path, "scenario JSON (sources, surface, field)")
      ->required();
  app.add_option("--out", options.out_path, "the gridded field file to write")->required();
  app.add_option("--resolution-m", options.resolution_m, "grid spacing upper bound, m")
      ->check(CLI::Range(0.002, 1.0));
  app.add_option("--cutoff-factor", options.cutoff_factor,
                 "series cut-off in 1 / bending length (default 20)")
      ->check(CLI::Range(1.0, 100.0));
  app.add_option("--obstacles", options.obstacles,
                 "the surface's obstacles: rigid add-ons or not part of the structure")
      ->check(CLI::IsMember({"rigid", "none"}));
  if (const auto code = swarmtwin::ParseCommandLine(app, argc, argv)) return *code;
  try {
    return swarmtwin::Run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-field: %s\n", e.what());
    return swarmtwin::ExitCodeFor(e);
  }
}
