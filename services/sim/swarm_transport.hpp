#pragma once
/// The seam between the lockstep simulation and whatever carries the swarm's messages: an
/// in-process queue for tests and experiment runners, DDS for the distributed simulator.

#include <cstdint>

#include "services/common/id.hpp"
#include "services/messages/swarm_messages.hpp"

namespace swarmtwin {

/// How robots' messages travel. The mission calls, every tick k:
///   for each robot: Collect(robot) ... Publish(outbox of robot)
///   EndStep(k)
/// A transport delivers everything published in tick k to the Collect calls of tick k + 1 and
/// nothing earlier, so that the order in which robots are stepped does not matter.
/// Implementations are used from the mission's thread only.
class SwarmTransport {
 public:
  virtual ~SwarmTransport() = default;
  /// Sends one robot's messages of the current tick (states, samples, declarations to all
  /// robots; niche messages at least to their addressee).
  virtual void Publish(const SwarmOutbox& outbox) = 0;
  /// Ends tick `step`: returns once everything published in this tick has been delivered
  /// (a DDS transport waits here for the lockstep barrier; loss-free delivery is assumed).
  /// @throws swarmtwin::Error (kTimeout) if delivery cannot be confirmed.
  virtual void EndStep(std::int64_t step) = 0;
  /// Everything delivered to `robot` since its previous Collect, sorted by SortForDelivery.
  /// Operator commands come along in `commands`.
  /// @throws swarmtwin::Error (kNotFound) for a robot the transport does not know.
  virtual SwarmInbox Collect(RobotId robot) = 0;
};

/// The canonical delivery order: states, samples and declarations by (robot id, seq), niche
/// messages by (sender, seq), commands by seq. Any transport that sorts this way gives the same
/// mission for the same seed.
void SortForDelivery(SwarmInbox& inbox);

}  // namespace swarmtwin
