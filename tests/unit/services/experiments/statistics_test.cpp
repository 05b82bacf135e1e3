#include "services/experiments/statistics.hpp"

#include "services/common/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <limits>
#include <vector>

namespace swarmtwin::experiments {
namespace {

std::string ThrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(Quantile, InterpolatesLinearlyBetweenOrderStatistics) {
  const std::vector<double> values{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(Quantile(values, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(values, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(Quantile(values, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(values, 1.0), 4.0);
}

TEST(Quantile, OfOneValueIsThatValue) {
  const std::vector<double> values{7.5};
  EXPECT_DOUBLE_EQ(Quantile(values, 0.9), 7.5);
}

TEST(Quantile, RejectsNoValues) {
  EXPECT_EQ(ThrownMessage([] { Quantile({}, 0.5); }), "Quantile: no values; expected at least one");
}

TEST(Quantile, RejectsQOutsideTheUnitInterval) {
  const std::vector<double> values{1.0};
  EXPECT_NE(ThrownMessage([&] { Quantile(values, 1.5); }).find("q = 1.5"), std::string::npos);
}

TEST(Summarize, OfNoValuesIsAbsent) { EXPECT_FALSE(Summarize({}).has_value()); }

TEST(Summarize, RejectsANonFiniteValueNamingIt) {
  const std::vector<double> values{1.0, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_NE(ThrownMessage([&] { Summarize(values); }).find("Summarize: values[1] = nan is not finite"),
            std::string::npos);
}

TEST(Summarize, GivesMeanQuartilesAndExtremes) {
  const std::vector<double> values{5.0, 1.0, 4.0, 2.0, 3.0};
  const auto s = Summarize(values);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->count, 5u);
  EXPECT_DOUBLE_EQ(s->mean, 3.0);
  EXPECT_DOUBLE_EQ(s->min, 1.0);
  EXPECT_DOUBLE_EQ(s->q1, 2.0);
  EXPECT_DOUBLE_EQ(s->median, 3.0);
  EXPECT_DOUBLE_EQ(s->q3, 4.0);
  EXPECT_DOUBLE_EQ(s->max, 5.0);
  EXPECT_DOUBLE_EQ(s->whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(s->whisker_high, 5.0);
  EXPECT_TRUE(s->outliers.empty());
}

TEST(Summarize, MarksValuesBeyondOneAndAHalfIqrAsOutliersAndStopsTheWhiskerBefore) {
  // q1 = 2, q3 = 4: the fences are -1 and 7.
  const std::vector<double> values{1.0, 2.0, 3.0, 4.0, 100.0};
  const auto s = Summarize(values);
  ASSERT_TRUE(s.has_value());
  EXPECT_DOUBLE_EQ(s->whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(s->whisker_high, 4.0);
  EXPECT_EQ(s->outliers, std::vector<double>{100.0});
  EXPECT_DOUBLE_EQ(s->max, 100.0);
}

TEST(Rate, IsSuccessesOverTrialsAndZeroWithoutTrials) {
  EXPECT_DOUBLE_EQ((Rate{3, 4}).fraction(), 0.75);
  EXPECT_DOUBLE_EQ((Rate{0, 0}).fraction(), 0.0);
}

TEST(NiceTicks, SpanTheRangeInStepsOfOneTwoOrFiveTimesAPowerOfTen) {
  for (const auto& [low, high] : std::vector<std::pair<double, double>>{
           {0.0, 407.0}, {0.0, 0.3}, {12.0, 13.7}, {-5.0, 5.0}, {0.0, 14400.0}}) {
    const std::vector<double> ticks = NiceTicks(low, high, 5);
    ASSERT_GE(ticks.size(), 2u);
    EXPECT_LE(ticks.front(), low);
    EXPECT_GE(ticks.back(), high);
    const double step = ticks[1] - ticks[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1.0) < 1e-6 || std::abs(mantissa - 2.0) < 1e-6 ||
                std::abs(mantissa - 5.0) < 1e-6)
        << "step " << step << " for [" << low << ", " << high << "]";
    for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-9 * step);
  }
}

TEST(NiceTicks, GiveRoundLabels) {
  const std::vector<double> ticks = NiceTicks(0.0, 0.3, 4);
  ASSERT_EQ(ticks.size(), 4u);
  char label[32];
  std::snprintf(label, sizeof label, "%g", ticks[3]);
  EXPECT_STREQ(label, "0.3");
}

TEST(NiceTicks, WidenADegenerateRange) {
  const std::vector<double> ticks = NiceTicks(0.0, 0.0, 5);
  EXPECT_LE(ticks.front(), 0.0);
  EXPECT_GE(ticks.back(), 1.0);
}

TEST(NiceTicks, RejectAnInvertedRange) {
  EXPECT_NE(ThrownMessage([] { NiceTicks(2.0, 1.0, 5); }).find("NiceTicks: [2.000000, 1.000000]"),
            std::string::npos);
}

}  // namespace
}  // namespace swarmtwin::experiments
