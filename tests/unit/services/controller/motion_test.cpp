#include "services/controller/motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace swarmtwin {
namespace {

TEST(MotionTest, VelocityIsLimitedToOneGaitStep) {
  const MotionLimits limits;
  const MotionCommand command = CommandForVelocity(0.0, Uv(0.3, 0.0), limits);
  EXPECT_DOUBLE_EQ(command.turn_rad, 0.0);
  EXPECT_DOUBLE_EQ(command.step_m, 0.05);
}

TEST(MotionTest, HeadingChangeIsLimitedTo08RadPerStep) {
  const MotionLimits limits;
  // Straight behind: turn by the limit, and do not move backwards.
  const MotionCommand behind = CommandForVelocity(0.0, Uv(-0.05, 0.0), limits);
  EXPECT_NEAR(std::abs(behind.turn_rad), 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(behind.step_m, 0.0);
  // 60° to the left: turn 0.8 rad, move the component along the new heading.
  const double desired = std::numbers::pi / 3.0;
  const MotionCommand left = CommandForVelocity(0.0, 0.04 * HeadingVector(desired), limits);
  EXPECT_NEAR(left.turn_rad, 0.8, 1e-12);
  EXPECT_NEAR(left.step_m, 0.04 * std::cos(desired - 0.8), 1e-12);
}

TEST(MotionTest, LimitsHoldForRandomVelocities) {
  const MotionLimits limits;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> component(-0.5, 0.5);
  std::uniform_real_distribution<double> heading(-4.0, 4.0);
  for (int i = 0; i < 10000; ++i) {
    const MotionCommand c =
        CommandForVelocity(heading(rng), Uv(component(rng), component(rng)), limits);
    EXPECT_LE(std::abs(c.turn_rad), limits.max_turn_rad + 1e-12);
    EXPECT_GE(c.step_m, 0.0);
    EXPECT_LE(c.step_m, limits.max_step_m);
  }
}

TEST(MotionTest, ZeroVelocityGivesZeroCommand) {
  const MotionCommand c = CommandForVelocity(1.0, Uv::Zero(), MotionLimits{});
  EXPECT_EQ(c.turn_rad, 0.0);
  EXPECT_EQ(c.step_m, 0.0);
}

TEST(MotionTest, WrapAngleMapsIntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5 - 2.0 * std::numbers::pi), 0.5, 1e-12);
}

}  // namespace
}  // namespace swarmtwin
