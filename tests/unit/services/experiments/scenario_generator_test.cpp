#include "services/experiments/scenario_generator.hpp"

#include "services/experiments/campaign.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmtwin::experiments {
namespace {

TEST(ScenarioGenerator, IsAPureFunctionOfSeedAndIndex) {
  EXPECT_EQ(GenerateScenarioJson(7, 3), GenerateScenarioJson(7, 3));
  EXPECT_NE(GenerateScenarioJson(7, 3), GenerateScenarioJson(7, 4));
  EXPECT_NE(GenerateScenarioJson(7, 3), GenerateScenarioJson(8, 3));
}

TEST(ScenarioGenerator, StaysWithinTheDocumentedRanges) {
  const GeneratorParams params;
  int closed = 0;
  int planes = 0;
  int with_obstacles = 0;
  for (int i = 0; i < 60; ++i) {
    const Scenario scenario = GenerateScenario(11, i);  // loads: valid by the strict loader
    const auto surface = BuildSurface(scenario.site);
    EXPECT_GE(surface->u_length_m(), params.min_side_m - 1e-9);
    EXPECT_LE(surface->v_length_m(), params.max_side_m + 1e-9);
    EXPECT_LE(scenario.field.sources.size(), static_cast<std::size_t>(params.max_sources));
    EXPECT_LE(scenario.site.obstacles.size(), static_cast<std::size_t>(params.max_obstacles));
    EXPECT_GE(scenario.config.mission.robot_count, params.min_robots);
    EXPECT_LE(scenario.config.mission.robot_count, params.max_robots);
    for (const Uv& source : scenario.config.mission.ground_truth_uv_S) {
      EXPECT_TRUE(surface->IsInspectable(source));
      for (const RectUv& obstacle : scenario.site.obstacles) {
        EXPECT_GE((obstacle.NearestPoint(source) - source).norm(),
                  params.source_obstacle_clearance_m - 1e-9);
      }
    }
    closed += surface->wraps_u() ? 1 : 0;
    planes += surface->kind() == "plane" ? 1 : 0;
    with_obstacles += scenario.site.obstacles.empty() ? 0 : 1;
  }
  EXPECT_GT(closed, 0);
  EXPECT_GT(planes, 0);
  EXPECT_GT(with_obstacles, 0);
}

TEST(WithStrategies, RunsEveryScenarioOncePerStrategyNamedByIt) {
  const std::vector<CampaignScenario> scenarios{{"a.json", GenerateScenario(1, 0)},
                                                {"b.json", GenerateScenario(1, 1)}};
  const auto both = WithStrategies(scenarios, {Strategy::kPaper, Strategy::kSweep});
  ASSERT_EQ(both.size(), 4u);
  EXPECT_EQ(both[0].scenario.site.name, "gen-1-0/paper");
  EXPECT_EQ(both[1].scenario.site.name, "gen-1-0/sweep");
  EXPECT_EQ(both[1].scenario.config.controller.strategy, Strategy::kSweep);
  EXPECT_EQ(both[2].path, "b.json");
  EXPECT_EQ(WithStrategies(scenarios, {})[0].scenario.site.name, "gen-1-0");
}

}  // namespace
}  // namespace swarmtwin::experiments
