#pragma once
/// The one place where the simulator's swarm messages (services/messages/swarm_messages.hpp)
/// meet the wire types generated from idl/. A simulated robot publishes exactly what a real one
/// would: its world position comes from the surface embedding of its (u, v).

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

/// nullopt for an enumerator outside the domain enum (a foreign writer's bug).
std::optional<PeerState> FromSwarmMsg(const msg::RobotState& state);
std::vector<Sample> FromSwarmMsg(const msg::VibrationSampleBatch& batch);
/// Only confirmed reports are declarations; candidates give nullopt.
std::optional<SourceDeclaration> FromSwarmMsg(const msg::SourceReport& report);
std::optional<NicheMessage> FromSwarmMsg(const msg::NicheMessage& message);
std::optional<MissionCommand> FromSwarmMsg(const msg::MissionCommand& command);

}  // namespace swarmtwin::wire
