#include "twin/service/status_wire.hpp"

#include "services/wire/wire_geometry.hpp"

#include <algorithm>

namespace swarmtwin::twin {

// The tile encoding is the wire contract's (twin.idl): the model quantizes with the same levels.
static_assert(msg::TILE_MAX_LEVEL == kTileMaxLevel && msg::TILE_NO_CELL == kTileNoCell);
// The reasons are the wire contract's too (MissionStatus.rejected_by_reason, idl/README.md).
static_assert(msg::REJECT_REASON_COUNT == kRejectReasonCount);

msg::MissionStatus StatusMsg(const MissionStatus& s, const ServiceStatus& service) {
  msg::MissionStatus out;
  out.mission_id(s.mission_id.value());
  out.shard_index(static_cast<std::uint16_t>(s.shard.index));
  out.shard_count(static_cast<std::uint16_t>(s.shard.count));
  out.phase(static_cast<msg::MissionPhase>(s.phase));
  out.coverage_fraction(s.coverage_fraction);
  out.mean_certainty(s.mean_certainty);
  out.covered_cells(static_cast<std::uint32_t>(s.covered_cells));
  out.total_cells(static_cast<std::uint32_t>(s.total_cells));
  out.covered_area_m2(s.covered_area_m2);
  out.total_area_m2(s.total_area_m2);
  out.coverage_threshold(s.completion_coverage);
  out.sources_confirmed(static_cast<std::uint32_t>(s.sources_confirmed));
  out.robots_alive(static_cast<std::uint32_t>(s.robots_alive));
  out.robots_lost(static_cast<std::uint32_t>(s.robots_lost));
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out.robots_by_state()[i] = static_cast<std::uint32_t>(s.robots_by_state[i]);
  }
  out.elapsed_s(s.elapsed_s);
  out.time_complete_s(s.time_complete_s.value_or(-1.0));
  out.samples_accepted(s.ingest.samples_accepted);
  out.samples_duplicate(s.ingest.samples_duplicate);
  out.samples_rejected(s.ingest.samples_rejected + service.samples_refused);
  out.sample_gaps(s.ingest.sample_gaps);
  const PersistenceHealth& persistence = service.persistence;
  out.checkpoint_failures(persistence.checkpoint_failures);
  // Within the wire bound; the start names the system call and the file.
  out.persistence_error(persistence.last_error.substr(0, msg::MAX_PERSISTENCE_ERROR));
  out.states_accepted(s.ingest.states_accepted);
  out.states_rejected(s.ingest.states_rejected);
  out.reports_accepted(s.ingest.reports_accepted);
  out.reports_rejected(s.ingest.reports_rejected);
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    out.rejected_by_reason()[i] = s.ingest.rejected_by_reason[i];
  }
  out.robot_restarts(s.ingest.robot_restarts);
  out.records_old_incarnation(s.ingest.records_old_incarnation);
  out.dds_samples_lost(service.dds_drops.samples_lost);
  out.dds_samples_rejected(service.dds_drops.samples_rejected);
  out.dds_incompatible_writers(service.dds_drops.incompatible_writers);
  return out;
}

std::vector<msg::ConfirmedSource> SourcesMsg(const TwinModel& model) {
  const TruthEvaluation truth = model.Evaluate();
  std::vector<msg::ConfirmedSource> out;
  const auto& sources = model.sources();
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const ConfirmedSource& s = sources[i];
    msg::ConfirmedSource m;
    m.source_id(s.id.value());
    m.mission_id(model.params().mission_id.value());
    m.uv(wire::ToMsg(s.uv_S));
    m.p_W(wire::ToMsg(s.p_W));
    m.uncertainty_m(s.uncertainty_m);
    m.peak_mps2(s.peak_mps2);
    const std::size_t members = std::min<std::size_t>(s.confirmed_by.size(), msg::MAX_NICHE_MEMBERS);
    for (std::size_t j = 0; j < members; ++j) m.confirmed_by().push_back(s.confirmed_by[j].value());
    m.time_found_s(s.time_found_s);
    m.has_ground_truth(i < truth.per_source.size());
    m.error_m(i < truth.per_source.size() ? truth.per_source[i].error_m : 0.0);
    out.push_back(std::move(m));
  }
  return out;
}

