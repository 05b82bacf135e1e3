// The operator CLI `swarmtwin` against a real swarmtwin-twin over real Fast DDS: every read
// command with and without --json, map export read back by octomap-tools, commands, watch, the
// report, and the exit codes (no twin, bad arguments, an error reply). Also the CLI's pure parts
// (source matching, SVG, heat map, sim result parsing), which need no DDS.
#include "clients/cli/heat_map.hpp"
#include "clients/cli/report.hpp"
#include "services/sim/sim_result.hpp"
#include "clients/cli/surface_svg.hpp"
#include "services/dds/endpoint.hpp"
#include "services/dds/request_reply.hpp"
#include "services/sim/scenario.hpp"
#include "tests/support/process.hpp"
#include "services/coverage/coverage_map.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
namespace cli = swarmtwin::cli;
using nlohmann::json;
using swarmtwin::Uv;
using namespace std::chrono_literals;

namespace {
const std::string kCli = std::string(SWARMTWIN_BINARY_DIR) + "/clients/cli/swarmtwin";
const std::string kTwin = std::string(SWARMTWIN_BINARY_DIR) + "/twin/service/swarmtwin-twin";
constexpr std::uint32_t kMission = 1;
// The domain of the twin that the abort test starts for itself (the shared twin uses the default).
constexpr int kAbortDomain = 5;
constexpr int kSamples = 40;

std::string ScenarioFile() {
  const std::string dir = std::string(SWARMTWIN_SOURCE_DIR) + "/config/scenarios/";
  return std::filesystem::exists(dir + "scenario-1-short.json") ? dir + "scenario-1-short.json"
                                                                 : dir + "scenario-1.json";
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs the CLI to completion; {exit code, stdout + stderr}.
std::pair<int, std::string> Cli(std::vector<std::string> args) {
  args.insert(args.begin(), kCli);
  return test::RunCommand(std::move(args), 60s);
}

json CliJson(std::vector<std::string> args) {
  args.push_back("--json");
  const auto [code, output] = Cli(args);
  EXPECT_EQ(code, 0) << output;
  try {
    return json::parse(output);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << output;
    return json();
  }
}

// A tiny XML well-formedness check: tags balance, attributes are quoted, entities are known.
// Returns an empty string when well formed, else what is wrong.
std::string XmlProblem(const std::string& xml) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  auto check_text = [&](std::size_t from, std::size_t to) -> std::string {
    for (std::size_t k = from; k < to; ++k) {
      if (xml[k] == '<') return "stray '<' at " + std::to_string(k);
      if (xml[k] == '&') {
        const std::size_t end = xml.find(';', k);
        if (end == std::string::npos || end > to) return "unterminated entity at " + std::to_string(k);
        const std::string entity = xml.substr(k + 1, end - k - 1);
        if (entity != "amp" && entity != "lt" && entity != "gt" && entity != "quot" && entity != "apos" &&
            entity.rfind('#', 0) != 0) {
          return "unknown entity &" + entity + ";";
        }
      }
    }
    return {};
  };
  while (i < xml.size()) {
    const std::size_t open = xml.find('<', i);
    if (open == std::string::npos) {
      if (auto p = check_text(i, xml.size()); !p.empty()) return p;
      break;
    }
    if (auto p = check_text(i, open); !p.empty()) return p;
    if (xml.compare(open, 5, "<?xml") == 0) {
      i = xml.find("?>", open) + 2;
      continue;
    }
    if (xml.compare(open, 4, "<!--") == 0) {
      i = xml.find("-->", open) + 3;
      continue;
    }
    // Find the tag's end, skipping quoted attribute values.
    std::size_t k = open + 1;
    char quote = 0;
    for (; k < xml.size(); ++k) {
      if (quote) {
        if (xml[k] == quote) quote = 0;
        else if (xml[k] == '<') return "'<' inside an attribute at " + std::to_string(k);
      } else if (xml[k] == '"' || xml[k] == '\'') {
        quote = xml[k];
      } else if (xml[k] == '>') {
        break;
      }
    }
    if (k >= xml.size()) return "unterminated tag at " + std::to_string(open);
    std::string tag = xml.substr(open + 1, k - open - 1);
    if (tag.empty()) return "empty tag at " + std::to_string(open);
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) {
        return "</" + name + "> closes " + (stack.empty() ? std::string("nothing") : "<" + stack.back() + ">");
      }
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
    }
    i = k + 1;
  }
  if (!stack.empty()) return "<" + stack.back() + "> is never closed";
  return {};
}

// python3's own XML parser, when python3 is installed (it is on Debian 12's default install).
void ExpectPythonParsesXml(const std::string& file) {
  if (!std::filesystem::exists("/usr/bin/python3")) return;
  const auto [code, output] = test::RunCommand(
      {"/usr/bin/python3", "-c", "import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])", file}, 60s);
  EXPECT_EQ(code, 0) << output;
}

