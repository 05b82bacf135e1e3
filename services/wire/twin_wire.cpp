#include "services/wire/twin_wire.hpp"

namespace swarmtwin::wire {

msg::ControlState ToMsg(ControlState state) { return static_cast<msg::ControlState>(state); }

RobotStateRecord FromMsg(const msg::RobotState& state) {
  RobotStateRecord out;
  out.robot_id = RobotId(state.robot_id());
  out.mission_id = MissionId(state.mission_id());
  out.seq = state.seq();
  out.mission_time_s = state.mission_time_s();
  out.p_W = FromMsg(state.p_W());
  out.uv_S = FromMsg(state.uv());
  out.heading_rad = state.heading_rad();
  // Out-of-range values pass through: the ingest gate rejects and counts them.
  out.control_state = static_cast<ControlState>(state.state());
  // A negative id other than NO_ROBOT becomes one above INT32_MAX, which the gate rejects.
  if (state.niche_partner() != msg::NO_ROBOT) {
    out.niche_partner = RobotId(static_cast<std::uint32_t>(state.niche_partner()));
  }
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out.seconds_in_state[i] = state.seconds_in_state()[i];
  }
  out.samples_sent = state.samples_sent();
  return out;
}

msg::RobotState ToMsg(const RobotStateRecord& state) {
  msg::RobotState out;
  out.robot_id(state.robot_id.value());
  out.mission_id(state.mission_id.value());
  out.seq(state.seq);
  out.mission_time_s(state.mission_time_s);
  out.p_W(ToMsg(state.p_W));
  out.uv(ToMsg(state.uv_S));
  out.heading_rad(state.heading_rad);
  out.state(ToMsg(state.control_state));
  out.niche_partner(state.niche_partner ? static_cast<std::int32_t>(state.niche_partner->value())
                                        : msg::NO_ROBOT);
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out.seconds_in_state()[i] = state.seconds_in_state[i];
  }
  out.samples_sent(state.samples_sent);
  return out;
}

std::vector<SampleRecord> FromMsg(const msg::VibrationSampleBatch& batch) {
  std::vector<SampleRecord> out;
  out.reserve(batch.samples().size());
  for (const auto& s : batch.samples()) {
    SampleRecord& record = out.emplace_back();
    record.robot_id = RobotId(batch.robot_id());
    record.mission_id = MissionId(batch.mission_id());
    record.seq = s.seq();
    record.mission_time_s = s.mission_time_s();
    record.p_W = FromMsg(s.p_W());
    record.uv_S = FromMsg(s.uv());
    record.amplitude_mps2 = s.amplitude_mps2();
  }
  return out;
}

SourceReportRecord FromMsg(const msg::SourceReport& report) {
  SourceReportRecord out;
  out.robot_id = RobotId(report.robot_id());
  out.mission_id = MissionId(report.mission_id());
  out.seq = report.seq();
  // A refinement speaks for a confirmed report; any other kind is a candidate.
  out.confirmed = report.kind() == msg::SOURCE_REPORT_KIND_CONFIRMED ||
                  report.kind() == msg::SOURCE_REPORT_KIND_REFINED;
  if (report.kind() == msg::SOURCE_REPORT_KIND_REFINED) out.refines_seq = report.refines_seq();
  out.mission_time_s = report.mission_time_s();
  out.p_W = FromMsg(report.p_W());
  out.uv_S = FromMsg(report.uv());
  out.peak_mps2 = report.peak_mps2();
  for (auto id : report.niche_members()) out.niche_members.push_back(RobotId(id));
  return out;
}

MissionCommandRecord FromMsg(const msg::MissionCommand& command) {
  MissionCommandRecord out;
  out.mission_id = MissionId(command.mission_id());
  // An out-of-range kind passes through: TwinModel::Apply refuses it with a message.
  out.kind = static_cast<MissionCommandKind>(command.kind());
  out.seq = command.command_id();
  return out;
}

}  // namespace swarmtwin::wire
