#pragma once
/// An experiment campaign (paper §6): M trials of each scenario, trial k with mission seed
/// seed0 + k (start positions and every robot's randomness follow from it), run in process
/// (services/sim Mission: the same controller code as over DDS, messages through the in-process
/// transport) on a pool of worker threads, and summarized per scenario as in Fig. 6.
/// Deterministic: the trials' metrics depend only on the scenarios and seeds, never on the
/// number of workers or the order in which trials finish.

#include "services/experiments/statistics.hpp"
#include "services/experiments/trial_metrics.hpp"
#include "services/sim/scenario.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::experiments {

struct CampaignOptions {
  int trials{10};              ///< per scenario (the paper's 10)
  std::uint64_t seed0{1};      ///< trial k runs with seed seed0 + k
  int jobs{0};                 ///< worker threads; 0: std::thread::hardware_concurrency()
  StuckParams stuck;
  /// @throws swarmtwin::Error (kInvalidArgument) for trials outside [1, 100000], negative jobs,
  /// a seed range that overflows, or invalid stuck params.
  void Validate() const;
};

/// Fig. 6 of one scenario: every distribution is over trials (for sources: the trials that found
/// the source), except the time in control states, which is over robots of all trials.
struct ScenarioSummary {
  std::string scenario;
  int trials{0};
  int robots{0};
  CoverageBound bound;
  std::vector<Uv> truth_uv_S;
  std::vector<std::optional<Summary>> error_m;       ///< per source
  std::vector<std::optional<Summary>> time_found_s;  ///< per source
  std::optional<Summary> time_to_threshold_s;
  std::optional<Summary> threshold_to_bound_ratio;
  std::array<std::optional<Summary>, kReportedStates.size()> seconds_in_state;  ///< per robot
  Rate all_sources_found;
  Rate threshold_reached;
  Rate no_robot_stuck;
  int longest_still_ticks{0};  ///< over every robot of every trial
};

/// The summary of one scenario's trials (all of the same scenario, with the same sources).
/// @throws swarmtwin::Error (kInvalidArgument) if trials is empty or the trials disagree in their
/// number of sources.
ScenarioSummary SummarizeScenario(const std::vector<TrialMetrics>& trials, const CoverageBound& bound);

struct ScenarioCampaign {
  std::string path;                  ///< the scenario file
  std::vector<TrialMetrics> trials;  ///< in seed order
  ScenarioSummary summary;
};

struct CampaignResult {
  std::vector<ScenarioCampaign> scenarios;  ///< in the order given
  double wall_s{0.0};                       ///< not part of any deterministic output
  double simulated_s{0.0};                  ///< mission seconds over all trials
  int jobs{0};
};

/// A scenario to run: its file (for reports) and the loaded scenario.
struct CampaignScenario {
  std::string path;
  Scenario scenario;
};

/// Every scenario once per strategy, side by side (scenario-major: s1/paper, s1/sweep, s2/paper,
/// ...), each with controller.strategy set and "/<strategy>" appended to its name, so that one
/// campaign runs them on the same seeds into one table and one set of box plots. No strategies:
/// the scenarios as they are (names unchanged).
std::vector<CampaignScenario> WithStrategies(const std::vector<CampaignScenario>& scenarios,
                                             const std::vector<Strategy>& strategies);

/// Called after each finished trial (from a worker thread, serialized by the runner).
using TrialProgress = std::function<void(const TrialMetrics&, int done, int total)>;

/// Runs every trial of every scenario. A trial that throws stops the campaign: the first error
/// is rethrown after the workers stopped.
/// @throws swarmtwin::Error (kInvalidArgument) for invalid options or scenarios.
CampaignResult RunCampaign(const std::vector<CampaignScenario>& scenarios,
                           const CampaignOptions& options, const TrialProgress& progress = {});

/// The mission configuration of trial `seed` of a scenario, as the campaign runs it: the
/// scenario's config with that seed and one track point per tick (for the stuck check).
MissionConfig TrialConfig(const Scenario& scenario, std::uint64_t seed);

}  // namespace swarmtwin::experiments
