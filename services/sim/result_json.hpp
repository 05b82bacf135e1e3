#pragma once
/// A mission result as JSON (the simulator's --result file, read by `swarmtwin report` and the
/// experiment runner). Layout: seed, ticks, end_time_s, all_robots_done, time_to_threshold_s (null if
/// not reached), final_covered_fraction, sources [{truth_uv, found, found_uv, error_m, time_found_s,
/// declared_by, niche_members}], duplicate_declarations, unmatched_declarations, robots [{robot_id,
/// start_uv, seconds_in_state {RW, PSO, DW, CA, NICHE, PAUSED, DONE}, final_state, track [[t, u, v,
/// state index], ...]}], coverage [[t, fraction], ...].

#include "services/sim/mission.hpp"

#include <nlohmann/json.hpp>

namespace swarmtwin::sim {

nlohmann::json ToJson(const MissionResult& result);

}  // namespace swarmtwin::sim