msg::Vec3 ToVec3(const Eigen::Vector3d& p) {
  msg::Vec3 v;
  v.x(p.x());
  v.y(p.y());
  v.z(p.z());
  return v;
}
msg::SurfacePoint ToPoint(const Uv& uv) {
  msg::SurfacePoint p;
  p.u_m(uv.x());
  p.v_m(uv.y());
  return p;
}

// Where the test's robots stand and sample, in fractions of the patch so that any scenario fits.
// Robot 1 samples a line along u at v = 0.75 V; the source report sits 2 cm off the scenario's
// first true source.
struct Layout {
  double u_m{0.0};
  double v_m{0.0};
  Uv At(double fu, double fv) const { return Uv(fu * u_m, fv * v_m); }
  Uv Sample(int k) const { return Uv(0.25 * u_m + k * u_m / 80.0, 0.75 * v_m); }
  std::vector<Uv> Robots() const { return {At(0.5, 0.75), At(0.55, 0.72), At(0.125, 0.125)}; }
  Uv Covered() const { return At(0.5, 0.75); }
  Uv Untouched() const { return At(0.125, 0.125); }
  std::string Arg(double x) const { return std::to_string(x); }
};
constexpr std::size_t kRobots = 3;

// One real twin for the whole suite, fed with a few robot states, samples and source reports.
class TwinEnvironment {
 public:
  TwinEnvironment()
      : scenario_(swarmtwin::LoadScenarioFile(ScenarioFile())),
        surface_(swarmtwin::BuildSurface(scenario_.site)),
        layout_{surface_->u_length_m(), surface_->v_length_m()},
        source_uv_(scenario_.config.mission.ground_truth_uv_S.at(0) + Uv(0.02, 0.01)),
        state_dir_(test::MakeTempDir("cli-twin")),
        twin_({kTwin, "--scenario", ScenarioFile(), "--mission-id", std::to_string(kMission), "--state-dir",
               state_dir_, "--lease", "3600"}) {
    participant_ = std::make_unique<sdds::Participant>();
    // The writers stay for the whole suite, so their records stay alive in the twin's readers.
    states_ = std::make_unique<sdds::Writer<msg::RobotState>>(*participant_);
    samples_ = std::make_unique<sdds::Writer<msg::VibrationSampleBatch>>(*participant_);
    reports_ = std::make_unique<sdds::Writer<msg::SourceReport>>(*participant_);
    auto& states = *states_;
    auto& samples = *samples_;
    auto& reports = *reports_;
    if (!states.WaitForMatch(1, 60s) || !samples.WaitForMatch(1, 60s) || !reports.WaitForMatch(1, 60s)) {
      error_ = "the twin's readers did not match within 60 s:\n" + twin_.Output();
      return;
    }
    const std::vector<Uv> robot_uv = layout_.Robots();
    for (std::size_t r = 0; r < kRobots; ++r) {
      msg::RobotState s;
      s.robot_id(static_cast<std::uint32_t>(r + 1));
      s.mission_id(kMission);
      s.seq(1);
      s.mission_time_s(30.0);
      s.uv(ToPoint(robot_uv[r]));
      s.p_W(ToVec3(surface_->PointAt(robot_uv[r])));
      s.heading_rad(0.5);
      s.state(r < 2 ? msg::CONTROL_STATE_PSO : msg::CONTROL_STATE_RANDOM_WALK);
      s.niche_partner(r == 0 ? 2 : (r == 1 ? 1 : msg::NO_ROBOT));
      s.seconds_in_state({20.0, 6.0, 0.0, 3.0 + static_cast<double>(r), 1.0, 0.0, 0.0});
      s.samples_sent(r == 0 ? kSamples : 0);
      states.Write(s);
    }
    msg::VibrationSampleBatch batch;
    batch.robot_id(1);
    batch.mission_id(kMission);
    batch.batch_seq(0);
    for (int k = 0; k < kSamples; ++k) {
      msg::VibrationSample s;
      s.seq(static_cast<std::uint64_t>(k));
      s.mission_time_s(0.5 * k);
      s.uv(ToPoint(layout_.Sample(k)));
      s.p_W(ToVec3(surface_->PointAt(layout_.Sample(k))));
      s.amplitude_mps2(1e-4);
      batch.samples().push_back(s);
    }
    samples.Write(batch);
    msg::SourceReport report;
    report.robot_id(1);
    report.mission_id(kMission);
    report.seq(0);
    report.kind(msg::SOURCE_REPORT_KIND_CONFIRMED);
    report.mission_time_s(25.0);
    report.uv(ToPoint(source_uv_));
    report.p_W(ToVec3(surface_->PointAt(source_uv_)));
    report.peak_mps2(5e-4);
    report.niche_members({1, 2});
    reports.Write(report);
    states.WaitForAcknowledgments(30s);
    samples.WaitForAcknowledgments(30s);
    reports.WaitForAcknowledgments(30s);

    // Ready when the twin's status shows all of it.
    sdds::QueryClient client(*participant_);
    const bool ready = test::WaitUntil(
        [&] {
          msg::QueryRequest request;
          request.kind(msg::QUERY_KIND_STATUS);
          try {
            status_ = client.Request(request, 5s).front().status();
          } catch (const std::exception&) {
            return false;
          }
          return status_.robots_alive() == kRobots && status_.sources_confirmed() == 1 &&
                 status_.samples_accepted() == static_cast<std::uint64_t>(kSamples);
        },
        60s);
    if (!ready) error_ = "the twin did not ingest the test's records within 60 s:\n" + twin_.Output();
  }

