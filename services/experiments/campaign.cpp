#include "services/experiments/campaign.hpp"

#include "services/common/error.hpp"
#include "services/sim/mission.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

namespace swarmtwin::experiments {
namespace {

struct TrialTask {
  std::size_t scenario{0};
  std::size_t trial{0};
};

std::vector<double> Collect(const std::vector<TrialMetrics>& trials,
                            const std::function<std::optional<double>(const TrialMetrics&)>& get) {
  std::vector<double> values;
  for (const TrialMetrics& t : trials) {
    if (const auto v = get(t)) values.push_back(*v);
  }
  return values;
}

}  // namespace

void CampaignOptions::Validate() const {
  constexpr int kMaxTrials = 100000;
  if (trials < 1 || trials > kMaxTrials) {
    throw Error(ErrorCode::kInvalidArgument, "CampaignOptions::trials: expected an integer in [1, " +
                                                 std::to_string(kMaxTrials) + "], got " +
                                                 std::to_string(trials));
  }
  if (jobs < 0) {
    throw Error(ErrorCode::kInvalidArgument,
                "CampaignOptions::jobs: expected an integer >= 0 (0: one per hardware thread), got " +
                    std::to_string(jobs));
  }
  if (seed0 > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(trials)) {
    throw Error(ErrorCode::kInvalidArgument, "CampaignOptions::seed0: " + std::to_string(seed0) +
                                                 " + trials overflows a 64-bit seed");
  }
  stuck.Validate();
}

std::vector<CampaignScenario> WithStrategies(const std::vector<CampaignScenario>& scenarios,
                                             const std::vector<Strategy>& strategies) {
  if (strategies.empty()) return scenarios;
  std::vector<CampaignScenario> result;
  for (const CampaignScenario& s : scenarios) {
    for (const Strategy strategy : strategies) {
      CampaignScenario copy = s;
      copy.scenario.config.controller.strategy = strategy;
      copy.scenario.site.name += "/" + std::string(ToString(strategy));
      result.push_back(std::move(copy));
    }
  }
  return result;
}

MissionConfig TrialConfig(const Scenario& scenario, std::uint64_t seed) {
  MissionConfig config = scenario.config;
  config.mission.seed = seed;
  config.mission.track_every_ticks = 1;
  config.mission.real_time_factor = 0.0;
  return config;
}

ScenarioSummary SummarizeScenario(const std::vector<TrialMetrics>& trials, const CoverageBound& bound) {
  if (trials.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "SummarizeScenario: no trials; expected at least one");
  }
  ScenarioSummary s;
  s.scenario = trials.front().scenario;
  s.trials = static_cast<int>(trials.size());
  s.robots = trials.front().robots;
  s.bound = bound;
  const std::size_t source_count = trials.front().sources.size();
  for (const TrialMetrics& t : trials) {
    if (t.sources.size() != source_count) {
      throw Error(ErrorCode::kInvalidArgument,
                  "SummarizeScenario: trial seed " + std::to_string(t.seed) + " has " +
                      std::to_string(t.sources.size()) + " sources, the first trial " +
                      std::to_string(source_count) + "; every trial must have the same sources");
    }
  }
  for (const SourceMetrics& source : trials.front().sources) s.truth_uv_S.push_back(source.truth_uv_S);
  for (std::size_t i = 0; i < source_count; ++i) {
    s.error_m.push_back(Summarize(Collect(trials, [i](const TrialMetrics& t) -> std::optional<double> {
      if (!t.sources[i].found) return std::nullopt;
      return t.sources[i].error_m;
    })));
    s.time_found_s.push_back(Summarize(Collect(trials, [i](const TrialMetrics& t) -> std::optional<double> {
      if (!t.sources[i].found) return std::nullopt;
      return t.sources[i].time_found_s;
    })));
  }
  s.time_to_threshold_s = Summarize(Collect(trials, [](const TrialMetrics& t) { return t.time_to_threshold_s; }));
  s.threshold_to_bound_ratio =
      Summarize(Collect(trials, [](const TrialMetrics& t) { return t.threshold_to_bound_ratio; }));
  for (std::size_t k = 0; k < kReportedStates.size(); ++k) {
    std::vector<double> per_robot;
    for (const TrialMetrics& t : trials) {
      for (const auto& row : t.robot_seconds) per_robot.push_back(row[k]);
    }
    s.seconds_in_state[k] = Summarize(per_robot);
  }
  for (const TrialMetrics& t : trials) {
    s.all_sources_found.trials++;
    s.threshold_reached.trials++;
    s.no_robot_stuck.trials++;
    if (t.all_sources_found()) s.all_sources_found.successes++;
    if (t.threshold_reached()) s.threshold_reached.successes++;
    if (t.no_robot_stuck()) s.no_robot_stuck.successes++;
    s.longest_still_ticks = std::max(s.longest_still_ticks, t.longest_still_ticks);
  }
  return s;
}

