#pragma once
/// Descriptive statistics for experiment campaigns: quantiles, the summary a table row or a box
/// plot needs (Tukey's box: quartiles, whiskers at the most extreme data within 1.5 IQR of the
/// box, outliers beyond), success rates, and "nice" axis ticks for the plots. Pure functions.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace swarmtwin::experiments {

/// The q-quantile of values by linear interpolation between order statistics (Hyndman & Fan
/// type 7, the default of R and NumPy): position h = (n - 1) q, value x[floor h] + (h - floor h)
/// (x[floor h + 1] - x[floor h]) of the sorted values.
/// @throws swarmtwin::Error (kInvalidArgument) if values is empty, a value is not finite, or q is
/// outside [0, 1].
double Quantile(std::span<const double> values, double q);

/// What a table row and a box plot show of one metric over trials.
struct Summary {
  std::size_t count{0};
  double mean{0.0};
  double min{0.0};
  double q1{0.0};      ///< Quantile(0.25)
  double median{0.0};  ///< Quantile(0.5)
  double q3{0.0};      ///< Quantile(0.75)
  double max{0.0};
  double whisker_low{0.0};   ///< smallest value >= q1 - 1.5 (q3 - q1)
  double whisker_high{0.0};  ///< largest value <= q3 + 1.5 (q3 - q1)
  std::vector<double> outliers;  ///< values outside the whiskers, ascending
};

/// Tukey's 1.5 IQR whisker rule: the conventional box-plot definition (also matplotlib's).
inline constexpr double kWhiskerIqr = 1.5;

/// The summary of values; std::nullopt for no values (a metric no trial produced, e.g. the
/// time to find a source that was never found).
/// @throws swarmtwin::Error (kInvalidArgument) if a value is not finite.
std::optional<Summary> Summarize(std::span<const double> values);

/// k successes out of n trials.
struct Rate {
  std::size_t successes{0};
  std::size_t trials{0};
  /// successes / trials; 0 for no trials.
  double fraction() const;
};

/// Ticks for an axis covering [low, high]: multiples of a step of 1, 2 or 5 × 10^k chosen so that
/// about target_count ticks (at least 2) span the range; the first tick is <= low and the last
/// >= high. A degenerate range (low == high) is widened by 10 % of |low| each way ([0, 1] at 0).
/// @throws swarmtwin::Error (kInvalidArgument) for non-finite bounds, high < low or
/// target_count < 2.
std::vector<double> NiceTicks(double low, double high, int target_count = 5);

}  // namespace swarmtwin::experiments
