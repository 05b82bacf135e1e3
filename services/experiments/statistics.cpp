#include "services/experiments/statistics.hpp"

#include "services/common/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace swarmtwin::experiments {
namespace {

void RequireFinite(std::span<const double> values, const char* function) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw Error(ErrorCode::kInvalidArgument, std::string(function) + ": values[" +
                                                   std::to_string(i) + "] = " +
                                                   std::to_string(values[i]) +
                                                   " is not finite; every value must be");
    }
  }
}

// Type-7 quantile of already sorted, non-empty values.
double SortedQuantile(const std::vector<double>& sorted, double q) {
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

double Quantile(std::span<const double> values, double q) {
  if (values.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "Quantile: no values; expected at least one");
  }
  if (!(q >= 0.0 && q <= 1.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                "Quantile: q = " + std::to_string(q) + " is outside [0, 1]");
  }
  RequireFinite(values, "Quantile");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  return SortedQuantile(sorted, q);
}

std::optional<Summary> Summarize(std::span<const double> values) {
  RequireFinite(values, "Summarize");
  if (values.empty()) return std::nullopt;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  Summary s;
  s.count = sorted.size();
  s.mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(s.count);
  s.min = sorted.front();
  s.max = sorted.back();
  s.q1 = SortedQuantile(sorted, 0.25);
  s.median = SortedQuantile(sorted, 0.5);
  s.q3 = SortedQuantile(sorted, 0.75);
  const double reach = kWhiskerIqr * (s.q3 - s.q1);
  s.whisker_low = s.q1;
  s.whisker_high = s.q3;
  for (double v : sorted) {
    if (v < s.q1 - reach || v > s.q3 + reach) {
      s.outliers.push_back(v);
      continue;
    }
    s.whisker_low = std::min(s.whisker_low, v);
    s.whisker_high = std::max(s.whisker_high, v);
  }
  return s;
}

double Rate::fraction() const {
  return trials == 0 ? 0.0 : static_cast<double>(successes) / static_cast<double>(trials);
}

std::vector<double> NiceTicks(double low, double high, int target_count) {
  if (!std::isfinite(low) || !std::isfinite(high) || high < low) {
    throw Error(ErrorCode::kInvalidArgument,
                "NiceTicks: [" + std::to_string(low) + ", " + std::to_string(high) +
                    "] is not a finite range with low <= high");
  }
  if (target_count < 2) {
    throw Error(ErrorCode::kInvalidArgument, "NiceTicks: target_count = " +
                                                 std::to_string(target_count) +
                                                 "; expected at least 2");
  }
  if (low == high) {
    const double pad = low == 0.0 ? 1.0 : std::abs(low) * 0.1;
    low = low == 0.0 ? 0.0 : low - pad;
    high = high + pad;
  }
  const double raw = (high - low) / static_cast<double>(target_count - 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * magnitude;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw * (1.0 - 1e-12)) {
      step = m * magnitude;
      break;
    }
  }
  const double first = std::floor(low / step + 1e-9);
  const double last = std::ceil(high / step - 1e-9);
  std::vector<double> ticks;
  for (double i = first; i <= last + 0.5; i += 1.0) {
    double tick = i * step;
    // Round away representation noise (0.30000000000000004) at the step's precision.
    tick = std::round(tick / magnitude * 1e6) / 1e6 * magnitude;
    ticks.push_back(tick == 0.0 ? 0.0 : tick);
  }
  return ticks;
}

}  // namespace swarmtwin::experiments
