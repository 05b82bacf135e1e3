#pragma once
/// The check that the campaign's in-process trials are the missions a DDS run gives: run the
/// simulator executable (swarmtwin-sim, robots talking over real Fast DDS) for one seed and
/// compare its --result JSON with the in-process trial of the same seed — the time to reach the
/// coverage threshold and, per source, found / localization error / time found. The DDS transport
/// delivers a step's messages before the next step (services/sim/dds_transport.hpp), so the two
/// must agree exactly (up to 1e-9 for the rounding of JSON numbers).
/// The simulator uses DDS: run the campaign inside a private network namespace
/// (tests/isolated.sh) when checking.

#include "services/experiments/trial_metrics.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace swarmtwin::experiments {

/// The differences between a simulator result document (services/sim/result_json.hpp, read by
/// services/sim/sim_result.hpp) and the in-process trial, one human-readable line each; empty if
/// they agree. A document that does not read as a mission result is one line naming its JSON path.
std::vector<std::string> CompareWithSimResult(const nlohmann::json& sim_result, const TrialMetrics& trial);

struct DdsCheckResult {
  std::string scenario;
  std::uint64_t seed{0};
  std::vector<std::string> differences;  ///< empty: identical
  double sim_wall_s{0.0};
  bool identical() const { return differences.empty(); }
};

/// Runs `sim_path --scenario scenario_path --seed <trial.seed> --result <work_dir>/...` (its output
/// goes to a log file in work_dir) and compares its result with trial.
/// @throws swarmtwin::Error (kNotFound) if the simulator cannot be started, (kTimeout) if it runs
/// longer than timeout (it is killed), (kInternal) if it exits non-zero (the message holds the
/// tail of its log) or writes no readable result.
DdsCheckResult CheckAgainstDds(const std::string& sim_path, const std::string& scenario_path,
                               const TrialMetrics& trial, const std::string& work_dir,
                               std::chrono::seconds timeout);

}  // namespace swarmtwin::experiments
