#include "services/sim/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "services/common/error.hpp"
#include "services/controller/parameters.hpp"

namespace swarmtwin {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(SWARMTWIN_SOURCE_DIR) + "/config/scenarios/" + name;
}

// Parses text and returns the error message (fails the test if it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParseScenarioText(text, "");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    return e.what();
  }
  ADD_FAILURE() << "expected an Error for " << text;
  return "";
}

TEST(ScenarioTest, LoadsScenarioOneWithThePapersSetup) {
  const Scenario scenario = LoadScenarioFile(ScenarioPath("scenario-1.json"));
  EXPECT_EQ(scenario.site.name, "scenario-1");
  EXPECT_EQ(scenario.site.surface.kind, "cylinder");
  EXPECT_DOUBLE_EQ(scenario.site.surface.radius_m, 4.0);
  EXPECT_DOUBLE_EQ(scenario.site.surface.u_length_m, 4.0);
  EXPECT_DOUBLE_EQ(scenario.site.surface.v_length_m, 4.0);
  EXPECT_TRUE(scenario.site.obstacles.empty());
  ASSERT_EQ(scenario.field.sources.size(), 3u);
  EXPECT_EQ(scenario.field.sources[0].uv_S, Uv(2.0, 3.0));
  EXPECT_EQ(scenario.field.sources[1].uv_S, Uv(1.0, 1.0));
  EXPECT_EQ(scenario.field.sources[2].uv_S, Uv(3.5, 0.5));
  ASSERT_EQ(scenario.config.mission.ground_truth_uv_S.size(), 3u);
  EXPECT_EQ(scenario.config.mission.ground_truth_uv_S[2], Uv(3.5, 0.5));
  EXPECT_EQ(scenario.config.mission.robot_count, 8);
  EXPECT_DOUBLE_EQ(scenario.config.controller.coverage_threshold, 0.8);
  EXPECT_DOUBLE_EQ(scenario.config.controller.pso.inertia, 0.15);
  // The robots' calibration and kinematics come from the field, sensor and body.
  EXPECT_DOUBLE_EQ(scenario.config.controller.cue.background_mps2, scenario.field.background_mps2);
  EXPECT_DOUBLE_EQ(scenario.config.controller.cue.noise_sigma_mps2,
                   scenario.config.sensor.noise_sigma_mps2);
  EXPECT_DOUBLE_EQ(scenario.config.controller.motion.max_turn_rad, 0.8);
  const auto surface = BuildSurface(scenario.site);
  EXPECT_EQ(surface->kind(), "cylinder");
  const auto field = BuildField(scenario, *surface);
  EXPECT_GT(field->AmplitudeAt(Uv(2.0, 3.0)), 4e-4);
}

TEST(ScenarioTest, LoadsScenarioTwoWithThreeObstaclesClearOfTheSources) {
  const Scenario scenario = LoadScenarioFile(ScenarioPath("scenario-2.json"));
  ASSERT_EQ(scenario.site.obstacles.size(), 3u);
  const auto surface = BuildSurface(scenario.site);
  EXPECT_EQ(surface->obstacles().size(), 3u);
  for (const VibrationSource& source : scenario.field.sources) {
    for (const RectUv& obstacle : scenario.site.obstacles) {
      EXPECT_GE((obstacle.NearestPoint(source.uv_S) - source.uv_S).norm(), 0.7);
    }
  }
}

TEST(ScenarioTest, LoadsTheShortScenario) {
  const Scenario scenario = LoadScenarioFile(ScenarioPath("scenario-1-short.json"));
  EXPECT_EQ(scenario.config.mission.robot_count, 4);
  EXPECT_DOUBLE_EQ(scenario.site.surface.u_length_m, 2.0);
  EXPECT_EQ(scenario.field.sources.size(), 2u);
}

TEST(ScenarioTest, OutOfRangeValueNamesThePath) {
  EXPECT_EQ(ErrorOf(R"({"name": "x", "robots": {"count": 0}})"),
            "/robots/count: expected an integer in [1, 1000], got 0");
}

