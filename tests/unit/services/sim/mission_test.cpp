#include "services/sim/mission.hpp"

#include <gtest/gtest.h>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

// A small mission: 2 m × 2 m plane, one source, three robots, at most 20 simulated minutes.
class MissionTest : public ::testing::Test {
 protected:
  MissionTest() {
    GaussianFieldParams field_params;
    field_params.sources = {VibrationSource{Uv(1.2, 1.0), 5e-4, 0.35, 0.7}};
    field_ = std::make_unique<GaussianVibrationField>(surface_, field_params);
    config_.mission.robot_count = 3;
    config_.mission.time_limit_s = 1200.0;
    config_.mission.ground_truth_uv_S = {Uv(1.2, 1.0)};
    config_.controller.levy.max_length_m = 2.0;
    config_.controller.directed_walk.window_m = 0.5;
    config_.controller.directed_walk.stride_m = 0.25;
  }
  PlaneSurface surface_{2.0, 2.0};
  std::unique_ptr<GaussianVibrationField> field_;
  MissionConfig config_;
};

TEST_F(MissionTest, SameSeedGivesTheSameMission) {
  config_.mission.seed = 17;
  const MissionResult a = Mission(surface_, *field_, config_).Run();
  const MissionResult b = Mission(surface_, *field_, config_).Run();
  ASSERT_EQ(a.ticks, b.ticks);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    ASSERT_EQ(a.robots[i].track.size(), b.robots[i].track.size());
    for (std::size_t k = 0; k < a.robots[i].track.size(); ++k) {
      ASSERT_EQ(a.robots[i].track[k].uv_S, b.robots[i].track[k].uv_S) << i << " " << k;
      ASSERT_EQ(a.robots[i].track[k].state, b.robots[i].track[k].state);
    }
    EXPECT_EQ(a.robots[i].seconds_in_state, b.robots[i].seconds_in_state);
  }
  ASSERT_EQ(a.declarations.size(), b.declarations.size());
  for (std::size_t i = 0; i < a.declarations.size(); ++i) {
    EXPECT_EQ(a.declarations[i].uv_S, b.declarations[i].uv_S);
  }
  EXPECT_EQ(a.final_covered_fraction, b.final_covered_fraction);
}

TEST_F(MissionTest, DifferentSeedsGiveDifferentMissions) {
  config_.mission.seed = 1;
  const MissionResult a = Mission(surface_, *field_, config_).Run();
  config_.mission.seed = 2;
  const MissionResult b = Mission(surface_, *field_, config_).Run();
  EXPECT_NE(a.robots[0].start.uv_S, b.robots[0].start.uv_S);
}

TEST_F(MissionTest, RunsToTheThresholdAndFindsTheSource) {
  config_.mission.seed = 3;
  const MissionResult result = Mission(surface_, *field_, config_).Run();
  EXPECT_TRUE(result.all_robots_done);
  ASSERT_TRUE(result.time_to_threshold_s.has_value());
  EXPECT_GE(result.final_covered_fraction, 0.8);
  ASSERT_EQ(result.sources.size(), 1u);
  EXPECT_TRUE(result.sources[0].found);
  EXPECT_LT(result.sources[0].error_m, 0.3);
  EXPECT_EQ(result.sources[0].niche_members.size(), 2u);
  EXPECT_EQ(result.unmatched_declarations, 0);
  // Seconds per state add up to the mission time of every robot.
  for (const RobotOutcome& robot : result.robots) {
    double total = 0.0;
    for (double s : robot.seconds_in_state) total += s;
    EXPECT_NEAR(total, result.end_time_s - 3.0, 1e-9);
    EXPECT_EQ(robot.final_state, ControlState::kDone);
  }
  // Coverage over time never decreases.
  for (std::size_t i = 1; i < result.coverage.size(); ++i) {
    EXPECT_GE(result.coverage[i].covered_fraction, result.coverage[i - 1].covered_fraction);
  }
}

TEST_F(MissionTest, TickHookSeesEveryTickWithEveryRobotsOutbox) {
  Mission mission(surface_, *field_, config_);
  std::int64_t ticks = 0;
  mission.SetTickHook([&](const TickReport& report) {
    EXPECT_EQ(report.tick, ticks);
    ASSERT_NE(report.outboxes, nullptr);
    EXPECT_EQ(report.outboxes->size(), 3u);
    ++ticks;
  });
  const MissionResult result = mission.Run();
  EXPECT_EQ(ticks, result.ticks);
}

TEST_F(MissionTest, PauseCommandHoldsEveryRobot) {
  Mission mission(surface_, *field_, config_);
  mission.Step();
  mission.in_process_transport()->InjectCommand(MissionCommand{MissionCommandKind::kPause, 1, 3.0});
  mission.Step();
  const Uv before = mission.body(0).uv_S();
  mission.Step();
  for (std::size_t i = 0; i < mission.robot_count(); ++i) {
    EXPECT_EQ(mission.controller(i).mode(), ControlState::kPaused);
  }
  EXPECT_EQ(mission.body(0).uv_S(), before);
}

TEST_F(MissionTest, StartPosesKeepClearanceAndSeparation) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{1.0, 3.0, 1.0, 3.0});
  MissionParams params;
  params.robot_count = 8;
  params.seed = 5;
  const std::vector<StartPose> poses = DrawStartPoses(surface, params, 0.02);
  ASSERT_EQ(poses.size(), 8u);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_TRUE(BodyFits(surface, poses[i].uv_S, params.start_clearance_m));
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(surface.Distance(poses[i].uv_S, poses[j].uv_S), params.start_separation_m);
    }
  }
}

TEST_F(MissionTest, ExplicitStartInAnObstacleIsRejected) {
  PlaneSurface surface(4.0, 4.0);
  surface.AddObstacle(RectUv{1.0, 3.0, 1.0, 3.0});
  MissionParams params;
  params.robot_count = 2;
  params.start_uv_S = {Uv(0.5, 0.5), Uv(2.0, 2.0)};
  try {
    DrawStartPoses(surface, params, 0.02);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("start_uv_S[1]"), std::string::npos) << e.what();
  }
}

TEST_F(MissionTest, ValidateNamesTheField) {
  MissionParams params;
  params.robot_count = 0;
  try {
    params.Validate();
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot_count: expected an integer in [1, 1000], got 0"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace swarmtwin
