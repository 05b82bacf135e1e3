#include "services/controller/levy_walk.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

TEST(LevyWalkTest, InverseCdfHitsTheBoundsAndInvertsTheCdf) {
  const LevyWalkParams params;
  EXPECT_DOUBLE_EQ(LevyLengthFromUniform(params, 0.0), params.min_length_m);
  EXPECT_NEAR(LevyLengthFromUniform(params, 1.0), params.max_length_m, 1e-12);
  for (double u : {0.1, 0.5, 0.9, 0.99}) {
    EXPECT_NEAR(LevyCdf(params, LevyLengthFromUniform(params, u)), u, 1e-12) << u;
  }
}

TEST(LevyWalkTest, CdfOfMuTwoIsTheTruncatedPowerLaw) {
  // mu = 2 on [a, b]: F(L) = (1/a - 1/L) / (1/a - 1/b).
  const LevyWalkParams params{2.0, 0.1, 4.0};
  const double l = 0.5;
  EXPECT_NEAR(LevyCdf(params, l), (10.0 - 2.0) / (10.0 - 0.25), 1e-12);
}

TEST(LevyWalkTest, SampledLengthsFollowThePowerLaw) {
  const LevyWalkParams params{2.0, 0.1, 4.0};
  std::mt19937_64 rng(7);
  constexpr int kSamples = 200000;
  std::vector<double> lengths;
  lengths.reserve(kSamples);
  double sum = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    lengths.push_back(SampleLevyLength(params, rng));
    sum += lengths.back();
  }
  EXPECT_TRUE(std::all_of(lengths.begin(), lengths.end(), [&](double l) {
    return l >= params.min_length_m && l <= params.max_length_m;
  }));
  // Mean ln(b/a) / (1/a - 1/b) = 0.3784 for mu = 2 on [0.1, 4]; the standard error is < 0.002.
  EXPECT_NEAR(LevyMeanLength(params), 0.37838, 1e-4);
  EXPECT_NEAR(sum / kSamples, LevyMeanLength(params), 0.01);
  // Empirical CDF at a few lengths (Kolmogorov–Smirnov style, 200k samples: error ~ 0.003).
  std::sort(lengths.begin(), lengths.end());
  for (double l : {0.12, 0.2, 0.5, 1.0, 2.0}) {
    const double empirical =
        static_cast<double>(std::upper_bound(lengths.begin(), lengths.end(), l) - lengths.begin()) /
        kSamples;
    EXPECT_NEAR(empirical, LevyCdf(params, l), 0.005) << l;
  }
  // Heavy tail: a Lévy walk makes long relocations (P(L > 1 m) = 7.7 % for these bounds).
  EXPECT_NEAR(1.0 - LevyCdf(params, 1.0), 0.0769, 1e-3);
}

TEST(LevyWalkTest, SmallerExponentGivesLongerWalks) {
  EXPECT_GT(LevyMeanLength(LevyWalkParams{1.5, 0.1, 4.0}),
            LevyMeanLength(LevyWalkParams{2.0, 0.1, 4.0}));
}

}  // namespace
}  // namespace swarmtwin