  const std::string& error() const { return error_; }
  const msg::MissionStatus& status() const { return status_; }
  const swarmtwin::Scenario& scenario() const { return scenario_; }
  const swarmtwin::Surface& surface() const { return *surface_; }
  const Layout& layout() const { return layout_; }
  const Uv& source_uv() const { return source_uv_; }
  std::string twin_output() const { return twin_.Output(); }
  ~TwinEnvironment() {
    // Endpoints before their participant.
    reports_.reset();
    samples_.reset();
    states_.reset();
    participant_.reset();
  }

 private:
  swarmtwin::Scenario scenario_;
  std::unique_ptr<swarmtwin::Surface> surface_;
  Layout layout_;
  Uv source_uv_;
  std::string state_dir_;
  test::ChildProcess twin_;
  std::unique_ptr<sdds::Participant> participant_;
  std::unique_ptr<sdds::Writer<msg::RobotState>> states_;
  std::unique_ptr<sdds::Writer<msg::VibrationSampleBatch>> samples_;
  std::unique_ptr<sdds::Writer<msg::SourceReport>> reports_;
  msg::MissionStatus status_;
  std::string error_;
};

class CliAgainstTwin : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { env_ = new TwinEnvironment(); }
  static void TearDownTestSuite() {
    delete env_;
    env_ = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(env_->error().empty()) << env_->error(); }
  static TwinEnvironment* env_;
};
TwinEnvironment* CliAgainstTwin::env_ = nullptr;
}  // namespace

TEST_F(CliAgainstTwin, StatusPrintsPhaseCoverageAndRobots) {
  const auto [code, output] = Cli({"status"});
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("RUNNING"), std::string::npos) << output;
  EXPECT_NE(output.find("3 alive, 0 lost"), std::string::npos) << output;
  EXPECT_NE(output.find("PSO 2"), std::string::npos) << output;
  EXPECT_NE(output.find(std::to_string(kSamples) + " accepted"), std::string::npos) << output;
}

TEST_F(CliAgainstTwin, StatusJsonHoldsTheTwinsNumbers) {
  const json s = CliJson({"status"});
  EXPECT_EQ(s.at("mission_id"), kMission);
  EXPECT_EQ(s.at("phase"), "RUNNING");
  EXPECT_EQ(s.at("robots_alive"), 3);
  EXPECT_EQ(s.at("robots_by_state").at("PSO"), 2);
  EXPECT_EQ(s.at("robots_by_state").at("RW"), 1);
  EXPECT_EQ(s.at("sources_confirmed"), 1);
  EXPECT_EQ(s.at("samples_accepted"), kSamples);
  EXPECT_EQ(s.at("total_cells"), env_->status().total_cells());
  EXPECT_GT(s.at("covered_cells").get<int>(), 0);
  EXPECT_TRUE(s.at("time_complete_s").is_null());
}

TEST_F(CliAgainstTwin, TimeoutAndJsonMayFollowTheCommand) {
  const auto [code, output] = Cli({"status", "--timeout", "10", "--json"});
  ASSERT_EQ(code, 0) << output;
  EXPECT_EQ(json::parse(output).at("phase"), "RUNNING");
}

TEST_F(CliAgainstTwin, RobotsListsEveryRobotWithItsState) {
  const auto [code, output] = Cli({"robots"});
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("3 robot(s)"), std::string::npos) << output;
  EXPECT_NE(output.find("PSO"), std::string::npos) << output;

  const json robots = CliJson({"robots"});
  ASSERT_EQ(robots.size(), kRobots);
  const std::vector<Uv> robot_uv = env_->layout().Robots();
  for (std::size_t r = 0; r < kRobots; ++r) {
    const json& robot = robots.at(r);
    EXPECT_EQ(robot.at("robot_id"), r + 1);
    EXPECT_EQ(robot.at("state"), r < 2 ? "PSO" : "RW");
    EXPECT_NEAR(robot.at("uv")[0].get<double>(), robot_uv[r].x(), 1e-9);
    EXPECT_NEAR(robot.at("uv")[1].get<double>(), robot_uv[r].y(), 1e-9);
    EXPECT_EQ(robot.at("lost"), false);
    EXPECT_DOUBLE_EQ(robot.at("seconds_in_state").at("CA").get<double>(), 3.0 + static_cast<double>(r));
  }
  EXPECT_EQ(robots.at(0).at("niche_partner"), 2);
  EXPECT_TRUE(robots.at(2).at("niche_partner").is_null());
}

