#pragma once
/// A loss-free, lockstep SwarmTransport inside one process: what is published in a tick is
/// delivered to every other robot at EndStep (niche messages only to their addressee; nobody
/// receives its own messages). For tests and experiment runners, and as the router inside the DDS
/// transport (which also publishes the messages of remote robots through it). Not thread-safe.

#include <map>
#include <vector>

#include "services/sim/swarm_transport.hpp"

namespace swarmtwin {

class InProcessTransport final : public SwarmTransport {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) for duplicate ids.
  explicit InProcessTransport(const std::vector<RobotId>& robots);

  void Publish(const SwarmOutbox& outbox) override;
  void EndStep(std::int64_t step) override;
  SwarmInbox Collect(RobotId robot) override;

  /// An operator command, delivered to every robot at its next Collect.
  void InjectCommand(const MissionCommand& command);

 private:
  SwarmInbox& InboxOf(RobotId robot, const char* operation);
  std::map<RobotId, SwarmInbox> delivered_;
  std::vector<SwarmOutbox> pending_;
};

}  // namespace swarmtwin
