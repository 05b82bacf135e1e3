#pragma once
/// The robots' side of the wire: their messages (services/messages/swarm_messages.hpp) to and
/// from the types generated from idl/. A simulated robot publishes exactly what a real one would:
/// its world position comes from the surface embedding of its (u, v). Encoding and decoding go
/// through the twin's record conversions (twin_wire.hpp), so each topic has one encoder and one
/// decoder; what a robot adds is the stamping (mission, p_W) and, on receipt, refusing what it
/// must not act on.

#include "services/messages/swarm_messages.hpp"
#include "services/dds/topic_traits.hpp"
#include "services/geometry/surface.hpp"

#include <optional>

namespace swarmtwin::wire {

struct WireContext {
  const Surface* surface{nullptr};
  std::uint32_t mission_id{1};
};

msg::RobotState ToMsg(const PeerState& state, std::uint64_t samples_sent, const WireContext& ctx);
msg::VibrationSampleBatch ToMsg(RobotId robot, std::uint64_t batch_seq,
                                const std::vector<Sample>& samples, const WireContext& ctx);
msg::SourceReport ToMsg(const SourceDeclaration& declaration, const WireContext& ctx);
msg::NicheMessage ToMsg(const NicheMessage& message, const WireContext& ctx);

/// A message as a robot acts on it: nullopt for an enumerator outside the domain enum or a
/// niche partner outside 0..INT32_MAX (a foreign writer's bug), and for a report that is only a
/// candidate (a robot acts on declarations).
std::optional<PeerState> ForRobot(const msg::RobotState& state);
std::vector<Sample> ForRobot(const msg::VibrationSampleBatch& batch);
std::optional<SourceDeclaration> ForRobot(const msg::SourceReport& report);
std::optional<NicheMessage> ForRobot(const msg::NicheMessage& message);
std::optional<MissionCommand> ForRobot(const msg::MissionCommand& command);

}  // namespace swarmtwin::wire
