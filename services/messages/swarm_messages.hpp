#pragma once
/// The domain messages robots of a swarm exchange, as plain structs (no DDS): the one vocabulary
/// of the tree. The twin's input records (records.hpp) are these messages plus what the wire adds
/// to them. services/wire converts both to and from the IDL types; the in-process transport moves
/// these as they are. Positions are surface coordinates uv_S in metres, times mission time in
/// seconds since mission start (the field names are the IDL's).

#include <cstdint>
#include <optional>
#include <vector>

#include "services/common/control_state.hpp"
#include "services/common/id.hpp"
#include "services/common/mission_command.hpp"
#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// What a robot tells the swarm about itself once per gait cycle (used for collision avoidance,
/// niche recruitment and by the twin).
struct PeerState {
  RobotId robot_id;
  std::uint64_t seq{0};  ///< per-robot, +1 per published state
  double mission_time_s{0.0};
  Uv uv_S{0.0, 0.0};
  double heading_rad{0.0};                        ///< in the (u, v) plane, from +u towards +v
  ControlState control_state{ControlState::kRandomWalk};  ///< the state of the step just taken
  std::optional<RobotId> niche_partner;                   ///< set while in a two-robot niche
  /// Cumulative seconds the robot has spent in each control state since mission start, indexed by
  /// ControlState. Cumulative so that a lost state message loses nothing.
  SecondsPerState seconds_in_state{};
};

/// One vibration reading: the peak acceleration amplitude a robot sensed at uv_S.
struct Sample {
  RobotId robot_id;
  std::uint64_t seq{0};  ///< per-robot, +1 per sample
  double mission_time_s{0.0};
  Uv uv_S{0.0, 0.0};
  double amplitude_mps2{0.0};
};

/// A failure source reported by the niche that localised it: on the robots' side always a
/// confirmed declaration (a twin record may also be a candidate, SourceReportRecord::confirmed).
struct SourceDeclaration {
  RobotId robot_id;      ///< the declaring robot
  std::uint64_t seq{0};  ///< per-robot, +1 per declaration
  double mission_time_s{0.0};
  Uv uv_S{0.0, 0.0};      ///< best estimate of the source position
  double peak_mps2{0.0};  ///< highest amplitude the niche sensed
  std::vector<RobotId> niche_members;
  /// A refinement: the seq of this robot's earlier declaration whose position uv_S corrects (the
  /// source is the same; peak and niche as declared then). Empty for a new declaration.
  std::optional<std::uint64_t> refines_seq;
};

enum class NicheMessageKind : int {
  kRequest = 0,  ///< from the robot that entered PSO to the neighbour it recruits
  kAccept = 1,   ///< the recruit joins the niche
  kDecline = 2,  ///< the recruit is busy
  kRelease = 3,  ///< the niche is dissolved without a declaration
};

/// Robot-to-robot niche negotiation. Every robot may see every niche message; a robot acts only
/// on those addressed `to` it.
struct NicheMessage {
  NicheMessageKind kind{NicheMessageKind::kRequest};
  RobotId from;
  RobotId to;
  std::uint64_t niche_id{0};  ///< chosen by the requester: (requester id << 32) | counter
  std::uint64_t seq{0};       ///< per-sender, +1 per niche message (deterministic ordering)
  Uv target_uv_S{0.0, 0.0};   ///< request: where the requester picked up the cue
  double mission_time_s{0.0};
};

/// An operator command to every robot.
struct MissionCommand {
  MissionCommandKind kind{MissionCommandKind::kStart};
  std::uint64_t seq{0};  ///< the command's id (the IDL's command_id)
  double mission_time_s{0.0};
};

/// Everything one robot publishes in one step.
struct SwarmOutbox {
  RobotId robot_id;
  std::optional<PeerState> state;
  std::vector<Sample> samples;
  std::vector<SourceDeclaration> declarations;
  std::vector<NicheMessage> niche_messages;
};

/// Everything delivered to one robot since its previous step. A transport delivers in the order
/// of SortForDelivery (services/sim/swarm_transport.hpp) so that a mission is reproducible over
/// any transport. A robot ignores its own messages and niche messages not addressed to it.
struct SwarmInbox {
  std::vector<PeerState> states;
  std::vector<Sample> samples;
  std::vector<SourceDeclaration> declarations;
  std::vector<NicheMessage> niche_messages;
  std::vector<MissionCommand> commands;
};

}  // namespace swarmtwin
