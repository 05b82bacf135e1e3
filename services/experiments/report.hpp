#pragma once
/// A campaign's outputs: the per-trial CSV, the per-scenario summary CSV, the JSON document and
/// the plain-text tables printed to the terminal. Every number in them is measured by the run;
/// none depends on the number of workers or on wall time, so the same scenarios and seeds give
/// byte-identical files. Numbers are written with 9 significant digits ("%.9g").

#include "services/experiments/campaign.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <ostream>

namespace swarmtwin::experiments {

/// One row per trial, scenarios in the given order, trials in seed order. Columns: scenario,
/// seed, robots, ticks, end_time_s, all_robots_done, time_to_threshold_s,
/// coverage_lower_bound_s, threshold_to_bound_ratio, final_covered_fraction, all_sources_found,
/// threshold_reached, stuck_robots, longest_still_ticks, no_robot_stuck, duplicate_declarations,
/// unmatched_declarations, then per source k = 1.. (as many as the scenario with most sources)
/// source<k>_found, source<k>_error_m, source<k>_time_found_s, then the mean seconds per robot
/// in each state: seconds_CA, seconds_PSO, seconds_RW, seconds_DW, seconds_NICHE. A value that
/// does not exist (threshold not reached, source not found or not in this scenario) is empty.
void WriteTrialsCsv(std::ostream& out, const CampaignResult& result);

/// One row per scenario and metric: scenario, metric, count, mean, min, q1, median, q3, max.
/// Metrics: error_m_S<k>, time_found_s_S<k>, time_to_threshold_s, threshold_to_bound_ratio,
/// seconds_<state> (per robot); a metric no trial produced has count 0 and empty values.
void WriteSummaryCsv(std::ostream& out, const CampaignResult& result);

/// The whole campaign: options, and per scenario its bound, success rates, summaries (with box
/// plot whiskers and outliers) and every trial's metrics.
nlohmann::json ToJson(const CampaignResult& result, const CampaignOptions& options);

/// The terminal report: per scenario its success rates and one row (n, mean, median, min, max)
/// per metric.
void PrintTables(std::FILE* out, const CampaignResult& result);

/// One row per scenario, the mission-quality headline: trials with every source found, trials
/// with a stuck robot (their seeds and the longest still run), declarations near no true source
/// (their seeds), the median ratio of the time to the coverage threshold to its lower bound, the
/// mean localization error over every found source, and the share of robot time spent in CA.
/// A Markdown table, so that EXPERIMENTS.md can quote it as printed.
void PrintHeadline(std::FILE* out, const CampaignResult& result);

/// For a campaign over many scenarios (the generator's): one Markdown row per strategy (the part
/// of the scenario name after '/', or "-") over all its scenarios and trials: scenarios, trials,
/// share of trials with every source found, sources missed of all, of those without a peak of
/// their own (SourceMetrics::own_peak), the same two shares over the trials where every source
/// has its own peak (every source found, false declarations per mission), false declarations per
/// mission, share of trials that reached the coverage threshold, trials with a stuck robot, and
/// the median ratio of the time to the threshold to its lower bound.
void PrintStrategySummary(std::FILE* out, const CampaignResult& result);

}  // namespace swarmtwin::experiments
