#pragma once
/// Which walking behaviour a controller runs between source localisations (`controller.strategy`
/// in a scenario file): the paper's Lévy random walk + directed walk with potential-field
/// collision avoidance, or the coverage-efficient sweep of shares of a boustrophedon plan with
/// right-of-way rules between robots (services/controller/sweep.hpp). Source search (cue, PSO,
/// niching, confirmation) is the paper's in both, with the changes a walk's NicheRules name. Each
/// strategy is a WalkBehaviour (services/controller/paper_walk.hpp, sweep_walk.hpp).

#include <optional>
#include <string_view>

namespace swarmtwin {

enum class Strategy { kPaper, kSweep };

constexpr std::string_view ToString(Strategy strategy) {
  return strategy == Strategy::kPaper ? "paper" : "sweep";
}

/// "paper" or "sweep"; nullopt for anything else.
constexpr std::optional<Strategy> StrategyFromString(std::string_view name) {
  if (name == "paper") return Strategy::kPaper;
  if (name == "sweep") return Strategy::kSweep;
  return std::nullopt;
}

/// The names StrategyFromString accepts, for error messages.
inline constexpr std::string_view kStrategyNames = "\"paper\", \"sweep\"";

}  // namespace swarmtwin
