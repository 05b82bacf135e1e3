#include "services/wire/robot_wire.hpp"

#include "services/wire/wire_geometry.hpp"

namespace swarmtwin::wire {


msg::RobotState ToMsg(const PeerState& state, std::uint64_t samples_sent, const WireContext& ctx) {
  msg::RobotState out;
  out.robot_id(state.robot_id.value());
  out.mission_id(ctx.mission_id);
  out.seq(state.seq);
  out.mission_time_s(state.time_s);
  out.p_W(ToMsg(ctx.surface->PointAt(state.uv_S)));
  out.uv(ToMsg(state.uv_S));
  out.heading_rad(state.heading_rad);
  out.state(static_cast<msg::ControlState>(state.state));
  out.niche_partner(state.niche_partner ? static_cast<std::int32_t>(state.niche_partner->value())
                                        : msg::NO_ROBOT);
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out.seconds_in_state()[i] = state.seconds_per_state[i];
  }
  out.samples_sent(samples_sent);
  return out;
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
    m.mission_time_s(s.time_s);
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
  out.kind(msg::SOURCE_REPORT_KIND_CONFIRMED);
  out.mission_time_s(declaration.time_s);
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
  out.mission_time_s(message.time_s);
  return out;
}

std::optional<PeerState> FromSwarmMsg(const msg::RobotState& state) {
  const auto control_state = ControlStateFromIndex(static_cast<int>(state.state()));
  if (!control_state) return std::nullopt;
  PeerState out;
  out.robot_id = RobotId(state.robot_id());
  out.seq = state.seq();
  out.time_s = state.mission_time_s();
  out.uv_S = FromMsg(state.uv());
  out.heading_rad = state.heading_rad();
  out.state = *control_state;
  if (state.niche_partner() >= 0) {
    out.niche_partner = RobotId(static_cast<std::uint32_t>(state.niche_partner()));
  }
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out.seconds_per_state[i] = state.seconds_in_state()[i];
  }
  return out;
}

std::vector<Sample> FromSwarmMsg(const msg::VibrationSampleBatch& batch) {
  std::vector<Sample> out;
  out.reserve(batch.samples().size());
  for (const auto& s : batch.samples()) {
    out.push_back({.robot_id = RobotId(batch.robot_id()),
                   .seq = s.seq(),
                   .time_s = s.mission_time_s(),
                   .uv_S = FromMsg(s.uv()),
                   .amplitude_mps2 = s.amplitude_mps2()});
  }
  return out;
}

std::optional<SourceDeclaration> FromSwarmMsg(const msg::SourceReport& report) {
  if (report.kind() != msg::SOURCE_REPORT_KIND_CONFIRMED) return std::nullopt;
  SourceDeclaration out;
  out.robot_id = RobotId(report.robot_id());
  out.seq = report.seq();
  out.time_s = report.mission_time_s();
  out.uv_S = FromMsg(report.uv());
  out.peak_mps2 = report.peak_mps2();
  for (auto id : report.niche_members()) out.niche_members.push_back(RobotId(id));
  return out;
}

std::optional<NicheMessage> FromSwarmMsg(const msg::NicheMessage& message) {
  const int kind = static_cast<int>(message.kind());
  if (kind < 0 || kind > static_cast<int>(NicheMessageKind::kRelease)) return std::nullopt;
  NicheMessage out;
  out.kind = static_cast<NicheMessageKind>(kind);
  out.from = RobotId(message.from_robot());
  out.to = RobotId(message.to_robot());
  out.niche_id = message.niche_id();
  out.seq = message.seq();
  out.target_uv_S = FromMsg(message.target_uv());
  out.time_s = message.mission_time_s();
  return out;
}

std::optional<MissionCommand> FromSwarmMsg(const msg::MissionCommand& command) {
  const int kind = static_cast<int>(command.kind());
  if (kind < 0 || kind > static_cast<int>(MissionCommandKind::kAbort)) return std::nullopt;
  MissionCommand out;
  out.kind = static_cast<MissionCommandKind>(kind);
  out.seq = command.command_id();
  return out;
}

}  // namespace swarmtwin::wire
