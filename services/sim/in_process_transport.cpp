#include "services/sim/in_process_transport.hpp"

#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {

InProcessTransport::InProcessTransport(const std::vector<RobotId>& robots) {
  for (const RobotId& robot : robots) {
    if (!delivered_.emplace(robot, SwarmInbox{}).second) {
      throw Error(ErrorCode::kInvalidArgument,
                  "InProcessTransport: duplicate robot id " + std::to_string(robot.value()));
    }
  }
}

SwarmInbox& InProcessTransport::InboxOf(RobotId robot, const char* operation) {
  const auto it = delivered_.find(robot);
  if (it == delivered_.end()) {
    throw Error(ErrorCode::kNotFound, std::string("InProcessTransport::") + operation +
                                          ": unknown robot id " + std::to_string(robot.value()));
  }
  return it->second;
}

void InProcessTransport::Publish(const SwarmOutbox& outbox) {
  // The sender need not be one of this transport's robots: a DDS transport routes the messages
  // of robots in other processes through here too.
  pending_.push_back(outbox);
}

void InProcessTransport::EndStep(std::int64_t /*step*/) {
  for (const SwarmOutbox& outbox : pending_) {
    for (auto& [robot, inbox] : delivered_) {
      if (robot == outbox.robot_id) continue;
      if (outbox.state) inbox.states.push_back(*outbox.state);
      inbox.samples.insert(inbox.samples.end(), outbox.samples.begin(), outbox.samples.end());
      inbox.declarations.insert(inbox.declarations.end(), outbox.declarations.begin(),
                                outbox.declarations.end());
      for (const NicheMessage& message : outbox.niche_messages) {
        if (message.to == robot) inbox.niche_messages.push_back(message);
      }
    }
  }
  pending_.clear();
}

SwarmInbox InProcessTransport::Collect(RobotId robot) {
  SwarmInbox& inbox = InboxOf(robot, "Collect");
  SwarmInbox taken = std::move(inbox);
  inbox = SwarmInbox{};
  SortForDelivery(taken);
  return taken;
}

void InProcessTransport::InjectCommand(const MissionCommand& command) {
  for (auto& [robot, inbox] : delivered_) inbox.commands.push_back(command);
}

}  // namespace swarmtwin