TEST_F(CliAgainstTwin, SourcesListsTheConfirmedSource) {
  const auto [code, output] = Cli({"sources"});
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("1 confirmed source(s)"), std::string::npos) << output;
  char u_text[32];
  std::snprintf(u_text, sizeof u_text, "%.3f", env_->source_uv().x());
  EXPECT_NE(output.find(u_text), std::string::npos) << output;

  const json sources = CliJson({"sources"});
  ASSERT_EQ(sources.size(), 1u);
  EXPECT_NEAR(sources[0].at("uv")[0].get<double>(), env_->source_uv().x(), 1e-9);
  EXPECT_NEAR(sources[0].at("uv")[1].get<double>(), env_->source_uv().y(), 1e-9);
  EXPECT_EQ(sources[0].at("confirmed_by"), json::array({1, 2}));
  EXPECT_DOUBLE_EQ(sources[0].at("time_found_s").get<double>(), 25.0);
}

TEST_F(CliAgainstTwin, CoverageAtASampledPointIsHighAndFarAwayIsZero) {
  const Layout& l = env_->layout();
  const Uv covered = l.Covered();
  const Uv untouched = l.Untouched();
  const json near = CliJson({"coverage", "at", l.Arg(covered.x()), l.Arg(covered.y())});
  ASSERT_TRUE(near.at("known").get<bool>()) << near.dump();
  EXPECT_GT(near.at("certainty").get<double>(), 0.5);
  const json far = CliJson({"coverage", "at", l.Arg(untouched.x()), l.Arg(untouched.y())});
  ASSERT_TRUE(far.at("known").get<bool>()) << far.dump();
  EXPECT_EQ(far.at("certainty").get<double>(), 0.0);

  const auto [code, output] = Cli({"coverage", "at", l.Arg(covered.x()), l.Arg(covered.y())});
  ASSERT_EQ(code, 0) << output;
  char expected[64];
  std::snprintf(expected, sizeof expected, "certainty at (%.3f, %.3f) m: ", covered.x(), covered.y());
  EXPECT_NE(output.find(expected), std::string::npos) << output;
}

TEST_F(CliAgainstTwin, CoverageAtAPointOffTheSurfaceExitsOneWithTheTwinsMessage) {
  const auto [code, output] = Cli({"coverage", "at", "9", "9"});
  EXPECT_EQ(code, 1) << output;
  EXPECT_NE(output.find("the twin refused the CERTAINTY_AT query"), std::string::npos) << output;
  EXPECT_NE(output.find("(9, 9) is outside the surface"), std::string::npos) << output;
}

TEST_F(CliAgainstTwin, CoverageRegionAndLeastCovered) {
  const Layout& l = env_->layout();
  const json sampled = CliJson({"coverage", "region", l.Arg(0.3 * l.u_m), l.Arg(0.7 * l.u_m), l.Arg(0.7 * l.v_m),
                                l.Arg(0.8 * l.v_m)});
  EXPECT_GT(sampled.at("covered_fraction").get<double>(), 0.5) << sampled.dump();
  EXPECT_GT(sampled.at("cells").get<int>(), 0);
  const json untouched = CliJson({"coverage", "region", "0", l.Arg(0.25 * l.u_m), "0", l.Arg(0.25 * l.v_m)});
  EXPECT_EQ(untouched.at("covered_fraction").get<double>(), 0.0);

  const json least = CliJson({"coverage", "least", "--k", "3"});
  ASSERT_EQ(least.size(), 3u);
  for (const json& r : least) EXPECT_EQ(r.at("covered_fraction").get<double>(), 0.0) << r.dump();

  const auto [code, output] = Cli({"coverage", "least", "--k", "2", "--window", "0.4"});
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("least covered windows"), std::string::npos) << output;
}

TEST_F(CliAgainstTwin, MapExportWritesAnOctomapFileThatOctomapToolsRead) {
  const std::string dir = test::MakeTempDir("cli-map");
  const std::string file = dir + "/coverage.ot";
  const auto [code, output] = Cli({"map", "export", file});
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("wrote " + file), std::string::npos) << output;
  const std::string bytes = ReadFile(file);
  ASSERT_FALSE(bytes.empty());
  EXPECT_EQ(bytes.rfind("# Octomap OcTree file", 0), 0u) << bytes.substr(0, 40);

  // octomap-tools read it and write it again.
  const auto [convert_code, convert_output] = test::RunCommand({"/usr/bin/convert_octree", file, dir + "/copy.ot"}, 60s);
  EXPECT_EQ(convert_code, 0) << convert_output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/copy.ot")) << convert_output;

  // Loaded into a map of the same scenario, it holds the twin's covered cells.
  swarmtwin::CoverageMap map(env_->surface(), env_->scenario().config.coverage);
  std::istringstream in(bytes);
  map.RaiseFromOt(in);
  const json status = CliJson({"status"});
  EXPECT_EQ(map.covered_cells(), status.at("covered_cells").get<std::size_t>());

  const json reply = CliJson({"map", "export", file});
  EXPECT_EQ(reply.at("bytes").get<std::size_t>(), bytes.size());
  // Written atomically: no temporary file is left beside it.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 2u);
}