TEST(ScenarioTest, WrongTypeNamesThePath) {
  EXPECT_EQ(ErrorOf(R"({"name": "x", "surface": {"radius_m": "4"}})"),
            "/surface/radius_m: expected a number in (0, 1000], got \"4\"");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "robots": {"count": 2.5}})"),
            "/robots/count: expected an integer in [1, 1000], got 2.5");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"wait_for_start": 1}})"),
            "/controller/wait_for_start: expected true or false, got 1");
}

TEST(ScenarioTest, StrategyDefaultsToThePapersAndAcceptsTheSweep) {
  EXPECT_EQ(ParseScenarioText(R"({"name": "x"})", "").config.controller.strategy, Strategy::kPaper);
  const Scenario sweep = ParseScenarioText(
      R"({"name": "x", "controller": {"strategy": "sweep", "sweep": {"lane_spacing_m": 0.2}}})", "");
  EXPECT_EQ(sweep.config.controller.strategy, Strategy::kSweep);
  EXPECT_EQ(sweep.config.controller.sweep.plan.lane_spacing_m, 0.2);
}

TEST(ScenarioTest, UnknownStrategyNamesThePathAndTheValidNames) {
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"strategy": "spiral"}})"),
            "/controller/strategy: expected one of \"paper\", \"sweep\", got \"spiral\"");
  // The flank check was measured and replaced by the joint fit (EXPERIMENTS.md §4): its keys are
  // gone.
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"sweep": {"flank_check": true}}})")
                .rfind("/controller/sweep/flank_check: unknown key", 0),
            0u);
  const Scenario joint = ParseScenarioText(
      R"({"name": "x", "controller": {"sweep": {"joint_fit": true, "joint_min_chi2_drop": 500, "joint_max_shift_m": 0.4}}})",
      "");
  EXPECT_TRUE(joint.config.controller.sweep.joint_fit);
  EXPECT_EQ(joint.config.controller.sweep.joint_min_chi2_drop, 500.0);
  EXPECT_EQ(joint.config.controller.sweep.joint.max_shift_m, 0.4);
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"sweep": {"joint_max_shift_m": 0}}})"),
            "/controller/sweep/joint_max_shift_m: expected a number in (0, 100], got 0");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"sweep": {"lane_spacing_m": 0}}})"),
            "/controller/sweep/lane_spacing_m: expected a number in (0, 10], got 0");
}

// Each row of the controller's parameter table, given a value other than its default under its
// dotted key's objects, arrives in its member.
TEST(ScenarioTest, EveryControllerParameterIsReadFromItsKey) {
  const ControllerParams defaults = ParseScenarioText(R"({"name": "x"})", "").config.controller;
  for (const ControllerParameter& parameter : ControllerParameters()) {
    const double current = parameter.get(defaults);
    const Range allowed = parameter.RangeIn(defaults);
    double expected = 0.0;
    nlohmann::json controller;
    if (parameter.kind == ParameterKind::kBool) {
      expected = current == 0.0 ? 1.0 : 0.0;
      controller = expected != 0.0;
    } else if (parameter.kind == ParameterKind::kInteger) {
      expected = current < allowed.max ? current + 1.0 : current - 1.0;
      controller = static_cast<std::int64_t>(expected);
    } else {
      expected = allowed.Contains(current * 0.5) ? current * 0.5 : current + 1e-3;
      controller = expected;
    }
    std::string key(parameter.key);
    for (std::size_t dot = key.rfind('.'); dot != std::string::npos; dot = key.rfind('.')) {
      controller = nlohmann::json{{key.substr(dot + 1), controller}};
      key.resize(dot);
    }
    controller = nlohmann::json{{key, controller}};
    const nlohmann::json document = {{"name", "x"}, {"controller", controller}};
    const ControllerParams read = ParseScenarioText(document.dump(), "").config.controller;
    EXPECT_EQ(parameter.get(read), expected) << parameter.key << " from " << document.dump();
    EXPECT_NE(parameter.get(read), current) << parameter.key;
  }
}

