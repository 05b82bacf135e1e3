#pragma once
/// The simulator's mission result file (`swarmtwin-sim --result FILE.json`, written by
/// result_json.hpp), read: the one reader, for the CLI's report, the campaign's DDS check and the
/// tests. It holds the seed, ticks, end time, time to the coverage threshold, final covered
/// fraction, one entry per ground-truth source, per-robot seconds in each control state and
/// tracks, the coverage curve. Extra keys are ignored (the file is the simulator's output, not a
/// config); a missing required key or a wrong type is an error naming its JSON path.

#include "services/common/control_state.hpp"
#include "services/geometry/surface.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarmtwin {

struct SimTrackPoint {
  double time_s{0.0};
  Uv uv_S{Uv::Zero()};
  ControlState state{ControlState::kRandomWalk};
};

struct SimRobot {
  std::uint32_t robot_id{0};
  SecondsPerState seconds_in_state{};
  std::vector<SimTrackPoint> track;
};

struct SimSource {
  Uv truth_uv_S{Uv::Zero()};
  bool found{false};
  std::optional<Uv> found_uv_S;
  std::optional<double> error_m;
  std::optional<double> time_found_s;
};

struct SimResult {
  std::uint64_t seed{0};
  std::int64_t ticks{0};
  double end_time_s{0.0};
  std::optional<double> time_to_threshold_s;
  double final_covered_fraction{0.0};
  std::vector<SimSource> sources;
  std::vector<SimRobot> robots;
  std::vector<std::pair<double, double>> coverage;  ///< (mission time s, covered fraction)
};

/// @throws swarmtwin::Error (kInvalidArgument) "<path>: expected ..., got ..." for a missing or
/// malformed field.
SimResult ParseSimResult(const nlohmann::json& document);
/// @throws swarmtwin::Error (kNotFound) if the file cannot be read, (kInvalidArgument) for bad
/// JSON, with the file path in front of the message.
SimResult LoadSimResultFile(const std::string& path);

}  // namespace swarmtwin
