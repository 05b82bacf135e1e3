// The shell field as the simulator sees it: patch sampling, the gridded file round trip, and the
// scenario's "shell" field model (strict keys, errors under the JSON path).
#include "services/world/shell_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "services/common/error.hpp"
#include "services/sim/scenario.hpp"

namespace swarmtwin {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(SWARMTWIN_SOURCE_DIR) + "/config/scenarios/" + name;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenarioText(text, "");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

ShellFieldParams Coarse() {
  ShellFieldParams params;
  params.resolution_m = 0.05;
  return params;
}

TEST(ShellField, PeaksAtTheSourceAndAddsTheBackground) {
  const CylinderSurface surface(4.0, 4.0, 4.0);
  ShellFieldParams params = Coarse();
  params.background_mps2 = 1e-5;
  const ShellPatchField field = SolveShellField(surface, {Uv(2.0, 2.0)}, params);
  const GriddedVibrationField gridded = ToGriddedField(field);
  const double omega2 = std::pow(2.0 * std::numbers::pi, 2);
  EXPECT_NEAR(field.peak_amplitude_mps2, 1e-5 + omega2 * field.peak_displacement_m, 1e-12);
  const double at_source = gridded.AmplitudeAt(Uv(2.0, 2.0));
  EXPECT_GT(at_source, 0.8 * field.peak_amplitude_mps2)
      << "the source is within a node of the peak";
  // Far around the shell only the background remains; far along the axis clearly more of it.
  EXPECT_NEAR(gridded.AmplitudeAt(Uv(0.0, 2.0)), 1e-5, 0.01 * field.peak_amplitude_mps2);
  EXPECT_GT(gridded.AmplitudeAt(Uv(2.0, 2.5)), gridded.AmplitudeAt(Uv(2.5, 2.0)));
}

TEST(ShellField, FileRoundTripsThroughTheGriddedReader) {
  const CylinderSurface surface(4.0, 4.0, 4.0);
  const ShellPatchField field = SolveShellField(surface, {Uv(2.0, 3.0), Uv(1.0, 1.0)}, Coarse());
  const std::string path =
      (std::filesystem::temp_directory_path() / "swarmtwin_shell_field_test.txt").string();
  WriteGriddedFieldFile(path, field);
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "# swarmtwin gridded vibration field: u_m v_m amplitude_mps2");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("# foundation_npm3 = 100000, frequency_hz = 1, load_n = 1"),
            std::string::npos);
  EXPECT_NE(text.find("# sources_uv_m = (2, 3) (1, 1)"), std::string::npos);
  const GriddedVibrationField read = GriddedVibrationField::FromFile(path);
  const GriddedVibrationField direct = ToGriddedField(field);
  for (const Uv& uv : {Uv(0.0, 0.0), Uv(2.0, 3.0), Uv(1.03, 0.97), Uv(3.9, 3.99), Uv(4.0, 4.0)}) {
    EXPECT_NEAR(read.AmplitudeAt(uv), direct.AmplitudeAt(uv), 1e-8 * field.peak_amplitude_mps2)
        << uv.transpose();
  }
  std::filesystem::remove(path);
}

TEST(ShellField, RejectsAPatchLongerThanTheShell) {
  const CylinderSurface surface(4.0, 4.0, 7.0);
  try {
    SolveShellField(surface, {Uv(1.0, 1.0)}, Coarse());
    FAIL() << "expected a throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit on the shell [0, 6] m"), std::string::npos)
        << e.what();
  }
  const PlaneSurface plane(4.0, 4.0);
  EXPECT_THROW(SolveShellField(plane, {Uv(1.0, 1.0)}, Coarse()), Error);
}

TEST(ShellScenario, ShellVariantsLoadAndBuildTheSolversField) {
  for (const char* name : {"scenario-1-shell.json", "scenario-2-shell.json"}) {
    const Scenario scenario = LoadScenarioFile(ScenarioPath(name));
    ASSERT_TRUE(scenario.shell_field.has_value()) << name;
    EXPECT_EQ(scenario.field.sources.size(), 3u);
    EXPECT_DOUBLE_EQ(scenario.shell_field->shell.thickness_m, 0.002);
    EXPECT_DOUBLE_EQ(scenario.shell_field->axial_offset_m, 1.0);
    EXPECT_DOUBLE_EQ(scenario.shell_field->background_mps2, 2e-5);
    EXPECT_EQ(scenario.shell_field->obstacles, ShellFieldParams::Obstacles::kRigid);
    const auto surface = BuildSurface(scenario.site);
    const auto field = BuildField(scenario, *surface);
    // Each source stands out of the background by more than 10x the background.
    for (const VibrationSource& source : scenario.field.sources) {
      EXPECT_GT(field->AmplitudeAt(source.uv_S), 10.0 * 2e-5)
          << name << " " << source.uv_S.transpose();
    }
  }
}

TEST(ShellScenario, ShellKeysAreStrict) {
  EXPECT_EQ(
      ErrorOf(R"({"name": "x", "field": {"model": "shell", "shell": {"thicknes_m": 0.002}}})"),
      "/field/shell/thicknes_m: unknown key (expected one of: length_m, axial_offset_m, "
      "arc_offset_m, thickness_m, youngs_modulus_pa, poisson_ratio, density_kgpm3, "
      "foundation_npm3, load_n, frequency_hz, resolution_m, cutoff_factor, obstacles)");
  EXPECT_EQ(
      ErrorOf(R"({"name": "x", "field": {"model": "shell", "shell": {"obstacles": "soft"}}})"),
      "/field/shell/obstacles: expected \"rigid\" or \"none\", got \"soft\"");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "field": {"model": "gaussian", "shell": {}}})"),
            "/field/shell: only allowed with \"model\": \"shell\"");
  EXPECT_EQ(
      ErrorOf(R"({"name": "x", "field": {"model": "shell", "shell": {"poisson_ratio": 0.5}}})"),
      "/field/shell/poisson_ratio: expected a number in (-1, 0.5), got 0.5");
  EXPECT_EQ(
      ErrorOf(R"({"name": "x", "field": {"model": "shell", "shell": {"length_m": 3}}})"),
      "/field/shell: the patch (axial length 4 m from axial_offset_m -0.5) does not fit on the "
      "shell of length_m 3");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "surface": {"kind": "plane"}, "field": {"model": "shell"}})"),
            "/field/model: \"shell\" needs a cylinder surface, got \"plane\"");
  const std::string resonance =
      ErrorOf(R"({"name": "x", "field": {"model": "shell", "shell": {"frequency_hz": 50}}})");
  EXPECT_EQ(
      resonance.rfind("/field/shell: ShellSolver: frequency_hz = 50 is at or above the lowest "
                      "natural frequency",
                      0),
      0u)
      << resonance;
}

}  // namespace
}  // namespace swarmtwin