TEST(ScenarioTest, ABoundAnotherValueSetsNamesThePath) {
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"levy": {"min_length_m": 5}}})"),
            "/controller/levy/max_length_m: expected a number in (5, 1000], got 4");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"confirmation": {"probe_max_m": 0.05}}})"),
            "/controller/confirmation/probe_max_m: expected a number in (0.05, 100], got 0.05");
}

TEST(ScenarioTest, UnknownKeyNamesThePath) {
  const std::string message = ErrorOf(R"({"name": "x", "robots": {"cout": 8}})");
  EXPECT_EQ(message.rfind("/robots/cout: unknown key (expected one of: count, seed", 0), 0u)
      << message;
  EXPECT_EQ(ErrorOf(R"({"name": "x", "extra": 1})").rfind("/extra: unknown key", 0), 0u);
  EXPECT_EQ(ErrorOf(R"({"name": "x", "controller": {"pso": {"w": 0.1}}})")
                .rfind("/controller/pso/w: unknown key", 0),
            0u);
}

TEST(ScenarioTest, BadArrayElementsNameTheirIndex) {
  EXPECT_EQ(ErrorOf(R"({"name": "x", "sources": [{"uv_m": [1, 1]}, {"uv_m": [1, "a"]}]})"),
            "/sources/1/uv_m: expected 2 numbers [u, v] in metres, got [1,\"a\"]");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "sources": [{"uv_m": [5, 1]}]})"),
            "/sources/0/uv_m: expected a point of the patch [0, 4] x [0, 4], got [5,1]");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "robots": {"count": 2, "start_uv_m": [[1, 1]]}})"),
            "/robots/start_uv_m: expected one [u, v] per robot (2), got 1");
}

TEST(ScenarioTest, ObstacleErrorsNameTheObstacle) {
  EXPECT_EQ(ErrorOf(R"({"name": "x", "obstacles": [{"u_min_m": 1, "u_max_m": 0.5,
                        "v_min_m": 1, "v_max_m": 2}]})"),
            "/obstacles/0/u_max_m: expected a number in (1, 4], got 0.5");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "obstacles": [
                        {"u_min_m": 1, "u_max_m": 2, "v_min_m": 1, "v_max_m": 2},
                        {"u_min_m": 1.5, "u_max_m": 3, "v_min_m": 1.5, "v_max_m": 3}]})"),
            "/obstacles/1: overlaps /obstacles/0");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "obstacles": [{"u_min_m": 1, "u_max_m": 2, "v_min_m": 1}]})"),
            "/obstacles/0/v_max_m: missing (expected a number)");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "obstacles": [{"u_min_m": 1, "u_max_m": 2,
                        "v_min_m": 1, "v_max_m": 2}], "sources": [{"uv_m": [1.5, 1.5]}]})"),
            "/sources/0/uv_m: source [1.5, 1.5] lies inside /obstacles/0");
}

TEST(ScenarioTest, DocumentLevelErrorsStartWithSlash) {
  EXPECT_EQ(ErrorOf(R"({"robots": {}})"), "/name: missing (expected a string)");
  EXPECT_EQ(ErrorOf("[1, 2]"), "/: expected an object, got [1,2]");
  EXPECT_EQ(ErrorOf("{").rfind("/: invalid JSON", 0), 0u);
}

TEST(ScenarioTest, FieldModelKeysAreChecked) {
  EXPECT_EQ(ErrorOf(R"({"name": "x", "field": {"model": "gaussian", "grid_file": "f.txt"}})"),
            "/field/grid_file: only allowed with \"model\": \"gridded\"");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "field": {"model": "gridded"}})"),
            "/field/grid_file: missing (expected the path of a gridded field file)");
  EXPECT_EQ(ErrorOf(R"({"name": "x", "field": {"model": "ansys"}})"),
            "/field/model: expected \"gaussian\", \"gridded\" or \"shell\", got \"ansys\"");
}