CampaignResult RunCampaign(const std::vector<CampaignScenario>& scenarios,
                           const CampaignOptions& options, const TrialProgress& progress) {
  options.Validate();
  if (scenarios.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "RunCampaign: no scenarios; expected at least one");
  }
  CampaignResult result;
  std::vector<CoverageBound> bounds;
  // One surface and one field per scenario, shared by its trials: both are immutable after
  // construction and safe for concurrent reads, and a solved field (field.model "shell") costs
  // seconds to build.
  std::vector<std::unique_ptr<Surface>> surfaces;
  std::vector<std::unique_ptr<VibrationField>> fields;
  std::vector<std::vector<bool>> own_peaks;  // SourcesWithOwnPeak, per scenario
  for (const CampaignScenario& s : scenarios) {
    // Validates the scenario's config and the bound's factors before any worker starts.
    surfaces.push_back(BuildSurface(s.scenario.site));
    const auto& surface = surfaces.back();
    fields.push_back(BuildField(s.scenario, *surface));
    const MissionParams& mission = s.scenario.config.mission;
    own_peaks.push_back(
        SourcesWithOwnPeak(*fields.back(), *surface, mission.ground_truth_uv_S, mission.source_match_radius_m));
    TrialConfig(s.scenario, options.seed0).mission.Validate();
    bounds.push_back(CoverageLowerBound(s.scenario.config, *surface));
    ScenarioCampaign campaign;
    campaign.path = s.path;
    campaign.trials.resize(static_cast<std::size_t>(options.trials));
    result.scenarios.push_back(std::move(campaign));
  }
  std::vector<TrialTask> tasks;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(options.trials); ++k) tasks.push_back({s, k});
  }
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::min<int>(options.jobs == 0 ? hardware : options.jobs, static_cast<int>(tasks.size()));
  result.jobs = jobs;

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards first_error, done and progress calls
  std::exception_ptr first_error;
  int done = 0;
  const auto worker = [&] {
    while (!failed) {
      const std::size_t index = next++;
      if (index >= tasks.size()) return;
      const TrialTask task = tasks[index];
      try {
        const Scenario& scenario = scenarios[task.scenario].scenario;
        const Surface* surface = surfaces[task.scenario].get();
        const VibrationField* field = fields[task.scenario].get();
        const std::uint64_t seed = options.seed0 + task.trial;
        Mission mission(*surface, *field, TrialConfig(scenario, seed));
        const MissionResult mission_result = mission.Run();
        TrialMetrics metrics = MeasureTrial(scenario.site.name, mission_result, *surface,
                                            bounds[task.scenario], options.stuck);
        for (std::size_t k = 0; k < metrics.sources.size(); ++k) {
          metrics.sources[k].own_peak = own_peaks[task.scenario].at(k);
        }
        std::lock_guard lock(mutex);
        result.scenarios[task.scenario].trials[task.trial] = std::move(metrics);
        ++done;
        if (progress) progress(result.scenarios[task.scenario].trials[task.trial], done,
                               static_cast<int>(tasks.size()));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    }
  };
  const auto wall_start = std::chrono::steady_clock::now();
  {
    std::vector<std::jthread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (first_error) std::rethrow_exception(first_error);
  for (std::size_t s = 0; s < result.scenarios.size(); ++s) {
    ScenarioCampaign& campaign = result.scenarios[s];
    for (const TrialMetrics& t : campaign.trials) result.simulated_s += t.end_time_s;
    campaign.summary = SummarizeScenario(campaign.trials, bounds[s]);
  }
  return result;
}

}  // namespace swarmtwin::experiments