TEST_F(CliAgainstTwin, MapShowDrawsAsciiShadesWhenPiped) {
  const auto [code, output] = Cli({"map", "show", "--columns", "100"});
  ASSERT_EQ(code, 0) << output;
  EXPECT_EQ(output.find("\x1b["), std::string::npos) << "no ANSI codes when piped";
  EXPECT_NE(output.find("certainty: ' '<0.1"), std::string::npos) << output;
  EXPECT_NE(output.find("u (m)"), std::string::npos) << output;
  // The sampled line is the only covered part: its row holds shades of covered cells (>= 0.5),
  // and the bottom row (v = 0, far from it) is blank.
  std::istringstream lines(output);
  std::string line;
  bool covered_row = false;
  std::string bottom_row;
  while (std::getline(lines, line)) {
    const auto bar = line.find('|');
    if (bar == std::string::npos || line.find("u (m)") != std::string::npos) continue;
    const std::string cells = line.substr(bar + 1);
    covered_row = covered_row || cells.find_first_of("+*#%@") != std::string::npos;
    bottom_row = cells;
  }
  EXPECT_TRUE(covered_row) << output;
  EXPECT_EQ(bottom_row.find_first_not_of(' '), std::string::npos) << output;

  const json raster = CliJson({"map", "show"});
  const int nu = raster.at("nu");
  const int nv = raster.at("nv");
  const double pixel = raster.at("pixel_m");
  EXPECT_NEAR(nu * pixel, env_->surface().u_length_m(), pixel);
  EXPECT_NEAR(nv * pixel, env_->surface().v_length_m(), pixel);
  ASSERT_EQ(raster.at("values").size(), static_cast<std::size_t>(nu * nv));
  const auto at = [&](double u, double v) {
    return raster.at("values").at(static_cast<std::size_t>(static_cast<int>(v / pixel) * nu + static_cast<int>(u / pixel)));
  };
  const Uv covered = env_->layout().Covered();
  const Uv untouched = env_->layout().Untouched();
  EXPECT_GT(at(covered.x(), covered.y()).get<double>(), 0.5);
  EXPECT_EQ(at(untouched.x(), untouched.y()).get<double>(), 0.0);
}

TEST_F(CliAgainstTwin, WatchPrintsPlainLinesWhenPipedAndStopsAtTimeout) {
  // --timeout bounds the whole watch, discovery included: 5 s spans two of the profile's 2 s
  // participant announcements, for a loaded machine where the first burst goes unanswered.
  const auto [code, output] = Cli({"watch", "--timeout", "5"});
  EXPECT_EQ(code, 0) << output;
  EXPECT_NE(output.find("phase=RUNNING coverage="), std::string::npos) << output;
  EXPECT_NE(output.find("sources=1 robots=3 lost=0 RW=1 PSO=2"), std::string::npos) << output;
  EXPECT_EQ(output.find("\x1b["), std::string::npos) << "no cursor movement when piped";

  const auto [until_code, until_output] = Cli({"watch", "--until-complete", "--timeout", "5"});
  EXPECT_EQ(until_code, 3) << until_output;
  EXPECT_NE(until_output.find("was not complete after the --timeout"), std::string::npos) << until_output;

  const auto [json_code, json_output] = Cli({"watch", "--timeout", "5", "--json"});
  ASSERT_EQ(json_code, 0) << json_output;
  // One object per line; the first already lists the confirmed source with the status.
  const json first = json::parse(json_output.substr(0, json_output.find('\n')));
  EXPECT_EQ(first.at("phase"), "RUNNING");
  EXPECT_EQ(first.at("sources_confirmed"), 1);
  ASSERT_EQ(first.at("sources").size(), 1u) << json_output;
  EXPECT_NEAR(first.at("sources")[0].at("uv")[0].get<double>(), env_->source_uv().x(), 1e-9);
}

TEST_F(CliAgainstTwin, PauseAndResumeChangeThePhaseAndARepeatedPauseIsRefused) {
  // --no-wait: this twin's robots are test writers that never act on a command.
  const auto [pause_code, pause_output] = Cli({"command", "pause", "--no-wait"});
  ASSERT_EQ(pause_code, 0) << pause_output;
  EXPECT_NE(pause_output.find("is now PAUSED"), std::string::npos) << pause_output;
  const auto [again_code, again_output] = Cli({"command", "pause"});
  EXPECT_EQ(again_code, 1) << again_output;
  EXPECT_NE(again_output.find("the twin refused the COMMAND query"), std::string::npos) << again_output;
  EXPECT_NE(again_output.find("PAUSED"), std::string::npos) << again_output;
  const json resumed = CliJson({"command", "resume", "--no-wait"});
  EXPECT_EQ(resumed.at("status").at("phase"), "RUNNING");
}

