#include "services/experiments/report.hpp"

#include <algorithm>
#include <string>

namespace swarmtwin::experiments {
namespace {

std::string Number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string Optional(const std::optional<double>& value) { return value ? Number(*value) : ""; }

std::string Bool(bool value) { return value ? "1" : "0"; }

std::string StateName(std::size_t k) { return std::string(ToString(kReportedStates[k])); }

std::string UvText(const Uv& uv_S) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "(%.2f, %.2f)", uv_S.x(), uv_S.y());
  return buffer;
}

std::size_t MaxSources(const CampaignResult& result) {
  std::size_t n = 0;
  for (const auto& s : result.scenarios) n = std::max(n, s.summary.truth_uv_S.size());
  return n;
}

nlohmann::json SummaryJson(const std::optional<Summary>& s) {
  if (!s) return {{"count", 0}};
  return {{"count", s->count},   {"mean", s->mean}, {"min", s->min},
          {"q1", s->q1},         {"median", s->median}, {"q3", s->q3},
          {"max", s->max},       {"whisker_low", s->whisker_low},
          {"whisker_high", s->whisker_high}, {"outliers", s->outliers}};
}

nlohmann::json RateJson(const Rate& r) {
  return {{"successes", r.successes}, {"trials", r.trials}, {"fraction", r.fraction()}};
}

nlohmann::json OptionalJson(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json TrialJson(const TrialMetrics& t) {
  nlohmann::json sources = nlohmann::json::array();
  for (const SourceMetrics& s : t.sources) {
    sources.push_back({{"truth_uv", {s.truth_uv_S.x(), s.truth_uv_S.y()}},
                       {"found", s.found},
                       {"error_m", s.found ? nlohmann::json(s.error_m) : nlohmann::json(nullptr)},
                       {"time_found_s", s.found ? nlohmann::json(s.time_found_s) : nlohmann::json(nullptr)}});
  }
  nlohmann::json seconds = nlohmann::json::object();
  for (std::size_t k = 0; k < kReportedStates.size(); ++k) {
    nlohmann::json per_robot = nlohmann::json::array();
    for (const auto& row : t.robot_seconds) per_robot.push_back(row[k]);
    seconds[StateName(k)] = per_robot;
  }
  return {{"seed", t.seed},
          {"robots", t.robots},
          {"ticks", t.ticks},
          {"end_time_s", t.end_time_s},
          {"all_robots_done", t.all_robots_done},
          {"time_to_threshold_s", OptionalJson(t.time_to_threshold_s)},
          {"threshold_to_bound_ratio", OptionalJson(t.threshold_to_bound_ratio)},
          {"final_covered_fraction", t.final_covered_fraction},
          {"all_sources_found", t.all_sources_found()},
          {"stuck_robots", t.stuck_robots},
          {"longest_still_ticks", t.longest_still_ticks},
          {"duplicate_declarations", t.duplicate_declarations},
          {"unmatched_declarations", t.unmatched_declarations},
          {"refinements", t.refinements},
          {"sources", sources},
          {"seconds_in_state_per_robot", seconds}};
}

void SummaryRow(std::ostream& out, const std::string& scenario, const std::string& metric,
                const std::optional<Summary>& s) {
  out << scenario << ',' << metric << ',';
  if (!s) {
    out << "0,,,,,,\n";
    return;
  }
  out << s->count << ',' << Number(s->mean) << ',' << Number(s->min) << ',' << Number(s->q1) << ','
      << Number(s->median) << ',' << Number(s->q3) << ',' << Number(s->max) << '\n';
}

void TableRow(std::FILE* out, const std::string& label, const std::optional<Summary>& s) {
  if (!s) {
    std::fprintf(out, "  %-34s %4d %10s %10s %10s %10s\n", label.c_str(), 0, "-", "-", "-", "-");
    return;
  }
  std::fprintf(out, "  %-34s %4zu %10.4g %10.4g %10.4g %10.4g\n", label.c_str(), s->count, s->mean,
               s->median, s->min, s->max);
}

}  // namespace