TEST(ScenarioTest, ParamsAreFilledFromTheFile) {
  const Scenario scenario = ParseScenarioText(R"({
      "name": "x",
      "surface": {"kind": "plane", "u_length_m": 3, "v_length_m": 2},
      "robots": {"count": 2, "seed": 99, "start_uv_m": [[0.5, 0.5], [2.5, 1.5]],
                 "body": {"step_length_m": 0.04, "max_turn_rad": 0.5}},
      "controller": {"levy": {"exponent_mu": 1.5}, "confirmation": {"sectors": 8},
                     "collision_avoidance": {"robot": {"threshold_m": 0.2}},
                     "cue": {"k_sigma": 10}},
      "coverage": {"resolution_m": 0.2},
      "mission": {"time_limit_s": 100, "real_time_factor": 2}})",
                                              "");
  EXPECT_EQ(scenario.site.surface.kind, "plane");
  EXPECT_EQ(scenario.config.mission.seed, 99u);
  ASSERT_EQ(scenario.config.mission.start_uv_S.size(), 2u);
  EXPECT_EQ(scenario.config.mission.start_uv_S[1], Uv(2.5, 1.5));
  EXPECT_DOUBLE_EQ(scenario.config.body.step_length_m, 0.04);
  EXPECT_DOUBLE_EQ(scenario.config.controller.motion.max_step_m, 0.04);
  EXPECT_DOUBLE_EQ(scenario.config.controller.motion.max_turn_rad, 0.5);
  EXPECT_DOUBLE_EQ(scenario.config.controller.levy.exponent_mu, 1.5);
  EXPECT_EQ(scenario.config.controller.confirmation.bracket.sectors, 8);
  EXPECT_DOUBLE_EQ(scenario.config.controller.collision.robot.threshold_m, 0.2);
  EXPECT_DOUBLE_EQ(scenario.config.controller.cue.k_sigma, 10.0);
  EXPECT_DOUBLE_EQ(scenario.config.coverage.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(scenario.config.mission.time_limit_s, 100.0);
  EXPECT_DOUBLE_EQ(scenario.config.mission.real_time_factor, 2.0);
  EXPECT_EQ(BuildSurface(scenario.site)->kind(), "plane");
}

TEST(ScenarioTest, GriddedFieldPathResolvesAgainstTheFilesFolder) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("swarmtwin_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream grid(dir / "grid.txt");
    grid << "# u v amplitude\n0 0 1e-4\n1 0 2e-4\n0 1 3e-4\n1 1 4e-4\n";
    std::ofstream file(dir / "s.json");
    file << R"({"name": "g", "surface": {"kind": "plane", "u_length_m": 1, "v_length_m": 1},
                "field": {"model": "gridded", "grid_file": "grid.txt"}})";
  }
  const Scenario scenario = LoadScenarioFile((dir / "s.json").string());
  ASSERT_TRUE(scenario.grid_field_path.has_value());
  EXPECT_EQ(*scenario.grid_field_path, (dir / "grid.txt").string());
  const auto surface = BuildSurface(scenario.site);
  const auto field = BuildField(scenario, *surface);
  EXPECT_NEAR(field->AmplitudeAt(Uv(0.5, 0.5)), 2.5e-4, 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(ScenarioTest, MissingFileIsNotFoundAndFileErrorsNameTheFile) {
  try {
    LoadScenarioFile("/nonexistent/scenario.json");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.json"), std::string::npos);
  }
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("swarmtwin_bad_" + std::to_string(::getpid()) + ".json");
  {
    std::ofstream file(path);
    file << R"({"name": "x", "robots": {"count": 0}})";
  }
  try {
    LoadScenarioFile(path.string());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ": /robots/count: expected an integer in [1, 1000], got 0");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace swarmtwin
