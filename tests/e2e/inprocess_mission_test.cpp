// End-to-end, in-process: whole missions of the paper's scenarios through the scenario loader,
// the controller, the inchworm bodies and the in-process transport. For each scenario and seed:
// the 80 % coverage threshold is reached within the mission's time limit and every ground-truth
// source is found within kMaxErrorM, with no declaration away from a source. Prints a table.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "services/sim/scenario.hpp"

namespace swarmtwin {
namespace {

constexpr double kMaxErrorM = 0.3;
constexpr int kSeeds = 10;  // the paper's 10 trials per scenario

MissionResult RunScenario(const std::string& file, std::uint64_t seed) {
  const Scenario scenario =
      LoadScenarioFile(std::string(SWARMTWIN_SOURCE_DIR) + "/config/scenarios/" + file);
  const auto surface = BuildSurface(scenario.site);
  const auto field = BuildField(scenario, *surface);
  MissionConfig config = scenario.config;
  config.mission.seed = seed;
  config.mission.real_time_factor = 0.0;
  return Mission(*surface, *field, config).Run();
}

void CheckScenario(const std::string& file, int seeds) {
  std::printf("%s\n  seed  t(80%%)[s]  errors [m] per source            found at [s]\n",
              file.c_str());
  for (int seed = 1; seed <= seeds; ++seed) {
    const MissionResult result = RunScenario(file, static_cast<std::uint64_t>(seed));
    std::printf("  %4d  %9.0f ", seed, result.time_to_threshold_s.value_or(-1.0));
    for (const SourceOutcome& source : result.sources) {
      std::printf(" %6.3f", source.found ? source.error_m : -1.0);
    }
    std::printf("   ");
    for (const SourceOutcome& source : result.sources) {
      std::printf(" %6.0f", source.found ? source.time_found_s : -1.0);
    }
    std::printf("\n");
    SCOPED_TRACE(file + " seed " + std::to_string(seed));
    EXPECT_TRUE(result.all_robots_done);
    ASSERT_TRUE(result.time_to_threshold_s.has_value());
    EXPECT_GE(result.final_covered_fraction, 0.8);
    EXPECT_TRUE(result.AllSourcesFound());
    for (const SourceOutcome& source : result.sources) {
      EXPECT_TRUE(source.found) << source.truth_uv_S.transpose();
      if (source.found) {
        EXPECT_LE(source.error_m, kMaxErrorM) << source.truth_uv_S.transpose();
      }
    }
    EXPECT_EQ(result.unmatched_declarations, 0);
  }
}

TEST(InProcessMissionTest, ScenarioOneReachesCoverageAndFindsAllSources) {
  CheckScenario("scenario-1.json", kSeeds);
}

TEST(InProcessMissionTest, ScenarioTwoReachesCoverageAndFindsAllSources) {
  CheckScenario("scenario-2.json", kSeeds);
}

TEST(InProcessMissionTest, ShortScenarioReachesCoverageAndFindsBothSources) {
  CheckScenario("scenario-1-short.json", 3);
}

}  // namespace
}  // namespace swarmtwin
