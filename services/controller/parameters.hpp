#pragma once
/// The controller's parameter table: every tunable member of ControllerParams once, with the key a
/// scenario file gives it under "controller", its range, unit and meaning. From it come
/// ControllerParams::Validate, the scenario reader's "controller" object (services/sim/scenario.cpp)
/// and the key list of services/controller/README.md (kept equal by parameters_test). A new
/// parameter is a member with its default (and the reason for it) in its struct, and one row here.
///
/// Not in the table: motion (the body's limits, from "robots"/"body"), coverage_threshold (the
/// mission site's) and strategy (a name, read beside the table).
///
/// Thread-safe: the table is immutable after its first use.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "services/common/range.hpp"
#include "services/controller/controller.hpp"

namespace swarmtwin {

enum class ParameterKind { kNumber, kInteger, kBool };

struct ControllerParameter {
  std::string_view key;  ///< dotted path under "controller": "sweep.lane_spacing_m"
  ParameterKind kind;
  Range range;             ///< of a number or an integer; a bool's is [0, 1]
  std::string_view unit;   ///< "m", "rad", "m/s^2", "steps", "sigma" (noise σ), "" for a pure number
  std::string_view meaning;
  /// A bound that another value sets (levy.max_length_m above levy.min_length_m), or nullptr:
  /// narrows `range` to what `params` allows, and bound_text says which value in the docs.
  Range (*bound)(const Range& range, const ControllerParams& params){nullptr};
  std::string_view bound_text{};
  double (*get)(const ControllerParams& params){nullptr};
  void (*set)(ControllerParams& params, double value){nullptr};

  /// The range of this parameter's value in params (range narrowed by bound).
  Range RangeIn(const ControllerParams& params) const { return bound ? bound(range, params) : range; }
  /// "expected a number in (0, 10], got 12" if get(params) is outside RangeIn(params); "" if in it.
  std::string Check(const ControllerParams& params) const;
};

/// Every row, in the order of the documented key list.
std::span<const ControllerParameter> ControllerParameters();

/// The names directly under a dotted prefix ("" for the top, "sweep." for the sweep's), each
/// once, in table order: a key's next segment.
std::vector<std::string> ControllerParameterNamesUnder(std::string_view prefix);

/// The README's key list: one Markdown table row per parameter (key, default, range, unit,
/// meaning), defaults from a default-constructed ControllerParams.
std::string ControllerParametersMarkdown();

}  // namespace swarmtwin
