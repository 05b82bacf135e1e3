#pragma once
/// Historical telemetry for NASA's Open MCT (clients/openmct): `GET /api/telemetry?key=K&start=MS&end=MS`
/// answers the points of one telemetry key whose log time lies in [start, end], from the
/// mission's recording (Open MCT's UTC time system: ms since the Unix epoch; the recording's log
/// time is the recorder's receive time). `&latest=1` answers only the last point at or before end
/// (Open MCT's "latest" strategy: a LAD table). DDS-free: the recording is behind TelemetrySource.
///
/// Keys (the plugin's dictionary):
///   mission.<field>   field of the merged status: coverage_fraction, sources_confirmed, robots_alive,
///                     robots_lost, samples_accepted, samples_rejected, phase (an enum: its index in
///                     kPhases)
///   robot.<id>.<field> a robot's state: u, v (surface coordinates, m), heading_rad, state (an enum:
///                     its index in kControlStates), samples_sent
///
/// Bounds (each refusal is a 400 naming the value and what is valid, counted in
/// swarmtwin_gateway_telemetry_requests_total{result}): start and end whole ms in
/// [0, 18446744073708] (their ns fit 64 bits) with start <= end, end - start at most kMaxRangeMs, and at most kMaxPoints points
/// in the answer (a narrower range is asked for). Without a recording: 404 naming --history.
///
/// Threads: Handle is called from the web server's threads; it holds no state of its own beyond
/// the counters (thread-safe), and the source must be thread-safe.

#include "clients/gateway/gateway_core.hpp"

#include <nlohmann/json.hpp>
#include <prometheus/counter.h>
#include <prometheus/registry.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin::gateway {

/// One parsed telemetry key.
struct TelemetryKey {
  enum class Subject : std::uint8_t { kMission, kRobot };
  Subject subject{Subject::kMission};
  std::uint32_t robot_id{0};  ///< kRobot only
  std::string field;          ///< one of kMissionFields or kRobotFields
};

inline constexpr std::array<std::string_view, 7> kMissionFields{
    "coverage_fraction", "sources_confirmed", "robots_alive", "robots_lost", "samples_accepted", "samples_rejected",
    "phase"};
inline constexpr std::array<std::string_view, 5> kRobotFields{"u", "v", "heading_rad", "state", "samples_sent"};
/// The enums' values, in the order of their indices (idl/twin.idl MissionPhase, idl/common.idl ControlState).
inline constexpr std::array<std::string_view, 5> kPhases{"PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"};
inline constexpr std::array<std::string_view, 7> kControlStates{"RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE"};

/// Parses "mission.coverage_fraction" or "robot.3.u".
/// @throws swarmtwin::Error (kInvalidArgument) naming the key and the valid forms and fields.
TelemetryKey ParseTelemetryKey(std::string_view text);
/// The key's value in a status (mission keys) or robot state (robot keys) in the channels' JSON
/// shapes; enums as their index; nullopt if the message lacks it.
std::optional<double> TelemetryValue(const TelemetryKey& key, const nlohmann::json& message);

/// One point: log time (ms since the Unix epoch), the value, the recording's mission clock.
struct TelemetryPoint {
  double utc_ms{0};
  double value{0};
  double mission_s{0};
};

/// Where historical points come from (RecordingTimeline: the mission's recording). Thread-safe.
class TelemetrySource {
 public:
  virtual ~TelemetrySource() = default;
  /// Appends at most `max` points of key with log time in [start_ns, end_ns] to *out, in time
  /// order; returns how many the range holds (which may exceed max).
  virtual std::size_t Points(const TelemetryKey& key, std::uint64_t start_ns, std::uint64_t end_ns, std::size_t max,
                             std::vector<TelemetryPoint>* out) = 0;
  /// The last point of key at or before end_ns.
  virtual std::optional<TelemetryPoint> Latest(const TelemetryKey& key, std::uint64_t end_ns) = 0;
};

class TelemetryApi {
 public:
  /// The longest range one request may ask for: 31 days.
  static constexpr std::uint64_t kMaxRangeMs = 31ull * 24 * 3600 * 1000;
  /// The most points one answer may hold (a whole Scenario I mission's statuses are a few thousand).
  static constexpr std::size_t kMaxPoints = 200000;

  /// source null: the gateway has no recording (every request with a valid key is a 404 naming
  /// --history). The registry and source must outlive this.
  TelemetryApi(TelemetrySource* source, prometheus::Registry& registry);

  /// GET /api/telemetry.
  HttpResponse Handle(const HttpRequest& request);

 private:
  HttpResponse Refuse(int status, const std::string& result, const std::string& message);

  TelemetrySource* source_;
  prometheus::Family<prometheus::Counter>* requests_;
};

}  // namespace swarmtwin::gateway
