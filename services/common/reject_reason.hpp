#pragma once
/// Why the twin's ingest gate rejected a record (twin/model/ingest.hpp). Shared with the clients,
/// which name the reasons of MissionStatus.rejected_by_reason; the order is the wire contract's
/// (REJECT_REASON_COUNT in idl/twin.idl, the table in idl/README.md).

#include <array>
#include <cstddef>
#include <string_view>

namespace swarmtwin {

enum class RejectReason : int {
  kUnknownMission = 0,      ///< mission id differs from the twin's
  kNotFinite = 1,           ///< NaN or infinity in any number
  kOffSurface = 2,          ///< p_W not on the surface, uv_S outside the patch, or they disagree
  kInsideObstacle = 3,      ///< uv_S inside (or on the edge of) an obstacle
  kAmplitudeOutOfRange = 4, ///< amplitude / peak negative or above IngestParams::max_amplitude_mps2
  kNegativeTime = 5,        ///< mission_time_s < 0
  kTimeBackwards = 6,       ///< a newer state of a robot with an older mission time
  kInvalidValue = 7,        ///< an enum or robot id out of range, negative seconds, seq >= max_seq
  kTimeOutOfRange = 8,      ///< mission_time_s above max_mission_time_s or too far ahead of the clock
  kCounterBackwards = 9,    ///< a cumulative counter (seconds_in_state, samples_sent) decreased
  kTooManyRobots = 10,      ///< a robot beyond IngestParams::max_robots
};
inline constexpr std::size_t kRejectReasonCount = 11;

/// Short stable name of a reason ("unknown_mission", "not_finite", ...), for logs, tables and
/// metric labels.
constexpr std::string_view ToString(RejectReason reason) {
  constexpr std::array<std::string_view, kRejectReasonCount> kNames{
      "unknown_mission", "not_finite",     "off_surface",       "inside_obstacle",
      "amplitude_out_of_range", "negative_time", "time_backwards", "invalid_value",
      "time_out_of_range", "counter_backwards", "too_many_robots"};
  const auto i = static_cast<std::size_t>(reason);
  return i < kRejectReasonCount ? kNames[i] : "unknown_reason";
}

}  // namespace swarmtwin
