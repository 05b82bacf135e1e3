#pragma once
/// The allowed interval of a parameter and the one message of a value outside it, used by every
/// parameter check of the tree (the controller's table, the scenario's JSON reader):
/// "<name>: expected a number in (0, 10], got 12".

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace swarmtwin {

/// An interval of allowed values, printed like "in (0, 1]" or, unbounded above, "> 0". NaN is in
/// no range; an infinite value only in one whose bound is infinite and closed.
struct Range {
  double min;
  double max;
  bool min_open;
  bool max_open;

  bool Contains(double x) const {
    return (min_open ? x > min : x >= min) && (max_open ? x < max : x <= max);
  }
  std::string Text() const {
    if (max == std::numeric_limits<double>::infinity()) {
      return (min_open ? "> " : ">= ") + FormatNumber(min);
    }
    return std::string("in ") + (min_open ? "(" : "[") + FormatNumber(min) + ", " +
           FormatNumber(max) + (max_open ? ")" : "]");
  }
};

inline Range Closed(double min, double max) { return Range{min, max, false, false}; }
/// (0, max].
inline Range Positive(double max) { return Range{0.0, max, true, false}; }
/// (min, +inf): any finite number above min.
inline Range Above(double min) { return Range{min, std::numeric_limits<double>::infinity(), true, true}; }
/// [min, +inf): any finite number from min.
inline Range AtLeast(double min) { return Range{min, std::numeric_limits<double>::infinity(), false, true}; }

/// "expected a number in (0, 10], got 12" (integer: "expected an integer in [1, 5], got 0").
inline std::string ExpectedText(const Range& range, double got, bool integer = false) {
  return std::string("expected ") + (integer ? "an integer " : "a number ") + range.Text() +
         ", got " + FormatNumber(got);
}

/// @throws swarmtwin::Error (kInvalidArgument) "<name>: expected a number in ..., got ..." unless
/// range.Contains(value) (for an integer parameter, pass integer = true).
inline void RequireIn(double value, const Range& range, std::string_view name, bool integer = false) {
  if (!range.Contains(value)) {
    throw Error(ErrorCode::kInvalidArgument, std::string(name) + ": " + ExpectedText(range, value, integer));
  }
}

}  // namespace swarmtwin
