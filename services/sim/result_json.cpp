#include "services/sim/result_json.hpp"

namespace swarmtwin::sim {

namespace {
nlohmann::json UvJson(const Uv& uv) { return nlohmann::json::array({uv.x(), uv.y()}); }

nlohmann::json SecondsJson(const SecondsPerState& seconds) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out[std::string(ToString(static_cast<ControlState>(i)))] = seconds[i];
  }
  return out;
}
}  // namespace

nlohmann::json ToJson(const MissionResult& result) {
  nlohmann::json j;
  j["seed"] = result.seed;
  j["ticks"] = result.ticks;
  j["end_time_s"] = result.end_time_s;
  j["all_robots_done"] = result.all_robots_done;
  j["time_to_threshold_s"] = result.time_to_threshold_s ? nlohmann::json(*result.time_to_threshold_s)
                                                        : nlohmann::json(nullptr);
  j["final_covered_fraction"] = result.final_covered_fraction;
  j["all_sources_found"] = result.AllSourcesFound();
  j["sources"] = nlohmann::json::array();
  for (const SourceOutcome& s : result.sources) {
    nlohmann::json members = nlohmann::json::array();
    for (const RobotId& id : s.niche_members) members.push_back(id.value());
    j["sources"].push_back({{"truth_uv", UvJson(s.truth_uv_S)},
                            {"found", s.found},
                            {"found_uv", UvJson(s.found_uv_S)},
                            {"error_m", s.error_m},
                            {"time_found_s", s.time_found_s},
                            {"declared_by", s.declared_by.value()},
                            {"niche_members", members}});
  }
  j["declarations"] = nlohmann::json::array();
  for (const SourceDeclaration& d : result.declarations) {
    nlohmann::json declaration = {{"uv", UvJson(d.uv_S)},
                                  {"peak_mps2", d.peak_mps2},
                                  {"time_s", d.mission_time_s},
                                  {"declared_by", d.robot_id.value()},
                                  {"seq", d.seq}};
    if (d.refines_seq) declaration["refines_seq"] = *d.refines_seq;
    j["declarations"].push_back(std::move(declaration));
  }
  j["refinements"] = result.refinements;
  j["duplicate_declarations"] = result.duplicate_declarations;
  j["unmatched_declarations"] = result.unmatched_declarations;
  j["robots"] = nlohmann::json::array();
  for (const RobotOutcome& r : result.robots) {
    nlohmann::json track = nlohmann::json::array();
    for (const TrackPoint& p : r.track) {
      track.push_back({p.time_s, p.uv_S.x(), p.uv_S.y(), static_cast<int>(p.state)});
    }
    j["robots"].push_back({{"robot_id", r.robot_id.value()},
                           {"start_uv", UvJson(r.start.uv_S)},
                           {"seconds_per_state", SecondsJson(r.seconds_in_state)},
                           {"final_state", std::string(ToString(r.final_state))},
                           {"track", track}});
  }
  j["coverage"] = nlohmann::json::array();
  for (const CoveragePoint& c : result.coverage) j["coverage"].push_back({c.time_s, c.covered_fraction});
  return j;
}

}  // namespace swarmtwin::sim
