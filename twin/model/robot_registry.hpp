#pragma once
/// The robot registry: the last state of every robot, its liveness and its time per control state.
/// Liveness is a lease on the wall clock (std::chrono::steady_clock, passed in as `now` so that
/// tests need no sleeps): a robot not heard from (any valid record) within the lease becomes LOST,
/// and comes back as soon as it is heard again. Time per control state comes from the robot's own
/// cumulative counters in its latest state, so a lost state message loses nothing.
/// Thread-compatible, not thread-safe.

#include "services/common/control_state.hpp"
#include "services/common/id.hpp"
#include "services/messages/records.hpp"

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace swarmtwin {

using SteadyTime = std::chrono::steady_clock::time_point;

struct RobotRegistryParams {
  /// A robot silent for longer than this is LOST. 5 s: robots publish a state per gait cycle
  /// (≈ 3 s) and samples more often, so one missed cycle is tolerated, two are not.
  std::chrono::steady_clock::duration lease{std::chrono::seconds(5)};
};

/// What the twin knows about one robot.
struct RobotView {
  RobotStateRecord state;            ///< the latest accepted state
  bool lost{false};                  ///< not heard from within the lease
  SteadyTime last_heard{};           ///< wall clock of the latest valid record of this robot
  std::uint64_t states_received{0};  ///< accepted states
};

class RobotRegistry {
 public:
  /// Plain state, for checkpoints (wall-clock times are not saved: they mean nothing to another
  /// process). A restored robot is LOST until it is heard again.
  struct RobotState {
    RobotStateRecord state;
    std::uint64_t states_received{0};
  };

  /// @throws swarmtwin::Error (kInvalidArgument) for a lease <= 0.
  explicit RobotRegistry(RobotRegistryParams params = {});

  /// Stores a validated state (see IngestGate) and renews the robot's lease.
  /// Returns true if the robot was new or came back from LOST.
  bool Update(const RobotStateRecord& state, SteadyTime now);
  /// Renews the lease of a known robot (a sample or report from it). Returns true if it came
  /// back from LOST. A robot never seen in a state is not registered by this.
  bool Heard(RobotId robot_id, SteadyTime now);
  /// Marks robots whose lease ran out as LOST. Returns true if any robot became LOST.
  bool ExpireLeases(SteadyTime now);

  /// All robots, sorted by id.
  std::vector<RobotView> robots() const;
  /// The robot with this id, or nullptr.
  const RobotView* Find(RobotId robot_id) const;
  std::size_t size() const { return robots_.size(); }
  std::size_t alive_count() const;
  std::size_t lost_count() const;
  /// Alive robots per control state (of their latest state), indexed by ControlState.
  std::array<std::size_t, kControlStateCount> alive_by_state() const;
  /// Σ over all robots (alive and lost) of their cumulative seconds per control state.
  SecondsPerState seconds_by_state() const;

  const RobotRegistryParams& params() const { return params_; }
  std::vector<RobotState> state() const;
  /// Replaces the registry; every restored robot is LOST until heard.
  /// @throws swarmtwin::Error (kInvalidArgument) if a robot appears twice.
  void Restore(const std::vector<RobotState>& robots);

 private:
  RobotRegistryParams params_;
  std::map<RobotId, RobotView> robots_;
};

}  // namespace swarmtwin
