#include "clients/cli/wire_json.hpp"

#include "services/common/control_state.hpp"
#include "services/common/reject_reason.hpp"

#include <cmath>
#include <cstdio>

namespace swarmtwin::cli {

std::string PhaseName(msg::MissionPhase phase) {
  switch (phase) {
    case msg::MISSION_PHASE_PENDING: return "PENDING";
    case msg::MISSION_PHASE_RUNNING: return "RUNNING";
    case msg::MISSION_PHASE_PAUSED: return "PAUSED";
    case msg::MISSION_PHASE_COMPLETE: return "COMPLETE";
    case msg::MISSION_PHASE_ABORTED: return "ABORTED";
  }
  return "phase " + std::to_string(static_cast<int>(phase));
}

std::string StateName(msg::ControlState state) {
  const auto index = ControlStateFromIndex(static_cast<int>(state));
  if (!index) return "state " + std::to_string(static_cast<int>(state));
  return std::string(ToString(*index));
}

std::string StateNameAt(std::size_t i) { return StateName(static_cast<msg::ControlState>(i)); }

namespace {
nlohmann::json Uv(const msg::SurfacePoint& p) { return {p.u_m(), p.v_m()}; }
nlohmann::json Xyz(const msg::Vec3& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

nlohmann::json ToJson(const msg::MissionStatus& s) {
  nlohmann::json by_state = nlohmann::json::object();
  for (std::size_t i = 0; i < kControlStateCount; ++i) by_state[StateNameAt(i)] = s.robots_by_state()[i];
  nlohmann::json by_reason = nlohmann::json::object();
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    by_reason[std::string(ToString(static_cast<RejectReason>(i)))] = s.rejected_by_reason()[i];
  }
  return {
      {"mission_id", s.mission_id()},
      {"shard_count", s.shard_count() == 0 ? 1 : s.shard_count()},
      {"phase", PhaseName(s.phase())},
      {"coverage_fraction", s.coverage_fraction()},
      {"mean_certainty", s.mean_certainty()},
      {"covered_cells", s.covered_cells()},
      {"total_cells", s.total_cells()},
      {"covered_area_m2", s.covered_area_m2()},
      {"total_area_m2", s.total_area_m2()},
      {"coverage_threshold", s.coverage_threshold()},
      {"sources_confirmed", s.sources_confirmed()},
      {"robots_alive", s.robots_alive()},
      {"robots_lost", s.robots_lost()},
      {"robots_by_state", by_state},
      {"elapsed_s", s.elapsed_s()},
      {"time_complete_s", s.time_complete_s() >= 0.0 ? nlohmann::json(s.time_complete_s())
                                                     : nlohmann::json(nullptr)},
      {"samples_accepted", s.samples_accepted()},
      {"samples_duplicate", s.samples_duplicate()},
      {"samples_rejected", s.samples_rejected()},
      {"sample_gaps", s.sample_gaps()},
      {"checkpoint_failures", s.checkpoint_failures()},
      {"persistence_error", s.persistence_error().to_string()},
      {"states_accepted", s.states_accepted()},
      {"states_rejected", s.states_rejected()},
      {"reports_accepted", s.reports_accepted()},
      {"reports_rejected", s.reports_rejected()},
      {"robot_restarts", s.robot_restarts()},
      {"records_old_incarnation", s.records_old_incarnation()},
      {"dds_samples_lost", s.dds_samples_lost()},
      {"dds_samples_rejected", s.dds_samples_rejected()},
      {"dds_incompatible_writers", s.dds_incompatible_writers()},
      {"rejected_by_reason", by_reason},
  };
}

nlohmann::json ToJson(const wire::MergedStatus& merged) {
  nlohmann::json out = ToJson(merged.status);
  out["shards_missing"] = merged.missing_shards;
  out["shards_silent"] = merged.silent_shards;
  return out;
}

nlohmann::json ToJson(const msg::RobotState& r, bool lost) {
  nlohmann::json seconds = nlohmann::json::object();
  for (std::size_t i = 0; i < kControlStateCount; ++i) seconds[StateNameAt(i)] = r.seconds_in_state()[i];
  return {
      {"robot_id", r.robot_id()},
      {"mission_id", r.mission_id()},
      {"seq", r.seq()},
      {"mission_time_s", r.mission_time_s()},
      {"uv", Uv(r.uv())},
      {"p_W", Xyz(r.p_W())},
      {"heading_rad", r.heading_rad()},
      {"state", StateName(r.state())},
      {"niche_partner", r.niche_partner() == msg::NO_ROBOT ? nlohmann::json(nullptr)
                                                            : nlohmann::json(r.niche_partner())},
      {"seconds_in_state", seconds},
      {"samples_sent", r.samples_sent()},
      {"lost", lost},
  };
}

nlohmann::json ToJson(const msg::ConfirmedSource& s) {
  return {
      {"source_id", s.source_id()},
      {"mission_id", s.mission_id()},
      {"uv", Uv(s.uv())},
      {"p_W", Xyz(s.p_W())},
      {"uncertainty_m", s.uncertainty_m()},
      {"peak_mps2", s.peak_mps2()},
      {"confirmed_by", s.confirmed_by()},
      {"time_found_s", s.time_found_s()},
      {"error_m", s.has_ground_truth() ? nlohmann::json(s.error_m()) : nlohmann::json(nullptr)},
  };
}

nlohmann::json ToJson(const msg::RegionCoverage& r) {
  return {
      {"region", {{"u_min_m", r.region().u_min_m()}, {"u_max_m", r.region().u_max_m()},
                  {"v_min_m", r.region().v_min_m()}, {"v_max_m", r.region().v_max_m()}}},
      {"covered_fraction", r.covered_fraction()},
      {"mean_certainty", r.mean_certainty()},
      {"cells", r.cells()},
      {"area_m2", r.area_m2()},
  };
}

std::string FormatSeconds(double seconds, int decimals) {
  char out[64];
  if (std::isfinite(seconds) && std::fabs(seconds) < kFixedSecondsBelow) {
    std::snprintf(out, sizeof out, "%.*f", decimals, seconds);
  } else {
    std::snprintf(out, sizeof out, "%.3e", seconds);  // also "inf", "nan": never 300 digits
  }
  return out;
}

std::string FormatDuration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "-";
  if (seconds >= kFixedSecondsBelow) return FormatSeconds(seconds, 0) + " s";
  const auto total = static_cast<long long>(std::llround(seconds));
  char out[48];
  std::snprintf(out, sizeof out, "%lld:%02lld:%02lld", total / 3600, (total / 60) % 60, total % 60);
  return out;
}

}  // namespace swarmtwin::cli