msg::RegionCoverage RegionMsg(const RegionCoverage& r) {
  msg::RegionCoverage out;
  out.region(wire::ToMsg(r.region));
  out.covered_fraction(r.covered_fraction);
  out.mean_certainty(r.mean_certainty);
  out.cells(static_cast<std::uint32_t>(r.cells));
  out.area_m2(r.area_m2);
  return out;
}

msg::CoverageTile TileMsg(const CoverageTile& tile, const TileLayout& layout, MissionId mission, ShardId shard) {
  msg::CoverageTile out;
  out.tile_id(tile.tile_id);
  out.shard_index(static_cast<std::uint16_t>(shard.index));
  out.mission_id(mission.value());
  out.tile_u(static_cast<std::uint16_t>(tile.tile_u));
  out.tile_v(static_cast<std::uint16_t>(tile.tile_v));
  out.cells_u(static_cast<std::uint16_t>(layout.tile_pixels));
  out.cells_v(static_cast<std::uint16_t>(layout.tile_pixels));
  out.cell_m(layout.pixel_m);
  out.version(tile.version);
  out.certainty(tile.levels);
  return out;
}

msg::MissionEvent EventMsg(const MissionEvent& event, MissionId mission, ShardId shard) {
  msg::MissionEvent out;
  out.mission_id(mission.value());
  out.shard_index(static_cast<std::uint16_t>(shard.index));
  out.seq(event.seq);
  out.mission_time_s(event.mission_time_s);
  out.wall_time_ns(event.wall_time_ns);
  out.severity(static_cast<msg::Severity>(event.severity));
  out.kind(event.kind);
  out.subject(event.subject);
  out.message(event.message);
  return out;
}

msg::Alarm AlarmMsg(const Alarm& alarm) {
  msg::Alarm out;
  out.alarm_id(alarm.id);
  out.kind(std::string(ToString(alarm.kind)));
  out.severity(static_cast<msg::Severity>(alarm.severity));
  out.subject(alarm.subject);
  out.text(alarm.text);
  out.raised_mission_s(alarm.raised_mission_s);
  out.raised_wall_ns(alarm.raised_wall_ns);
  out.active(alarm.active);
  out.cleared_mission_s(alarm.cleared_mission_s.value_or(-1.0));
  out.acknowledged(alarm.acknowledged);
  out.acknowledged_by(alarm.acknowledged_by);
  out.shelved_until_ns(alarm.shelved_until_ns);
  return out;
}

msg::AlarmList AlarmListMsg(const OperationsMonitor& monitor, MissionId mission, ShardId shard) {
  msg::AlarmList out;
  out.mission_id(mission.value());
  out.shard_index(static_cast<std::uint16_t>(shard.index));
  out.version(monitor.alarms_version());
  for (const Alarm& alarm : monitor.alarms()) out.alarms().push_back(AlarmMsg(alarm));
  out.alarms_suppressed(monitor.alarms_suppressed());
  return out;
}

msg::CommandProgress CommandProgressMsg(const CommandProgress& p, MissionId mission, ShardId shard) {
  msg::CommandProgress out;
  out.mission_id(mission.value());
  out.shard_index(static_cast<std::uint16_t>(shard.index));
  out.command_id(p.id);
  out.kind(static_cast<msg::CommandKind>(p.kind));
  out.issued_by(p.issued_by.substr(0, 63));
  out.outcome(static_cast<msg::CommandOutcome>(p.outcome));
  for (std::size_t i = 0; i < kCommandStageCount; ++i) {
    out.stage_wall_ns()[i] = p.stage_wall_ns[i];
    out.stage_mission_s()[i] = p.stage_mission_s[i];
  }
  out.failed_stage(static_cast<msg::CommandStage>(p.failed_stage));
  out.reason(p.reason.substr(0, kMaxEventText));
  out.robots_expected(static_cast<std::uint32_t>(p.expected.size()));
  out.robots_acknowledged(static_cast<std::uint32_t>(p.expected.size() - p.waiting.size()));
  for (std::size_t i = 0; i < std::min<std::size_t>(p.waiting.size(), msg::MAX_COMMAND_WAITING); ++i) {
    out.waiting_for().push_back(static_cast<std::uint32_t>(p.waiting[i]));
  }
  return out;
}

}  // namespace swarmtwin::twin