void WriteTrialsCsv(std::ostream& out, const CampaignResult& result) {
  const std::size_t sources = MaxSources(result);
  out << "scenario,seed,robots,ticks,end_time_s,all_robots_done,time_to_threshold_s,"
         "coverage_lower_bound_s,threshold_to_bound_ratio,final_covered_fraction,all_sources_found,"
         "threshold_reached,stuck_robots,longest_still_ticks,no_robot_stuck,duplicate_declarations,"
         "unmatched_declarations,refinements";
  for (std::size_t k = 1; k <= sources; ++k) {
    out << ",source" << k << "_found,source" << k << "_error_m,source" << k << "_time_found_s,source" << k
        << "_own_peak";
  }
  for (std::size_t k = 0; k < kReportedStates.size(); ++k) out << ",seconds_" << StateName(k);
  out << '\n';
  for (const ScenarioCampaign& campaign : result.scenarios) {
    for (const TrialMetrics& t : campaign.trials) {
      out << t.scenario << ',' << t.seed << ',' << t.robots << ',' << t.ticks << ','
          << Number(t.end_time_s) << ',' << Bool(t.all_robots_done) << ','
          << Optional(t.time_to_threshold_s) << ',' << Number(t.coverage_lower_bound_s) << ','
          << Optional(t.threshold_to_bound_ratio) << ',' << Number(t.final_covered_fraction) << ','
          << Bool(t.all_sources_found()) << ',' << Bool(t.threshold_reached()) << ','
          << t.stuck_robots << ',' << t.longest_still_ticks << ',' << Bool(t.no_robot_stuck()) << ','
          << t.duplicate_declarations << ',' << t.unmatched_declarations << ',' << t.refinements;
      for (std::size_t k = 0; k < sources; ++k) {
        if (k >= t.sources.size()) {
          out << ",,,,";
          continue;
        }
        const SourceMetrics& s = t.sources[k];
        out << ',' << Bool(s.found) << ',' << (s.found ? Number(s.error_m) : "") << ','
            << (s.found ? Number(s.time_found_s) : "") << ',' << Bool(s.own_peak);
      }
      for (std::size_t k = 0; k < kReportedStates.size(); ++k) out << ',' << Number(t.mean_seconds_in(k));
      out << '\n';
    }
  }
}

void WriteSummaryCsv(std::ostream& out, const CampaignResult& result) {
  out << "scenario,metric,count,mean,min,q1,median,q3,max\n";
  for (const ScenarioCampaign& campaign : result.scenarios) {
    const ScenarioSummary& s = campaign.summary;
    for (std::size_t k = 0; k < s.error_m.size(); ++k) {
      SummaryRow(out, s.scenario, "error_m_S" + std::to_string(k + 1), s.error_m[k]);
    }
    for (std::size_t k = 0; k < s.time_found_s.size(); ++k) {
      SummaryRow(out, s.scenario, "time_found_s_S" + std::to_string(k + 1), s.time_found_s[k]);
    }
    SummaryRow(out, s.scenario, "time_to_threshold_s", s.time_to_threshold_s);
    SummaryRow(out, s.scenario, "threshold_to_bound_ratio", s.threshold_to_bound_ratio);
    for (std::size_t k = 0; k < kReportedStates.size(); ++k) {
      SummaryRow(out, s.scenario, "seconds_" + StateName(k), s.seconds_in_state[k]);
    }
  }
}

nlohmann::json ToJson(const CampaignResult& result, const CampaignOptions& options) {
  nlohmann::json j;
  j["options"] = {{"trials", options.trials},
                  {"seed0", options.seed0},
                  {"stuck_still_ticks", options.stuck.still_ticks},
                  {"stuck_still_distance_m", options.stuck.still_distance_m}};
  j["scenarios"] = nlohmann::json::array();
  for (const ScenarioCampaign& campaign : result.scenarios) {
    const ScenarioSummary& s = campaign.summary;
    nlohmann::json sources = nlohmann::json::array();
    for (std::size_t k = 0; k < s.truth_uv_S.size(); ++k) {
      sources.push_back({{"truth_uv", {s.truth_uv_S[k].x(), s.truth_uv_S[k].y()}},
                         {"error_m", SummaryJson(s.error_m[k])},
                         {"time_found_s", SummaryJson(s.time_found_s[k])}});
    }
    nlohmann::json states = nlohmann::json::object();
    for (std::size_t k = 0; k < kReportedStates.size(); ++k) {
      states[StateName(k)] = SummaryJson(s.seconds_in_state[k]);
    }
    nlohmann::json trials = nlohmann::json::array();
    for (const TrialMetrics& t : campaign.trials) trials.push_back(TrialJson(t));
    j["scenarios"].push_back(
        {{"scenario", s.scenario},
         {"path", campaign.path},
         {"trials", s.trials},
         {"robots", s.robots},
         {"coverage_lower_bound",
          {{"seconds", s.bound.seconds()},
           {"coverage_threshold", s.bound.coverage_threshold},
           {"inspectable_area_m2", s.bound.inspectable_area_m2},
           {"robot_count", s.bound.robot_count},
           {"sweep_width_m", s.bound.sweep_width_m},
           {"speed_mps", s.bound.speed_mps}}},
         {"success",
          {{"all_sources_found", RateJson(s.all_sources_found)},
           {"threshold_reached", RateJson(s.threshold_reached)},
           {"no_robot_stuck", RateJson(s.no_robot_stuck)}}},
         {"longest_still_ticks", s.longest_still_ticks},
         {"sources", sources},
         {"time_to_threshold_s", SummaryJson(s.time_to_threshold_s)},
         {"threshold_to_bound_ratio", SummaryJson(s.threshold_to_bound_ratio)},
         {"seconds_in_state_per_robot", states},
         {"trial_results", trials}});
  }
  return j;
}