TEST_F(CliAgainstTwin, ReportWritesJsonCoverageAndSvgAgreeingWithTheTwin) {
  const std::string dir = test::MakeTempDir("cli-report");
  const auto& truth = env_->scenario().config.mission.ground_truth_uv_S;
  // A simulator result of the same mission: its sources, two robots with tracks, a coverage curve.
  json sim = {{"seed", 7}, {"ticks", 10}, {"end_time_s", 30.0}, {"time_to_threshold_s", nullptr},
              {"final_covered_fraction", 0.02}, {"coverage", {{0.0, 0.0}, {30.0, 0.02}}}};
  sim["sources"] = json::array();
  for (std::size_t i = 0; i < truth.size(); ++i) {
    json s = {{"truth_uv", {truth[i].x(), truth[i].y()}}, {"found", i == 0}};
    if (i == 0) {
      s["found_uv"] = {env_->source_uv().x(), env_->source_uv().y()};
      s["error_m"] = 0.022;
      s["time_found_s"] = 25.0;
    }
    sim["sources"].push_back(s);
  }
  sim["robots"] = json::array();
  for (int r = 1; r <= 2; ++r) {
    json track = json::array();
    for (int k = 0; k < 10; ++k) {
      const Uv uv = env_->layout().At(0.3 + 0.04 * k, 0.7 - 0.05 * r);
      track.push_back({3.0 * k, uv.x(), uv.y(), k < 5 ? "RW" : "PSO"});
    }
    sim["robots"].push_back({{"robot_id", r},
                             {"seconds_per_state", {{"RW", 15.0}, {"PSO", 15.0}, {"DW", 0.0}, {"CA", 0.0},
                                                    {"NICHE", 0.0}, {"PAUSED", 0.0}, {"DONE", 0.0}}},
                             {"track", track}});
  }
  std::ofstream(dir + "/sim-result.json") << sim.dump(2);

  const std::string out = dir + "/report";
  const auto [code, output] =
      Cli({"report", "--sim-result", dir + "/sim-result.json", "--scenario", ScenarioFile(), "--out", out});
  ASSERT_EQ(code, 0) << output;
  EXPECT_NE(output.find("Sources (ground truth"), std::string::npos) << output;
  EXPECT_NE(output.find("Time in each control state"), std::string::npos) << output;
  EXPECT_NE(output.find("wrote " + out + "/report.json"), std::string::npos) << output;

  const json report = json::parse(ReadFile(out + "/report.json"));
  EXPECT_EQ(report.at("mission").at("mission_id"), kMission);
  EXPECT_EQ(report.at("mission").at("seed"), 7);
  EXPECT_EQ(report.at("scenario").at("name"), env_->scenario().site.name);
  const json status = CliJson({"status"});
  EXPECT_EQ(report.at("status").at("covered_cells"), status.at("covered_cells"));
  EXPECT_EQ(report.at("status").at("total_cells"), status.at("total_cells"));
  EXPECT_DOUBLE_EQ(report.at("coverage").at("final_fraction_ot").get<double>(),
                   report.at("coverage").at("final_fraction").get<double>());
  EXPECT_TRUE(report.at("coverage").at("time_to_threshold_s").is_null());

  const json& sources = report.at("sources");
  ASSERT_EQ(sources.size(), truth.size());
  EXPECT_TRUE(sources[0].at("found").get<bool>());
  EXPECT_NEAR(sources[0].at("error_m").get<double>(), (env_->source_uv() - truth[0]).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(sources[0].at("time_found_s").get<double>(), 25.0);
  EXPECT_TRUE(sources[0].at("sim").at("found").get<bool>());
  for (std::size_t i = 1; i < truth.size(); ++i) EXPECT_FALSE(sources[i].at("found").get<bool>());
  EXPECT_EQ(report.at("sources_summary").at("found"), 1);
  EXPECT_EQ(report.at("sources_summary").at("unmatched"), 0);

  const json& states = report.at("control_states");
  ASSERT_EQ(states.at("per_robot").size(), kRobots);
  EXPECT_DOUBLE_EQ(states.at("total_s").at("RW").get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(states.at("total_s").at("CA").get<double>(), 3.0 + 4.0 + 5.0);
  EXPECT_DOUBLE_EQ(states.at("total_s_sim").at("PSO").get<double>(), 30.0);

  EXPECT_EQ(ReadFile(out + "/coverage.ot").rfind("# Octomap OcTree file", 0), 0u);
  const std::string svg = ReadFile(out + "/surface.svg");
  EXPECT_EQ(XmlProblem(svg), "");
  ExpectPythonParsesXml(out + "/surface.svg");
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("found source (twin)"), std::string::npos);
}

TEST_F(CliAgainstTwin, ReportRejectsAMalformedSimResultNamingTheJsonPath) {
  const std::string dir = test::MakeTempDir("cli-report-bad");
  std::ofstream(dir + "/sim.json") << R"({"seed": 1, "ticks": 1, "end_time_s": 1, "final_covered_fraction": 0,
    "sources": [], "robots": [{"robot_id": 1, "seconds_per_state": {}, "track": [[0, 1, 2]]}]})";
  const auto [code, output] =
      Cli({"report", "--sim-result", dir + "/sim.json", "--scenario", ScenarioFile(), "--out", dir + "/out"});
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("/robots/0/track/0: expected [t, u, v, state]"), std::string::npos) << output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/report.json"));
}

