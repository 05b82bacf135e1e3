#pragma once
/// The input records of the twin model: what arrives from a robot of any vendor, after the DDS
/// adapter has converted the wire sample. Each is the robots' own message (swarm_messages.hpp, one
/// vocabulary) plus what the wire adds to it: the mission, the world position p_W (world frame W,
/// metres) the robot computed from its uv_S, and the incarnation of the process that wrote it.
/// Plain data, no validation here (see ingest.hpp).
/// `incarnation` names the writing process (the DDS adapter derives it from the writer's
/// participant GUID; 0 = unknown, e.g. in-process): a robot whose records arrive under a new
/// incarnation was restarted, and its sequence numbers start again (see IngestGate).

#include "services/common/id.hpp"
#include "services/messages/swarm_messages.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace swarmtwin {

/// One robot's state (robot/state topic). seq numbers a robot's state messages, increasing.
struct RobotStateRecord : PeerState {
  MissionId mission_id;
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  std::uint64_t samples_sent{0};  ///< cumulative vibration samples the robot has written
  std::uint64_t incarnation{0};
};

/// One vibration sample (robot/sample topic). seq numbers a robot's samples 0, 1, 2, ... (see
/// IngestParams::first_seq); the twin detects duplicates and gaps from it.
struct SampleRecord : Sample {
  MissionId mission_id;
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  std::uint64_t incarnation{0};
};

/// A robot's report of a vibration source (robot/report topic): a candidate (a cue it is tracing)
/// or a confirmed source (its niche agreed). seq numbers a robot's reports 0, 1, 2, ...
struct SourceReportRecord : SourceDeclaration {
  bool confirmed{false};
  MissionId mission_id;
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  std::uint64_t incarnation{0};
};

/// An operator command (mission/command topic).
struct MissionCommandRecord : MissionCommand {
  MissionId mission_id;
};

}  // namespace swarmtwin
