#pragma once
// What the multihost tests share: the test bed's environment (tests/multihost/testbed.sh sets
// MULTIHOST_ON, MULTIHOST_HOSTS, MULTIHOST_DIR), the CLI on host 2, and the check that the
// sources a twin confirmed are the ones the swarm found.
#include "services/coverage/coverage_map.hpp"
#include "services/sim/scenario.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace swarmtwin::test::bed {

inline const std::string kCli = kBinaryDir + "/clients/cli/swarmtwin";

inline std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? std::string() : std::string(v);
}

/// argv run on host k of the bed.
inline std::vector<std::string> On(int k, std::vector<std::string> argv) {
  argv.insert(argv.begin(), {Env("MULTIHOST_ON"), std::to_string(k)});
  return argv;
}

/// The whole file ("" if it cannot be read).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A test of a mission on three hosts of the bed: skipped outside testbed.sh.
class BedTest : public ::testing::Test {
 protected:
  void SetUpMission(const std::string& scenario_path, const std::string& name) {
    if (Env("MULTIHOST_ON").empty()) GTEST_SKIP() << "runs only inside tests/multihost/testbed.sh";
    ASSERT_GE(std::stoi(Env("MULTIHOST_HOSTS")), 3);
    dir_ = MakeTempDir(name);
    scenario_ = LoadScenarioFile(scenario_path);
    surface_ = BuildSurface(scenario_.site);
  }
  /// The CLI on host 2: exit code and output.
  std::pair<int, std::string> Cli(std::vector<std::string> args) {
    args.insert(args.begin(), kCli);
    return RunCommand(On(2, args), std::chrono::seconds(30));
  }
  /// Its parsed --json output, or null if it failed (the output is in last_cli_).
  nlohmann::json CliJson(std::vector<std::string> args) {
    args.push_back("--json");
    const auto [code, output] = Cli(args);
    last_cli_ = output;
    if (code != 0) return nullptr;
    return nlohmann::json::parse(output, nullptr, /*allow_exceptions=*/false);
  }
  /// The CLI's status once it covers the replica's cells and is COMPLETE (null after 60 s).
  nlohmann::json WaitForStatusOf(const CoverageMap& replica) {
    nlohmann::json status;
    EXPECT_TRUE(WaitUntil(
        [&] {
          status = CliJson({"status"});
          return status.is_object() && status.at("covered_cells").get<std::size_t>() == replica.covered_cells() &&
                 status.at("phase") == "COMPLETE";
        },
        std::chrono::seconds(60)))
        << "last CLI output: " << last_cli_ << "\nreplica covers " << replica.covered_cells() << " cells";
    return status;
  }
  /// The CLI's `sources` are the swarm's finds in the sim's --result file: as many, each within
  /// 5 cm of a position the swarm declared. Returns how many the swarm found.
  std::size_t ExpectSourcesAreTheSwarmsFinds(const std::string& result_path) {
    const nlohmann::json result = nlohmann::json::parse(ReadFile(result_path));
    const nlohmann::json sources = CliJson({"sources"});
    EXPECT_TRUE(sources.is_array()) << last_cli_;
    std::size_t found = 0;
    for (const auto& s : result.at("sources")) found += s.at("found").get<bool>() ? 1 : 0;
    if (!sources.is_array()) return found;
    EXPECT_EQ(sources.size(), found) << sources.dump() << "\n" << result.at("sources").dump();
    for (const auto& s : sources) {
      double best = 1e9;
      for (const auto& r : result.at("sources")) {
        if (!r.at("found").get<bool>()) continue;
        best = std::min(best, std::hypot(s.at("uv")[0].get<double>() - r.at("found_uv")[0].get<double>(),
                                         s.at("uv")[1].get<double>() - r.at("found_uv")[1].get<double>()));
      }
      EXPECT_LT(best, 0.05) << s.dump();
    }
    return found;
  }

  std::string dir_;
  std::string last_cli_;
  Scenario scenario_;
  std::unique_ptr<Surface> surface_;
};

}  // namespace swarmtwin::test::bed