TEST(CliWithoutTwin, ExitsThreeNamingTheDomainWhenNoTwinAnswers) {
  const auto [code, output] = Cli({"status", "--timeout", "1", "--domain", "9"});
  EXPECT_EQ(code, 3) << output;
  EXPECT_NE(output.find("no twin answered the STATUS query on DDS domain 9"), std::string::npos) << output;

  const auto [watch_code, watch_output] = Cli({"watch", "--timeout", "1", "--domain", "9"});
  EXPECT_EQ(watch_code, 3) << watch_output;
  EXPECT_NE(watch_output.find("DDS domain 9"), std::string::npos) << watch_output;
}

TEST(CliWithoutTwin, BadArgumentsExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{}, {"bogus"}, {"coverage", "at", "1"}, {"coverage", "at", "x", "1"},
        {"status", "--timeout", "-1"}, {"command", "explode"}, {"coverage", "least", "--k", "0"},
        {"map"}, {"report", "--scenario", "/nonexistent.json"}}) {
    const auto [code, output] = Cli(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(code, 2) << joined << "\n" << output;
    EXPECT_FALSE(output.empty()) << joined;
  }
}

TEST(CliWithoutTwin, HelpNamesEveryCommandWithAnExample) {
  const auto [code, output] = Cli({"--help"});
  ASSERT_EQ(code, 0) << output;
  for (const char* example : {"swarmtwin status", "swarmtwin watch --until-complete", "swarmtwin robots",
                              "swarmtwin sources", "swarmtwin coverage at", "swarmtwin coverage region",
                              "swarmtwin coverage least", "swarmtwin map export", "swarmtwin map show",
                              "swarmtwin command pause", "swarmtwin report", "Exit codes"}) {
    EXPECT_NE(output.find(example), std::string::npos) << example;
  }
}

TEST(CliAbort, WatchUntilCompleteExitsOneWhenTheMissionIsAborted) {
  const std::string domain = std::to_string(kAbortDomain);
  ::setenv("SWARMTWIN_DOMAIN_ID", domain.c_str(), 1);
  test::ChildProcess twin({kTwin, "--scenario", ScenarioFile(), "--mission-id", "2"});
  ::unsetenv("SWARMTWIN_DOMAIN_ID");
  const auto [status_code, status_output] = Cli({"status", "--domain", domain, "--timeout", "30"});
  ASSERT_EQ(status_code, 0) << status_output << twin.Output();
  const auto [abort_code, abort_output] = Cli({"command", "abort", "--domain", domain});
  ASSERT_EQ(abort_code, 0) << abort_output;
  EXPECT_NE(abort_output.find("is now ABORTED"), std::string::npos) << abort_output;
  const auto [code, output] = Cli({"watch", "--until-complete", "--domain", domain, "--timeout", "30"});
  EXPECT_EQ(code, 1) << output;
  EXPECT_NE(output.find("phase=ABORTED"), std::string::npos) << output;
  EXPECT_NE(output.find("mission 2 was ABORTED"), std::string::npos) << output;
}

// ---- the CLI's pure parts ----

TEST(MatchSources, AssignsEachFoundSourceToTheNearestTrueSource) {
  const swarmtwin::PlaneSurface plane(4.0, 4.0);
  const std::vector<Uv> truth{Uv(1, 1), Uv(3, 3)};
  const std::vector<Uv> found{Uv(3.1, 3.0), Uv(1.05, 1.0), Uv(1.2, 1.0), Uv(2.0, 0.2)};
  const cli::SourceMatching m = cli::MatchSources(plane, truth, found, 0.5);
  ASSERT_EQ(m.per_truth.size(), 2u);
  EXPECT_EQ(m.per_truth[0].found, 1u);  // the nearer of the two candidates
  EXPECT_NEAR(m.per_truth[0].error_m, 0.05, 1e-12);
  EXPECT_EQ(m.per_truth[0].candidates, 2u);
  EXPECT_EQ(m.per_truth[1].found, 0u);
  EXPECT_EQ(m.unmatched, std::vector<std::size_t>{3});  // 1.3 m from the nearest true source
}

TEST(MatchSources, MeasuresTheShortWayRoundAClosedCylinder) {
  const swarmtwin::CylinderSurface closed(1.0, 2.0 * std::numbers::pi, 2.0);
  const cli::SourceMatching m = cli::MatchSources(closed, {Uv(0.05, 1.0)}, {Uv(2.0 * std::numbers::pi - 0.05, 1.0)}, 0.5);
  ASSERT_TRUE(m.per_truth[0].found.has_value());
  EXPECT_NEAR(m.per_truth[0].error_m, 0.1, 1e-9);
}

TEST(MatchSources, RejectsANonPositiveRadius) {
  const swarmtwin::PlaneSurface plane(1.0, 1.0);
  try {
    cli::MatchSources(plane, {}, {}, 0.0);
    FAIL() << "expected an error";
  } catch (const swarmtwin::Error& e) {
    EXPECT_STREQ(e.what(), "MatchSources: radius_m = 0; expected a finite radius > 0");
  }
}