void PrintTables(std::FILE* out, const CampaignResult& result) {
  for (const ScenarioCampaign& campaign : result.scenarios) {
    const ScenarioSummary& s = campaign.summary;
    const TrialMetrics& first = campaign.trials.front();
    std::fprintf(out, "\n== %s: %d trials (seeds %llu..%llu), %d robots ==\n", s.scenario.c_str(),
                 s.trials, static_cast<unsigned long long>(first.seed),
                 static_cast<unsigned long long>(campaign.trials.back().seed), s.robots);
    std::fprintf(out, "  success: all sources found %zu/%zu, threshold reached %zu/%zu, "
                      "no robot stuck %zu/%zu (longest still run %d ticks)\n",
                 s.all_sources_found.successes, s.all_sources_found.trials,
                 s.threshold_reached.successes, s.threshold_reached.trials,
                 s.no_robot_stuck.successes, s.no_robot_stuck.trials, s.longest_still_ticks);
    std::fprintf(out, "  coverage lower bound %.1f s = %.2f x %.2f m2 / (%d x %.4f m x %.5f m/s)\n",
                 s.bound.seconds(), s.bound.coverage_threshold, s.bound.inspectable_area_m2,
                 s.bound.robot_count, s.bound.sweep_width_m, s.bound.speed_mps);
    std::fprintf(out, "  %-34s %4s %10s %10s %10s %10s\n", "metric", "n", "mean", "median", "min", "max");
    for (std::size_t k = 0; k < s.truth_uv_S.size(); ++k) {
      TableRow(out, "error S" + std::to_string(k + 1) + " " + UvText(s.truth_uv_S[k]) + " [m]", s.error_m[k]);
    }
    for (std::size_t k = 0; k < s.truth_uv_S.size(); ++k) {
      TableRow(out, "time to find S" + std::to_string(k + 1) + " [s]", s.time_found_s[k]);
    }
    TableRow(out, "time to coverage threshold [s]", s.time_to_threshold_s);
    TableRow(out, "  ratio to lower bound", s.threshold_to_bound_ratio);
    for (std::size_t k = 0; k < kReportedStates.size(); ++k) {
      TableRow(out, "time in " + StateName(k) + " per robot [s]", s.seconds_in_state[k]);
    }
  }
}

void PrintHeadline(std::FILE* out, const CampaignResult& result) {
  std::fprintf(out, "\n| scenario | all sources found | trials with a stuck robot | false declarations |"
                    " median time to threshold / bound | mean error [m] | time in CA |\n");
  std::fprintf(out, "|---|---|---|---|---|---|---|\n");
  for (const ScenarioCampaign& campaign : result.scenarios) {
    const ScenarioSummary& s = campaign.summary;
    std::string stuck_seeds;
    std::string false_seeds;
    int stuck_trials = 0;
    int false_declarations = 0;
    double error_sum = 0.0;
    int errors = 0;
    double ca_s = 0.0;
    double total_s = 0.0;
    for (const TrialMetrics& t : campaign.trials) {
      if (t.stuck_robots > 0) {
        ++stuck_trials;
        stuck_seeds += (stuck_seeds.empty() ? "" : ", ") + std::to_string(t.seed);
      }
      if (t.unmatched_declarations > 0) {
        false_declarations += t.unmatched_declarations;
        false_seeds += (false_seeds.empty() ? "" : ", ") + std::to_string(t.seed);
      }
      for (const SourceMetrics& source : t.sources) {
        if (!source.found) continue;
        error_sum += source.error_m;
        ++errors;
      }
      for (const auto& row : t.robot_seconds) {
        for (std::size_t k = 0; k < row.size(); ++k) {
          total_s += row[k];
          if (kReportedStates[k] == ControlState::kCollisionAvoidance) ca_s += row[k];
        }
      }
    }
    const std::string stuck =
        stuck_trials == 0 ? "0" : std::to_string(stuck_trials) + " (seeds " + stuck_seeds + ")";
    const std::string false_text =
        false_declarations == 0 ? "0"
                                : std::to_string(false_declarations) + " (seeds " + false_seeds + ")";
    char ratio[32] = "-";
    if (s.threshold_to_bound_ratio) {
      std::snprintf(ratio, sizeof ratio, "%.2fx", s.threshold_to_bound_ratio->median);
    }
    char error[32] = "-";
    if (errors > 0) std::snprintf(error, sizeof error, "%.3f", error_sum / errors);
    std::fprintf(out, "| %s | %zu/%zu | %s, longest still run %d ticks | %s | %s | %s | %.0f %% |\n",
                 s.scenario.c_str(), s.all_sources_found.successes, s.all_sources_found.trials,
                 stuck.c_str(), s.longest_still_ticks, false_text.c_str(), ratio, error,
                 total_s > 0.0 ? 100.0 * ca_s / total_s : 0.0);
  }
}

void PrintStrategySummary(std::FILE* out, const CampaignResult& result) {
  struct Totals {
    int scenarios{0};
    int trials{0};
    int all_found{0};
    int sources{0};
    int missed{0};
    int merged{0};         // sources without a peak of their own
    int merged_missed{0};
    int separable{0};      // trials whose every source has a peak of its own
    int separable_all_found{0};
    int separable_false{0};
    int false_declarations{0};
    int reached{0};
    int stuck{0};
    std::vector<double> ratios;
  };
  std::vector<std::pair<std::string, Totals>> rows;
  for (const ScenarioCampaign& campaign : result.scenarios) {
    const std::string& name = campaign.summary.scenario;
    const std::size_t slash = name.rfind('/');
    const std::string strategy = slash == std::string::npos ? "-" : name.substr(slash + 1);
    auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& row) { return row.first == strategy; });
    if (it == rows.end()) it = rows.insert(rows.end(), {strategy, Totals{}});
    Totals& t = it->second;
    ++t.scenarios;
    for (const TrialMetrics& trial : campaign.trials) {
      ++t.trials;
      if (trial.all_sources_found()) ++t.all_found;
      bool separable = true;
      for (const SourceMetrics& source : trial.sources) {
        ++t.sources;
        if (!source.found) ++t.missed;
        if (!source.own_peak) {
          separable = false;
          ++t.merged;
          if (!source.found) ++t.merged_missed;
        }
      }
      if (separable) {
        ++t.separable;
        if (trial.all_sources_found()) ++t.separable_all_found;
        t.separable_false += trial.unmatched_declarations;
      }
      t.false_declarations += trial.unmatched_declarations;
      if (trial.threshold_reached()) ++t.reached;
      if (!trial.no_robot_stuck()) ++t.stuck;
      if (trial.threshold_to_bound_ratio) t.ratios.push_back(*trial.threshold_to_bound_ratio);
    }
  }
  std::fprintf(out, "\n| strategy | scenarios | trials | every source found | sources missed |"
                    " missed of those without a peak of their own |"
                    " trials where each has its own peak: every source found, false per mission |"
                    " false declarations per mission | coverage threshold reached |"
                    " trials with a stuck robot | median time to threshold / bound |\n");
  std::fprintf(out, "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [strategy, t] : rows) {
    const std::optional<Summary> ratio = Summarize(t.ratios);
    char ratio_text[32] = "-";
    if (ratio) std::snprintf(ratio_text, sizeof ratio_text, "%.2fx", ratio->median);
    const double trials = std::max(1, t.trials);
    const double separable = std::max(1, t.separable);
    std::fprintf(out, "| %s | %d | %d | %.1f %% | %d of %d | %d of %d | %d: %.1f %%, %.3f | %.3f | %.1f %% | %d | %s |\n",
                 strategy.c_str(), t.scenarios, t.trials, 100.0 * t.all_found / trials, t.missed,
                 t.sources, t.merged_missed, t.merged, t.separable, 100.0 * t.separable_all_found / separable,
                 t.separable_false / separable, t.false_declarations / trials, 100.0 * t.reached / trials,
                 t.stuck, ratio_text);
  }
}

}  // namespace swarmtwin::experiments
