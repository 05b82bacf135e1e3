#include "services/wire/robot_wire.hpp"

#include "services/wire/twin_wire.hpp"
#include "services/wire/wire_geometry.hpp"

#include <cstdint>
#include <limits>

namespace swarmtwin::wire {

msg::RobotState ToMsg(const PeerState& state, std::uint64_t samples_sent, const WireContext& ctx) {
  RobotStateRecord record;
  static_cast<PeerState&>(record) = state;
  record.mission_id = MissionId(ctx.mission_id);
  record.p_W = ctx.surface->PointAt(state.uv_S);
  record.samples_sent = samples_sent;
  return ToMsg(record);
}

msg::VibrationSampleBatch ToMsg(RobotId robot, std::uint64_t batch_seq,
                                const std::vector<Sample>& samples, const WireContext& ctx) {
  msg::VibrationSampleBatch out;
  out.robot_id(robot.value());
  out.mission_id(ctx.mission_id);
  out.batch_seq(batch_seq);
  out.samples().reserve(samples.size());
  for (const Sample& s : samples) {
    msg::VibrationSample m;
    m.seq(s.seq);
    m.mission_time_s(s.mission_time_s);
    m.p_W(ToMsg(ctx.surface->PointAt(s.uv_S)));
    m.uv(ToMsg(s.uv_S));
    m.amplitude_mps2(s.amplitude_mps2);
    out.samples().push_back(m);
  }
  return out;
}

msg::SourceReport ToMsg(const SourceDeclaration& declaration, const WireContext& ctx) {
  msg::SourceReport out;
  out.robot_id(declaration.robot_id.value());
  out.mission_id(ctx.mission_id);
  out.seq(declaration.seq);
  out.kind(declaration.refines_seq ? msg::SOURCE_REPORT_KIND_REFINED : msg::SOURCE_REPORT_KIND_CONFIRMED);
  out.refines_seq(declaration.refines_seq.value_or(0));
  out.mission_time_s(declaration.mission_time_s);
  out.p_W(ToMsg(ctx.surface->PointAt(declaration.uv_S)));
  out.uv(ToMsg(declaration.uv_S));
  out.peak_mps2(declaration.peak_mps2);
  for (std::size_t i = 0; i < std::min<std::size_t>(declaration.niche_members.size(), msg::MAX_NICHE_MEMBERS); ++i) {
    out.niche_members().push_back(declaration.niche_members[i].value());
  }
  return out;
}

msg::NicheMessage ToMsg(const NicheMessage& message, const WireContext& ctx) {
  msg::NicheMessage out;
  out.mission_id(ctx.mission_id);
  out.kind(static_cast<msg::NicheMessageKind>(message.kind));
  out.from_robot(message.from.value());
  out.to_robot(message.to.value());
  out.niche_id(message.niche_id);
  out.seq(message.seq);
  out.target_uv(ToMsg(message.target_uv_S));
  out.mission_time_s(message.mission_time_s);
  return out;
}

std::optional<PeerState> ForRobot(const msg::RobotState& state) {
  RobotStateRecord record = FromMsg(state);
  if (!ControlStateFromIndex(static_cast<int>(record.control_state))) return std::nullopt;
  const std::uint32_t kMaxRobotId = std::numeric_limits<std::int32_t>::max();
  if (record.niche_partner && record.niche_partner->value() > kMaxRobotId) record.niche_partner.reset();
  return PeerState(record);
}

std::vector<Sample> ForRobot(const msg::VibrationSampleBatch& batch) {
  const std::vector<SampleRecord> records = FromMsg(batch);
  return {records.begin(), records.end()};
}

std::optional<SourceDeclaration> ForRobot(const msg::SourceReport& report) {
  const SourceReportRecord record = FromMsg(report);
  if (!record.confirmed) return std::nullopt;
  return SourceDeclaration(record);
}

std::optional<NicheMessage> ForRobot(const msg::NicheMessage& message) {
  const int kind = static_cast<int>(message.kind());
  if (kind < 0 || kind > static_cast<int>(NicheMessageKind::kRelease)) return std::nullopt;
  NicheMessage out;
  out.kind = static_cast<NicheMessageKind>(kind);
  out.from = RobotId(message.from_robot());
  out.to = RobotId(message.to_robot());
  out.niche_id = message.niche_id();
  out.seq = message.seq();
  out.target_uv_S = FromMsg(message.target_uv());
  out.mission_time_s = message.mission_time_s();
  return out;
}

std::optional<MissionCommand> ForRobot(const msg::MissionCommand& command) {
  const MissionCommandRecord record = FromMsg(command);
  if (!IsKnown(record.kind)) return std::nullopt;
  return MissionCommand(record);
}

}  // namespace swarmtwin::wire
