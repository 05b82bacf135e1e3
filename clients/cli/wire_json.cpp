#include "clients/cli/wire_json.hpp"

#include "services/common/control_state.hpp"
#include "services/common/reject_reason.hpp"

#include <cmath>
#include <ctime>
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

std::string SeverityName(msg::Severity severity) {
  switch (severity) {
    case msg::SEVERITY_INFO: return "info";
    case msg::SEVERITY_WATCH: return "watch";
    case msg::SEVERITY_WARNING: return "warning";
    case msg::SEVERITY_CRITICAL: return "critical";
  }
  return "unknown";
}

std::string IsoTime(std::int64_t wall_ns) {
  const std::time_t seconds = static_cast<std::time_t>(wall_ns / 1'000'000'000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[40];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(text + n, sizeof text - n, ".%03dZ", static_cast<int>((wall_ns / 1'000'000) % 1000));
  return text;
}

nlohmann::json ToJson(const msg::MissionEvent& e) {
  return {
      {"seq", e.seq()},
      {"shard", e.shard_index()},
      {"mission_time_s", e.mission_time_s()},
      {"wall_time", IsoTime(e.wall_time_ns())},
      {"wall_time_ns", std::to_string(e.wall_time_ns())},
      {"severity", SeverityName(e.severity())},
      {"kind", e.kind().to_string()},
      {"subject", e.subject()},
      {"message", e.message().to_string()},
  };
}

nlohmann::json ToJson(const msg::Alarm& a) {
  return {
      {"alarm_id", a.alarm_id()},
      {"kind", a.kind().to_string()},
      {"severity", SeverityName(a.severity())},
      {"subject", a.subject()},
      {"text", a.text().to_string()},
      {"raised_mission_s", a.raised_mission_s()},
      {"raised_wall_time", IsoTime(a.raised_wall_ns())},
      {"active", a.active()},
      {"cleared_mission_s", a.active() ? nlohmann::json(nullptr) : nlohmann::json(a.cleared_mission_s())},
      {"acknowledged", a.acknowledged()},
      {"acknowledged_by", a.acknowledged_by().to_string()},
      {"shelved", a.shelved_until_ns() != 0},
      {"shelved_until", a.shelved_until_ns() != 0 ? nlohmann::json(IsoTime(a.shelved_until_ns())) : nlohmann::json(nullptr)},
  };
}

std::string CommandKindName(msg::CommandKind kind) {
  switch (kind) {
    case msg::COMMAND_KIND_START: return "start";
    case msg::COMMAND_KIND_PAUSE: return "pause";
    case msg::COMMAND_KIND_RESUME: return "resume";
    case msg::COMMAND_KIND_ABORT: return "abort";
  }
  return "kind " + std::to_string(static_cast<int>(kind));
}

std::string OutcomeName(msg::CommandOutcome outcome) {
  switch (outcome) {
    case msg::COMMAND_OUTCOME_PENDING: return "pending";
    case msg::COMMAND_OUTCOME_COMPLETE: return "complete";
    case msg::COMMAND_OUTCOME_FAILED: return "failed";
    case msg::COMMAND_OUTCOME_TIMED_OUT: return "timed_out";
  }
  return "unknown";
}

std::string StageName(msg::CommandStage stage) {
  switch (stage) {
    case msg::COMMAND_STAGE_RECEIVED: return "received";
    case msg::COMMAND_STAGE_AUTHORIZED: return "authorized";
    case msg::COMMAND_STAGE_APPLIED: return "applied";
    case msg::COMMAND_STAGE_ACKNOWLEDGED: return "acknowledged";
    case msg::COMMAND_STAGE_COMPLETE: return "complete";
  }
  return "unknown";
}

nlohmann::json ToJson(const msg::CommandProgress& p) {
  nlohmann::json stages = nlohmann::json::array();
  for (std::size_t i = 0; i < msg::COMMAND_STAGE_COUNT; ++i) {
    if (p.stage_wall_ns()[i] == 0) continue;
    stages.push_back({{"stage", StageName(static_cast<msg::CommandStage>(i))},
                      {"wall_time", IsoTime(p.stage_wall_ns()[i])},
                      {"wall_time_ns", std::to_string(p.stage_wall_ns()[i])},
                      {"mission_time_s", p.stage_mission_s()[i]}});
  }
  const bool ended_badly = p.outcome() == msg::COMMAND_OUTCOME_FAILED || p.outcome() == msg::COMMAND_OUTCOME_TIMED_OUT;
  return {
      {"command_id", std::to_string(p.command_id())},
      {"shard", p.shard_index()},
      {"command", CommandKindName(p.kind())},
      {"issued_by", p.issued_by().to_string()},
      {"outcome", OutcomeName(p.outcome())},
      {"stages", std::move(stages)},
      {"failed_stage", ended_badly ? nlohmann::json(StageName(p.failed_stage())) : nlohmann::json(nullptr)},
      {"reason", p.reason().to_string()},
      {"robots_expected", p.robots_expected()},
      {"robots_acknowledged", p.robots_acknowledged()},
      {"waiting_for", p.waiting_for()},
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