TEST(SurfaceSvg, IsWellFormedXmlWithEscapedTextTracksAndSources) {
  swarmtwin::CoverageMap::Raster raster{.nu = 2, .nv = 2, .pixel_m = 0.5, .values = {0.0f, 0.5f, -1.0f, 1.0f}};
  std::vector<swarmtwin::SimRobot> robots(1);
  robots[0].robot_id = 4;
  robots[0].track = {{.time_s = 0, .uv_S = Uv(0.1, 0.1)}, {.time_s = 3, .uv_S = Uv(0.9, 0.9)}};
  cli::SvgInputs in;
  in.title = "a <scenario> & \"quotes\"";
  in.u_length_m = 1.0;
  in.v_length_m = 1.0;
  in.obstacles = {swarmtwin::RectUv{0.2, 0.4, 0.2, 0.4}};
  in.raster = &raster;
  in.robots = &robots;
  in.truth_uv_S = {Uv(0.5, 0.5)};
  in.found = {{.source_id = 1, .uv_S = Uv(0.55, 0.5), .truth_index = 0}, {.source_id = 2, .uv_S = Uv(0.9, 0.1)}};
  in.covered_threshold = 0.5;
  const std::string svg = cli::SurfaceSvg(in);
  EXPECT_EQ(XmlProblem(svg), "");
  EXPECT_NE(svg.find("a &lt;scenario&gt; &amp; &quot;quotes&quot;"), std::string::npos);
  EXPECT_NE(svg.find("<polyline stroke=\"#1f77b4\""), std::string::npos);
  EXPECT_NE(svg.find("robot 4"), std::string::npos);
  EXPECT_NE(svg.find("source 2 at (0.90, 0.10)"), std::string::npos);
  EXPECT_NE(svg.find("fill=\"url(#hatch)\""), std::string::npos);
  // Three known pixels drawn, the no-cell pixel left blank.
  EXPECT_NE(svg.find(cli::CertaintyColour(1.0)), std::string::npos);
  EXPECT_EQ(cli::CertaintyColour(0.0), "#440154");
  EXPECT_EQ(cli::CertaintyColour(1.0), "#fde725");
}

TEST(SurfaceSvg, RejectsAnEmptySurface) {
  cli::SvgInputs in;
  try {
    cli::SurfaceSvg(in);
    FAIL() << "expected an error";
  } catch (const swarmtwin::Error& e) {
    EXPECT_STREQ(e.what(), "SurfaceSvg: surface of 0 m x 0 m; expected positive lengths");
  }
}

TEST(HeatMap, AsciiShadesRunFromBlankToAt) {
  EXPECT_EQ(cli::AsciiShade(0.0), ' ');
  EXPECT_EQ(cli::AsciiShade(0.55), '+');
  EXPECT_EQ(cli::AsciiShade(1.0), '@');
  EXPECT_EQ(cli::AsciiShade(7.0), '@');
  EXPECT_EQ(cli::AnsiColour(0.0), 53);
  EXPECT_EQ(cli::AnsiColour(1.0), 226);
}

TEST(HeatMap, DrawsVUpwardsAndDownsamplesToFitTheColumns) {
  // 4 x 2 pixels: bottom row (v = 0) known 1.0, top row no cell except one 0.0.
  swarmtwin::CoverageMap::Raster r{.nu = 4, .nv = 2, .pixel_m = 0.5,
                                   .values = {1, 1, 1, 1, -1, -1, -1, 0}};
  const std::string text = cli::RenderHeatMap(r, {.ansi = false, .max_columns = 80});
  std::istringstream lines(text);
  std::string top, bottom;
  std::getline(lines, top);
  std::getline(lines, bottom);
  EXPECT_EQ(top.substr(top.find('|') + 1), "XXXXXX  ");
  EXPECT_EQ(bottom.substr(bottom.find('|') + 1), "@@@@@@@@");

  swarmtwin::CoverageMap::Raster wide{.nu = 200, .nv = 1, .pixel_m = 0.1, .values = std::vector<float>(200, 0.5f)};
  const std::string small = cli::RenderHeatMap(wide, {.ansi = false, .max_columns = 60});
  const std::string first = small.substr(0, small.find('\n'));
  EXPECT_LE(first.size(), 60u) << first;
  EXPECT_NE(small.find("block (downsampled)"), std::string::npos);
  const std::string ansi = cli::RenderHeatMap(r, {.ansi = true, .max_columns = 80});
  EXPECT_NE(ansi.find("\x1b[48;5;226m"), std::string::npos);
}

TEST(HeatMap, RejectsARasterWhoseValuesDoNotMatchItsSize) {
  swarmtwin::CoverageMap::Raster r{.nu = 2, .nv = 2, .pixel_m = 0.1, .values = {0.0f}};
  try {
    cli::RenderHeatMap(r, {});
    FAIL() << "expected an error";
  } catch (const swarmtwin::Error& e) {
    EXPECT_STREQ(e.what(),
                 "RenderHeatMap: raster of 2 x 2 pixels holds 1 values; expected a non-empty raster with nu * nv values");
  }
}
