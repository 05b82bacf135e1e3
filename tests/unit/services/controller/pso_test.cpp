#include "services/controller/pso.hpp"

#include <gtest/gtest.h>

#include <random>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

TEST(PsoTest, VelocityFollowsEquationOneWithGivenRandomNumbers) {
  const PsoParams params;  // ω = 0.15, c1 = 0.35, c2 = 0.5 (paper)
  const Uv v_prev(0.02, -0.01);
  const Uv to_pbest(0.10, 0.04);
  const Uv to_gbest(-0.2, 0.3);
  const Eigen::Vector2d r1(0.5, 0.25);
  const Eigen::Vector2d r2(1.0, 0.1);
  const Uv v = PsoVelocity(params, v_prev, to_pbest, to_gbest, r1, r2);
  EXPECT_DOUBLE_EQ(v.x(), 0.15 * 0.02 + 0.35 * 0.5 * 0.10 + 0.5 * 1.0 * -0.2);
  EXPECT_DOUBLE_EQ(v.y(), 0.15 * -0.01 + 0.35 * 0.25 * 0.04 + 0.5 * 0.1 * 0.3);
}

TEST(PsoTest, DefaultsAreThePapersWeights) {
  const PsoParams params;
  EXPECT_DOUBLE_EQ(params.inertia, 0.15);
  EXPECT_DOUBLE_EQ(params.c1, 0.35);
  EXPECT_DOUBLE_EQ(params.c2, 0.5);
}

TEST(PsoTest, AtTheBestPositionOnlyInertiaRemains) {
  const PsoParams params;
  const Uv v = PsoVelocity(params, Uv(0.04, 0.0), Uv::Zero(), Uv::Zero(), Eigen::Vector2d(1, 1),
                           Eigen::Vector2d(1, 1));
  EXPECT_DOUBLE_EQ(v.x(), 0.15 * 0.04);
  EXPECT_DOUBLE_EQ(v.y(), 0.0);
}

TEST(PsoTest, SeededVersionDrawsFourUniformsInOrder) {
  const PsoParams params;
  std::mt19937_64 rng(3);
  std::mt19937_64 copy(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double r1u = uniform(copy), r1v = uniform(copy), r2u = uniform(copy), r2v = uniform(copy);
  const Uv expected = PsoVelocity(params, Uv(0.01, 0.02), Uv(0.1, 0.2), Uv(0.3, -0.1),
                                  Eigen::Vector2d(r1u, r1v), Eigen::Vector2d(r2u, r2v));
  const Uv v = PsoVelocity(params, Uv(0.01, 0.02), Uv(0.1, 0.2), Uv(0.3, -0.1), rng);
  EXPECT_DOUBLE_EQ(v.x(), expected.x());
  EXPECT_DOUBLE_EQ(v.y(), expected.y());
}

}  // namespace
}  // namespace swarmtwin
