// The README's first command, end to end: scripts/mission runs a short Scenario I mission (twin +
// simulated swarm over DDS + watch + report) and leaves a report that agrees with the twin's final
// map, a well-formed SVG, and no process behind.
#include "services/sim/scenario.hpp"
#include "tests/support/process.hpp"
#include "services/coverage/coverage_map.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace test = swarmtwin::test;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {
const std::string kSource = SWARMTWIN_SOURCE_DIR;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Processes whose parent is this test: with this test a child subreaper, every process the
// script left behind (orphaned when the script ended) is one of them.
std::vector<std::string> LeftoverChildren() {
  while (waitpid(-1, nullptr, WNOHANG) > 0) {  // reap orphans that already ended
  }
  std::vector<std::string> out;
  const std::string self = std::to_string(getpid());
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream status(entry.path() / "status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("PPid:", 0) == 0) {
        std::istringstream fields(line.substr(5));
        std::string ppid;
        fields >> ppid;
        if (ppid == self) {
          std::string cmdline = ReadFile(entry.path() / "cmdline");
          for (char& c : cmdline) c = c == '\0' ? ' ' : c;
          out.push_back(pid + ": " + cmdline);
        }
        break;
      }
    }
  }
  return out;
}

// Tags balance (a fallback where python3 is missing; python3's XML parser is the real check).
bool TagsBalance(const std::string& xml) {
  std::vector<std::string> stack;
  for (std::size_t i = xml.find('<'); i != std::string::npos; i = xml.find('<', i + 1)) {
    if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 4, "<!--") == 0) continue;
    const std::size_t end = xml.find('>', i);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(i + 1, end - i - 1);
    if (tag.front() == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return false;
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
    }
  }
  return stack.empty();
}
}  // namespace

TEST(MissionScript, RunsAShortMissionAndWritesAReportThatAgreesWithTheTwin) {
  const std::string scenario_file = kSource + "/config/scenarios/scenario-1-short.json";
  ASSERT_TRUE(std::filesystem::exists(scenario_file)) << scenario_file;
  const std::string out = test::MakeTempDir("mission-script") + "/out";
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  // Build into (and use) this test's own build tree: the targets are up to date already.
  ::setenv("SWARMTWIN_BUILD_DIR", SWARMTWIN_BINARY_DIR, 1);
  ::setenv("SWARMTWIN_JOBS", "1", 1);

  const auto [code, output] =
      test::RunCommand({"/bin/bash", kSource + "/scripts/mission", scenario_file, "--seed", "3", "--out", out}, 840s);
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("mission: done"), std::string::npos) << output;
  EXPECT_NE(output.find("phase=COMPLETE"), std::string::npos) << output;
  EXPECT_NE(output.find("Sources (ground truth"), std::string::npos) << output;
  EXPECT_NE(output.find(out + "/report.json"), std::string::npos) << output;
  // Every mission is recorded by default, and the script says how big the recording is.
  EXPECT_GT(std::filesystem::file_size(out + "/mission.mcap"), 1000u);
  EXPECT_NE(output.find("mission: recording " + out + "/mission.mcap, "), std::string::npos) << output;
  EXPECT_NE(output.find(" 0 lost"), std::string::npos) << output;

  const std::vector<std::string> leftovers = LeftoverChildren();
  EXPECT_TRUE(leftovers.empty()) << "left behind: " << (leftovers.empty() ? "" : leftovers.front());

  // The report against the scenario, the simulator's result and the twin's exported map.
  const swarmtwin::Scenario scenario = swarmtwin::LoadScenarioFile(scenario_file);
  const auto surface = swarmtwin::BuildSurface(scenario.site);
  const json report = json::parse(ReadFile(out + "/report.json"));
  const json sim = json::parse(ReadFile(out + "/sim-result.json"));
  EXPECT_EQ(report.at("mission").at("phase"), "COMPLETE");
  EXPECT_EQ(report.at("mission").at("seed"), 3);
  EXPECT_EQ(sim.at("seed"), 3);
  EXPECT_EQ(report.at("scenario").at("name"), scenario.site.name);

  swarmtwin::CoverageMap map(*surface, scenario.config.coverage);
  std::istringstream ot(ReadFile(out + "/coverage.ot"));
  map.RaiseFromOt(ot);
  const json& status = report.at("status");
  EXPECT_EQ(map.covered_cells(), status.at("covered_cells").get<std::size_t>());
  EXPECT_EQ(map.cell_count(), status.at("total_cells").get<std::size_t>());
  EXPECT_NEAR(map.covered_fraction(), status.at("coverage_fraction").get<double>(), 1e-12);
  EXPECT_GE(map.covered_fraction(), scenario.config.controller.coverage_threshold);
  EXPECT_FALSE(report.at("coverage").at("time_to_threshold_s").is_null());

  const auto& truth = scenario.config.mission.ground_truth_uv_S;
  const json& sources = report.at("sources");
  ASSERT_EQ(sources.size(), truth.size());
  int found = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(sources[i].at("truth_uv")[0].get<double>(), truth[i].x(), 1e-12);
    EXPECT_NEAR(sources[i].at("truth_uv")[1].get<double>(), truth[i].y(), 1e-12);
    if (sources[i].at("found").get<bool>()) {
      ++found;
      EXPECT_LE(sources[i].at("error_m").get<double>(), scenario.config.mission.source_match_radius_m);
    }
  }
  EXPECT_EQ(report.at("sources_summary").at("found"), found);
  EXPECT_EQ(report.at("sources_summary").at("confirmed"), status.at("sources_confirmed"));
  EXPECT_EQ(report.at("control_states").at("per_robot").size(),
            static_cast<std::size_t>(scenario.config.mission.robot_count));

  const std::string svg_file = out + "/surface.svg";
  const std::string svg = ReadFile(svg_file);
  EXPECT_TRUE(TagsBalance(svg));
  EXPECT_NE(svg.find("<polyline"), std::string::npos) << "robot tracks drawn";
  if (std::filesystem::exists("/usr/bin/python3")) {
    const auto [py_code, py_output] = test::RunCommand(
        {"/usr/bin/python3", "-c", "import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])", svg_file}, 60s);
    EXPECT_EQ(py_code, 0) << py_output;
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/twin-state")) << "the twin's fresh state dir";
}

TEST(MissionScript, RejectsAMissingScenarioWithExitTwo) {
  const auto [code, output] =
      test::RunCommand({"/bin/bash", kSource + "/scripts/mission", "/nonexistent/scenario.json"}, 60s);
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("scenario file '/nonexistent/scenario.json' not found"), std::string::npos) << output;
}
