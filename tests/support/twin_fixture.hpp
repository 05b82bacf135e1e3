#pragma once
/// The start every DDS test against a real swarmtwin-twin process shares: a fresh folder for the
/// test's files and logs, the scenario and its surface, and the twin started with the test's own
/// flags. Header-only: tests/support/paths.hpp takes its paths from the test's compile definitions
/// (swarmtwin_add_isolated_test). Link swarmtwin::scenario and swarmtwin::test_support.

#include "services/sim/scenario.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <memory>
#include <string>
#include <vector>

namespace swarmtwin::test {

class TwinFixture : public ::testing::Test {
 protected:
  /// folder_prefix names the test's folder under $TMPDIR; scenario_path is the scenario file the
  /// twin (and the test) use.
  TwinFixture(std::string folder_prefix, std::string scenario_path)
      : scenario_path_(std::move(scenario_path)), folder_prefix_(std::move(folder_prefix)) {}

  /// Makes dir_ and loads scenario_ and surface_; a fixture's own SetUp calls this first.
  void SetUp() override {
    dir_ = MakeTempDir(folder_prefix_);
    scenario_ = LoadScenarioFile(scenario_path_);
    surface_ = BuildSurface(scenario_.site);
  }

  /// Starts `swarmtwin-twin --scenario <scenario> flags...`, its output in dir_/log.
  std::unique_ptr<ChildProcess> StartTwin(const std::vector<std::string>& flags, const std::string& log) const {
    std::vector<std::string> argv{kTwinExecutable, "--scenario", scenario_path_};
    argv.insert(argv.end(), flags.begin(), flags.end());
    return std::make_unique<ChildProcess>(argv, dir_ + "/" + log);
  }

  /// Sends SIGTERM and expects a clean exit (code 0) within 20 s; the twin's output otherwise.
  static void ExpectCleanStop(ChildProcess& twin) {
    twin.Signal(SIGTERM);
    EXPECT_EQ(twin.WaitExit(std::chrono::seconds(20)), 0) << twin.Output();
  }

  const std::string scenario_path_;
  std::string dir_;
  Scenario scenario_;
  std::unique_ptr<Surface> surface_;

 private:
  std::string folder_prefix_;
};

}  // namespace swarmtwin::test
