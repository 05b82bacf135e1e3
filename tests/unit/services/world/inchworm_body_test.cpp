#include "services/world/inchworm_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

class InchwormBodyTest : public ::testing::Test {
 protected:
  InchwormBodyTest() { surface_.AddObstacle(RectUv{1.0, 2.0, 1.0, 2.0}); }
  PlaneSurface surface_{4.0, 4.0};
  GaussianVibrationField field_{surface_, GaussianFieldParams{}};
};

TEST_F(InchwormBodyTest, StepIsLimitedToOneGaitStepAndTheSteeringLimit) {
  InchwormBody body(surface_, field_, BodyParams{}, SensorParams{}, 1, Uv(3.0, 3.0), 0.0);
  const StepOutcome outcome = body.Execute(MotionCommand{2.0, 1.0});
  EXPECT_NEAR(body.heading_rad(), 0.8, 1e-12);
  EXPECT_NEAR(outcome.moved_m, 0.05, 1e-12);
  EXPECT_NEAR((body.uv_S() - Uv(3.0, 3.0)).norm(), 0.05, 1e-12);
  EXPECT_FALSE(outcome.shortened);
}

TEST_F(InchwormBodyTest, StepIntoAnObstacleIsShortened) {
  // 3 cm left of the obstacle, heading into it: it may come no closer than the 2 cm clearance.
  InchwormBody body(surface_, field_, BodyParams{}, SensorParams{}, 1, Uv(0.97, 1.5), 0.0);
  const StepOutcome outcome = body.Execute(MotionCommand{0.0, 0.05});
  EXPECT_TRUE(outcome.shortened);
  EXPECT_LE(body.uv_S().x(), 0.98 + 1e-12);
  EXPECT_LT(outcome.moved_m, 0.05);
  const StepOutcome again = body.Execute(MotionCommand{0.0, 0.05});
  EXPECT_TRUE(again.shortened);
  EXPECT_EQ(again.moved_m, 0.0);
}

TEST_F(InchwormBodyTest, NeverLeavesTheSurfaceOrEntersAnObstacle) {
  InchwormBody body(surface_, field_, BodyParams{}, SensorParams{}, 1, Uv(0.5, 0.5), 0.3);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> turn(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    body.Execute(MotionCommand{turn(rng), 0.05});
    ASSERT_TRUE(BodyFits(surface_, body.uv_S(), 0.02)) << body.uv_S().transpose();
  }
}

TEST_F(InchwormBodyTest, SensesTheFieldAtItsPositionWithSeededNoise) {
  GaussianFieldParams params;
  params.sources = {VibrationSource{Uv(3.0, 3.0), 5e-4, 0.35, 0.7}};
  const GaussianVibrationField field(surface_, params);
  InchwormBody a(surface_, field, BodyParams{}, SensorParams{}, 42, Uv(3.0, 3.0), 0.0);
  InchwormBody b(surface_, field, BodyParams{}, SensorParams{}, 42, Uv(3.0, 3.0), 0.0);
  const double reading = a.Sense();
  EXPECT_EQ(reading, b.Sense());
  EXPECT_NEAR(reading, field.AmplitudeAt(Uv(3.0, 3.0)), 5 * SensorParams{}.noise_sigma_mps2);
}

TEST_F(InchwormBodyTest, StartInsideAnObstacleThrows) {
  try {
    InchwormBody body(surface_, field_, BodyParams{}, SensorParams{}, 1, Uv(1.5, 1.5), 0.0);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
}

TEST_F(InchwormBodyTest, ValidateNamesTheField) {
  BodyParams params;
  params.gait_cycle_s = 0.0;
  try {
    params.Validate();
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gait_cycle_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarmtwin
