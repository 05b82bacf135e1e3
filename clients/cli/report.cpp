#include "clients/cli/report.hpp"

#include "clients/cli/text_table.hpp"
#include "clients/cli/wire_json.hpp"
#include "services/common/error.hpp"

#include <cmath>
#include <limits>
#include <ostream>

namespace swarmtwin::cli {

using nlohmann::json;

SourceMatching MatchSources(const Surface& surface, const std::vector<Uv>& truth_uv_S,
                            const std::vector<Uv>& found_uv_S, double radius_m) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw Error(ErrorCode::kInvalidArgument,
                Format("MatchSources: radius_m = %g; expected a finite radius > 0", radius_m));
  }
  SourceMatching out;
  for (const Uv& truth : truth_uv_S) out.per_truth.push_back({.truth_uv_S = truth});
  for (std::size_t f = 0; f < found_uv_S.size(); ++f) {
    std::optional<std::size_t> nearest;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < truth_uv_S.size(); ++t) {
      const double d = surface.Distance(truth_uv_S[t], found_uv_S[f]);
      if (d < best) {
        best = d;
        nearest = t;
      }
    }
    if (!nearest || best > radius_m) {
      out.unmatched.push_back(f);
      continue;
    }
    SourceMatch& match = out.per_truth[*nearest];
    ++match.candidates;
    if (!match.found || best < match.error_m) {
      match.found = f;
      match.error_m = best;
    }
  }
  return out;
}

namespace {
json UvJson(const Uv& uv) { return {uv.x(), uv.y()}; }
json Optional(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

json SecondsJson(const SecondsPerState& seconds) {
  json out = json::object();
  for (std::size_t i = 0; i < kControlStateCount; ++i) out[StateNameAt(i)] = seconds[i];
  return out;
}

std::string Fixed(const json& value, const char* format) {
  if (value.is_null()) return "-";
  return Format(format, value.get<double>());
}
}  // namespace

json BuildReport(const ReportInputs& in) {
  if (in.scenario == nullptr || in.surface == nullptr || in.sim == nullptr) {
    throw Error(ErrorCode::kInvalidArgument, "BuildReport: scenario, surface and sim must be set");
  }
  const Scenario& scenario = *in.scenario;
  const SimResult& sim = *in.sim;
  const msg::MissionStatus& status = in.twin.status;
  const double match_radius_m = scenario.config.mission.source_match_radius_m;

  json report;
  report["report_version"] = 1;
  report["generated_utc"] = in.generated_utc;
  report["mission"] = {
      {"mission_id", status.mission_id()},
      {"phase", PhaseName(status.phase())},
      {"seed", sim.seed},
      {"ticks", sim.ticks},
      {"end_time_s", sim.end_time_s},
      {"elapsed_s", status.elapsed_s()},
      {"sim_result_file", in.sim_result_file},
  };
  json obstacles = json::array();
  for (const RectUv& o : scenario.site.obstacles) {
    obstacles.push_back({{"u_min_m", o.u_min_m}, {"u_max_m", o.u_max_m},
                         {"v_min_m", o.v_min_m}, {"v_max_m", o.v_max_m}});
  }
  report["scenario"] = {
      {"name", scenario.site.name},
      {"description", scenario.site.description},
      {"file", in.scenario_file},
      {"surface", {{"kind", scenario.site.surface.kind}, {"radius_m", scenario.site.surface.radius_m},
                   {"u_length_m", scenario.site.surface.u_length_m},
                   {"v_length_m", scenario.site.surface.v_length_m}}},
      {"obstacles", obstacles},
      {"robots", scenario.config.mission.robot_count},
      {"coverage_threshold", scenario.config.controller.coverage_threshold},
      {"cell_covered_at_certainty", scenario.config.coverage.covered_threshold},
      {"source_match_radius_m", match_radius_m},
  };
  report["status"] = ToJson(status);

  const bool reached = status.time_complete_s() >= 0.0;
  json curve = json::array();
  for (const auto& [t, f] : sim.coverage) curve.push_back({t, f});
  report["coverage"] = {
      {"threshold", status.coverage_threshold()},
      {"reached", reached},
      {"final_fraction", status.coverage_fraction()},
      {"final_fraction_ot", in.ot_covered_fraction},
      {"final_fraction_sim", sim.final_covered_fraction},
      {"covered_cells", status.covered_cells()},
      {"total_cells", status.total_cells()},
      {"time_to_threshold_s", reached ? json(status.time_complete_s()) : json(nullptr)},
      {"time_to_threshold_s_sim", Optional(sim.time_to_threshold_s)},
      {"curve_sim", curve},
  };

  // Sources: ground truth from the scenario, found from the twin's confirmed sources.
  const std::vector<Uv>& truth = scenario.config.mission.ground_truth_uv_S;
  std::vector<Uv> found;
  for (const auto& s : in.twin.sources) found.emplace_back(s.uv().u_m(), s.uv().v_m());
  const SourceMatching matching = MatchSources(*in.surface, truth, found, match_radius_m);
  json sources = json::array();
  std::size_t found_count = 0;
  double error_sum_m = 0.0;
  for (std::size_t t = 0; t < matching.per_truth.size(); ++t) {
    const SourceMatch& m = matching.per_truth[t];
    json entry = {{"truth_uv", UvJson(m.truth_uv_S)}, {"found", m.found.has_value()},
                  {"found_uv", nullptr}, {"error_m", nullptr}, {"time_found_s", nullptr},
                  {"source_id", nullptr}, {"confirmed_by", json::array()},
                  {"candidates", m.candidates}};
    if (m.found) {
      const msg::ConfirmedSource& s = in.twin.sources[*m.found];
      entry["found_uv"] = {s.uv().u_m(), s.uv().v_m()};
      entry["error_m"] = m.error_m;
      entry["time_found_s"] = s.time_found_s();
      entry["source_id"] = s.source_id();
      entry["confirmed_by"] = s.confirmed_by();
      ++found_count;
      error_sum_m += m.error_m;
    }
    // The simulator's own view of the same source, matched by position.
    json sim_entry = nullptr;
    for (const SimSource& ss : sim.sources) {
      if ((ss.truth_uv_S - m.truth_uv_S).norm() < 1e-6) {
        sim_entry = {{"found", ss.found},
                     {"found_uv", ss.found_uv_S ? UvJson(*ss.found_uv_S) : json(nullptr)},
                     {"error_m", Optional(ss.error_m)},
                     {"time_found_s", Optional(ss.time_found_s)}};
        break;
      }
    }
    entry["sim"] = sim_entry;
    sources.push_back(entry);
  }
  report["sources"] = sources;
  json unmatched = json::array();
  for (const std::size_t f : matching.unmatched) unmatched.push_back(ToJson(in.twin.sources[f]));
  report["unmatched_sources"] = unmatched;
  report["sources_summary"] = {
      {"true", truth.size()},
      {"found", found_count},
      {"confirmed", in.twin.sources.size()},
      {"unmatched", matching.unmatched.size()},
      {"mean_error_m", found_count > 0 ? json(error_sum_m / static_cast<double>(found_count)) : json(nullptr)},
  };

  // Time in each control state: the twin's robot registry (cumulative counters the robots send),
  // per robot and summed; the simulator's sums beside them.
  SecondsPerState total{};
  json per_robot = json::array();
  for (std::size_t r = 0; r < in.twin.robots.size(); ++r) {
    const msg::RobotState& robot = in.twin.robots[r];
    SecondsPerState seconds{};
    for (std::size_t i = 0; i < kControlStateCount; ++i) {
      seconds[i] = robot.seconds_in_state()[i];
      total[i] += seconds[i];
    }
    per_robot.push_back({{"robot_id", robot.robot_id()},
                         {"final_state", StateName(robot.state())},
                         {"lost", r < in.twin.robots_lost.size() && in.twin.robots_lost[r]},
                         {"seconds", SecondsJson(seconds)}});
  }
  double total_s = 0.0;
  for (const double s : total) total_s += s;
  json fraction = json::object();
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    fraction[StateNameAt(i)] = total_s > 0.0 ? total[i] / total_s : 0.0;
  }
  SecondsPerState sim_total{};
  for (const SimRobot& robot : sim.robots) {
    for (std::size_t i = 0; i < kControlStateCount; ++i) sim_total[i] += robot.seconds_in_state[i];
  }
  report["control_states"] = {
      {"total_s", SecondsJson(total)},
      {"fraction", fraction},
      {"per_robot", per_robot},
      {"total_s_sim", SecondsJson(sim_total)},
  };
  report["files"] = {{"report", "report.json"}, {"coverage", "coverage.ot"}, {"surface", "surface.svg"}};
  return report;
}

void PrintReport(const json& report, std::ostream& out) {
  const json& mission = report.at("mission");
  const json& scenario = report.at("scenario");
  const json& coverage = report.at("coverage");
  const json& summary = report.at("sources_summary");
  out << "Mission " << mission.at("mission_id").get<int>() << " - scenario "
      << scenario.at("name").get<std::string>() << " (" << scenario.at("file").get<std::string>()
      << ")\n";
  TextTable overview({"what", "value"});
  overview.set_numbers_right(false);
  overview.AddRow({"phase", mission.at("phase").get<std::string>()});
  overview.AddRow({"seed", std::to_string(mission.at("seed").get<std::uint64_t>())});
  overview.AddRow({"mission time (twin)", Fixed(mission.at("elapsed_s"), "%.1f s")});
  overview.AddRow({"mission end (sim)", Fixed(mission.at("end_time_s"), "%.1f s")});
  overview.AddRow({"coverage (twin)",
                   Format("%.1f %% (%d / %d cells), threshold %.0f %%",
                          100.0 * coverage.at("final_fraction").get<double>(),
                          coverage.at("covered_cells").get<int>(), coverage.at("total_cells").get<int>(),
                          100.0 * coverage.at("threshold").get<double>())});
  overview.AddRow({"coverage (coverage.ot)", Fixed(json(100.0 * coverage.at("final_fraction_ot").get<double>()), "%.1f %%")});
  overview.AddRow({"coverage (sim)", Fixed(json(100.0 * coverage.at("final_fraction_sim").get<double>()), "%.1f %%")});
  overview.AddRow({"time to threshold (twin)", Fixed(coverage.at("time_to_threshold_s"), "%.1f s")});
  overview.AddRow({"time to threshold (sim)", Fixed(coverage.at("time_to_threshold_s_sim"), "%.1f s")});
  overview.AddRow({"sources found", Format("%d of %d true (%d confirmed, %d near no true source)",
                                           summary.at("found").get<int>(), summary.at("true").get<int>(),
                                           summary.at("confirmed").get<int>(),
                                           summary.at("unmatched").get<int>())});
  overview.AddRow({"mean localization error", Fixed(summary.at("mean_error_m"), "%.3f m")});
  out << '\n';
  overview.Print(out, "Summary");

  TextTable sources({"#", "true u", "true v", "found", "found u", "found v", "error m", "found at s",
                     "sim found", "sim error m"});
  int index = 0;
  for (const json& s : report.at("sources")) {
    const bool found = s.at("found").get<bool>();
    const json& sim = s.at("sim");
    sources.AddRow({std::to_string(++index), Fixed(s.at("truth_uv")[0], "%.2f"),
                    Fixed(s.at("truth_uv")[1], "%.2f"), found ? "yes" : "NO",
                    found ? Fixed(s.at("found_uv")[0], "%.2f") : "-",
                    found ? Fixed(s.at("found_uv")[1], "%.2f") : "-", Fixed(s.at("error_m"), "%.3f"),
                    Fixed(s.at("time_found_s"), "%.1f"),
                    sim.is_null() ? "-" : (sim.at("found").get<bool>() ? "yes" : "NO"),
                    sim.is_null() ? "-" : Fixed(sim.at("error_m"), "%.3f")});
  }
  out << '\n';
  sources.Print(out, "Sources (ground truth from the scenario, found = nearest confirmed source of the twin)");
  if (!report.at("unmatched_sources").empty()) {
    TextTable unmatched({"source", "u", "v", "found at s"});
    for (const json& s : report.at("unmatched_sources")) {
      unmatched.AddRow({std::to_string(s.at("source_id").get<int>()), Fixed(s.at("uv")[0], "%.2f"),
                        Fixed(s.at("uv")[1], "%.2f"), Fixed(s.at("time_found_s"), "%.1f")});
    }
    out << '\n';
    unmatched.Print(out, "Confirmed sources near no true source");
  }

  std::vector<std::string> header{"robot"};
  for (std::size_t i = 0; i < kControlStateCount; ++i) header.push_back(StateNameAt(i) + " s");
  header.push_back("final");
  TextTable states(header);
  const json& cs = report.at("control_states");
  for (const json& r : cs.at("per_robot")) {
    std::vector<std::string> row{std::to_string(r.at("robot_id").get<int>())};
    for (std::size_t i = 0; i < kControlStateCount; ++i) {
      row.push_back(Fixed(r.at("seconds").at(StateNameAt(i)), "%.0f"));
    }
    row.push_back(r.at("final_state").get<std::string>() + (r.at("lost").get<bool>() ? " (lost)" : ""));
    states.AddRow(row);
  }
  std::vector<std::string> total_row{"all"};
  std::vector<std::string> share_row{"share"};
  std::vector<std::string> sim_row{"all (sim)"};
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    total_row.push_back(Fixed(cs.at("total_s").at(StateNameAt(i)), "%.0f"));
    share_row.push_back(Fixed(json(100.0 * cs.at("fraction").at(StateNameAt(i)).get<double>()), "%.1f%%"));
    sim_row.push_back(Fixed(cs.at("total_s_sim").at(StateNameAt(i)), "%.0f"));
  }
  total_row.push_back("");
  share_row.push_back("");
  sim_row.push_back("");
  states.AddRow(total_row);
  states.AddRow(share_row);
  states.AddRow(sim_row);
  out << '\n';
  states.Print(out, "Time in each control state (seconds of mission time, from the twin's robot registry)");
}

}  // namespace swarmtwin::cli
