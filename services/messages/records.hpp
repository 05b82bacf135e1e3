#pragma once
/// The input records of the twin model: what arrives from a robot of any vendor, after the DDS
/// adapter has converted the wire sample. Plain data, no validation here (see ingest.hpp).
/// Positions: p_W in the world frame W (metres), uv_S in surface coordinates (metres).
/// Mission time is the swarm's shared simulated or real mission clock, seconds since mission start.
/// `incarnation` names the process that wrote a record (the DDS adapter derives it from the
/// writer's participant GUID; 0 = unknown, e.g. in-process): a robot whose records arrive under a
/// new incarnation was restarted, and its sequence numbers start again (see IngestGate).

#include "services/common/control_state.hpp"
#include "services/common/id.hpp"
#include "services/common/mission_command.hpp"
#include "services/geometry/surface.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace swarmtwin {

/// One robot's state (robot/state topic). seq numbers a robot's state messages, increasing.
struct RobotStateRecord {
  RobotId robot_id;
  MissionId mission_id;
  std::uint64_t seq{0};
  double mission_time_s{0.0};
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  Uv uv_S{Uv::Zero()};
  double heading_rad{0.0};  ///< heading in the (u, v) tangent plane, from +u towards +v
  ControlState control_state{ControlState::kRandomWalk};
  std::optional<RobotId> niche_partner;
  /// Cumulative seconds the robot has spent in each control state since mission start, indexed by
  /// ControlState. Cumulative so that a lost state message loses nothing.
  SecondsPerState seconds_in_state{};
  std::uint64_t samples_sent{0};  ///< cumulative vibration samples the robot has written
  std::uint64_t incarnation{0};
};

/// One vibration sample (robot/sample topic). seq numbers a robot's samples 0, 1, 2, ... (see
/// IngestParams::first_seq); the twin detects duplicates and gaps from it.
struct SampleRecord {
  RobotId robot_id;
  MissionId mission_id;
  std::uint64_t seq{0};
  double mission_time_s{0.0};
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  Uv uv_S{Uv::Zero()};
  double amplitude_mps2{0.0};  ///< peak acceleration amplitude sensed at uv_S, m/s²
  std::uint64_t incarnation{0};
};

/// A robot's report of a vibration source (robot/report topic): a candidate (a cue it is tracing)
/// or a confirmed source (its niche agreed). seq numbers a robot's reports 0, 1, 2, ...
struct SourceReportRecord {
  RobotId robot_id;
  MissionId mission_id;
  std::uint64_t seq{0};
  bool confirmed{false};
  double mission_time_s{0.0};
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  Uv uv_S{Uv::Zero()};
  double peak_mps2{0.0};              ///< the peak amplitude the robot measured near the source
  std::vector<RobotId> niche_members;  ///< the robots of the reporting niche (may include itself)
  std::uint64_t incarnation{0};
};

/// An operator command (mission/command topic).
struct MissionCommandRecord {
  MissionId mission_id;
  MissionCommandKind kind{MissionCommandKind::kStart};
};

}  // namespace swarmtwin
