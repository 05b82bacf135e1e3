#pragma once
/// The control states of a robot (paper, Algorithm 1), plus the states an operator or the mission
/// end puts it in. The numeric values match the IDL enum swarmtwin::msg::ControlState.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace swarmtwin {

enum class ControlState : int {
  kRandomWalk = 0,          ///< RW: Lévy random walk, global search
  kPso = 1,                 ///< PSO: multi-modal particle swarm step towards a cue
  kDirectedWalk = 2,        ///< DW: walk to the least covered area after declaring a source
  kCollisionAvoidance = 3,  ///< CA: potential-field repulsion from walls, obstacles, robots
  kNicheApproach = 4,       ///< recruited into a niche, walking to the partner's cue
  kPaused = 5,              ///< held by an operator command
  kDone = 6,                ///< mission complete or aborted; the robot stands still
};

inline constexpr std::size_t kControlStateCount = 7;
using SecondsPerState = std::array<double, kControlStateCount>;

constexpr std::string_view ToString(ControlState state) {
  constexpr std::array<std::string_view, kControlStateCount> kNames{
      "RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE"};
  return kNames[static_cast<std::size_t>(state)];
}

constexpr std::optional<ControlState> ControlStateFromIndex(int index) {
  if (index < 0 || index >= static_cast<int>(kControlStateCount)) return std::nullopt;
  return static_cast<ControlState>(index);
}

}  // namespace swarmtwin
