// Round trips through the wire types: what a robot writes is what the twin and the other robots
// read, member by member; out-of-range enumerators pass to the gate instead of vanishing.
#include "services/wire/robot_wire.hpp"
#include "services/wire/twin_wire.hpp"

#include <gtest/gtest.h>

namespace swarmtwin::wire {
namespace {

const CylinderSurface kSurface(4.0, 4.0, 4.0);
const WireContext kContext{&kSurface, 7};

PeerState SomePeerState() {
  PeerState state;
  state.robot_id = RobotId(3);
  state.seq = 42;
  state.mission_time_s = 123.5;
  state.uv_S = Uv(1.25, 2.5);
  state.heading_rad = -0.75;
  state.control_state = ControlState::kPso;
  state.niche_partner = RobotId(5);
  for (std::size_t i = 0; i < kControlStateCount; ++i) state.seconds_in_state[i] = 3.0 * i;
  return state;
}

TEST(WireTest, ARobotStateReadsBackAsTheSamePeerStateAndTheTwinsRecord) {
  const PeerState sent = SomePeerState();
  const msg::RobotState wire = ToMsg(sent, 99, kContext);
  EXPECT_EQ(wire.mission_id(), 7u);
  EXPECT_EQ(wire.samples_sent(), 99u);

  const std::optional<PeerState> peer = ForRobot(wire);
  ASSERT_TRUE(peer.has_value());
  EXPECT_EQ(peer->robot_id, sent.robot_id);
  EXPECT_EQ(peer->seq, sent.seq);
  EXPECT_EQ(peer->mission_time_s, sent.mission_time_s);
  EXPECT_EQ(peer->uv_S, sent.uv_S);
  EXPECT_EQ(peer->heading_rad, sent.heading_rad);
  EXPECT_EQ(peer->control_state, sent.control_state);
  EXPECT_EQ(peer->niche_partner, sent.niche_partner);
  EXPECT_EQ(peer->seconds_in_state, sent.seconds_in_state);

  const RobotStateRecord record = FromMsg(wire);
  EXPECT_EQ(record.robot_id, sent.robot_id);
  EXPECT_EQ(record.mission_id, MissionId(7));
  EXPECT_EQ(record.mission_time_s, sent.mission_time_s);
  EXPECT_EQ(record.uv_S, sent.uv_S);
  EXPECT_TRUE(record.p_W.isApprox(kSurface.PointAt(sent.uv_S)));
  EXPECT_EQ(record.control_state, sent.control_state);
  EXPECT_EQ(record.seconds_in_state, sent.seconds_in_state);
  EXPECT_EQ(record.samples_sent, 99u);
  // And back: the twin republishes the record (robots query) unchanged.
  const msg::RobotState again = ToMsg(record);
  EXPECT_EQ(FromMsg(again).uv_S, record.uv_S);
  EXPECT_EQ(again.niche_partner(), 5);
  EXPECT_EQ(again.samples_sent(), 99u);
}

TEST(WireTest, NoRobotIsNoPartnerAndOtherNegativePartnersReachTheGate) {
  msg::RobotState wire = ToMsg(SomePeerState(), 0, kContext);
  wire.niche_partner(msg::NO_ROBOT);
  EXPECT_FALSE(FromMsg(wire).niche_partner.has_value());
  wire.niche_partner(-5);
  ASSERT_TRUE(FromMsg(wire).niche_partner.has_value());
  EXPECT_EQ(static_cast<std::int32_t>(FromMsg(wire).niche_partner->value()), -5);  // rejected there
}

TEST(WireTest, AnOutOfRangeControlStateReachesTheTwinsGateUnchanged) {
  msg::RobotState wire = ToMsg(SomePeerState(), 0, kContext);
  wire.state(static_cast<msg::ControlState>(42));
  EXPECT_FALSE(ForRobot(wire).has_value());  // a robot ignores it
  EXPECT_EQ(static_cast<int>(FromMsg(wire).control_state), 42);  // the twin counts it
}

TEST(WireTest, AnOutOfRangeCommandKindReachesTheModelUnchanged) {
  msg::MissionCommand wire;
  wire.mission_id(7);
  wire.kind(static_cast<msg::CommandKind>(9));
  EXPECT_EQ(static_cast<int>(FromMsg(wire).kind), 9);
  EXPECT_FALSE(ForRobot(wire).has_value());
}

TEST(WireTest, ACommandIsTheSameMessageForTheTwinAndTheRobots) {
  msg::MissionCommand wire;
  wire.mission_id(7);
  wire.command_id(12);
  wire.kind(msg::COMMAND_KIND_PAUSE);
  const MissionCommandRecord record = FromMsg(wire);
  EXPECT_EQ(record.mission_id, MissionId(7));
  EXPECT_EQ(record.kind, MissionCommandKind::kPause);
  EXPECT_EQ(record.seq, 12u);
  const std::optional<MissionCommand> robots_view = ForRobot(wire);
  ASSERT_TRUE(robots_view.has_value());
  EXPECT_EQ(robots_view->kind, MissionCommandKind::kPause);
  EXPECT_EQ(robots_view->seq, 12u);
}

TEST(WireTest, ARobotIgnoresANegativePartnerOtherThanNoRobot) {
  msg::RobotState wire = ToMsg(SomePeerState(), 0, kContext);
  wire.niche_partner(-5);
  const std::optional<PeerState> peer = ForRobot(wire);
  ASSERT_TRUE(peer.has_value());
  EXPECT_FALSE(peer->niche_partner.has_value());
}

TEST(WireTest, ACandidateReportIsNoDeclarationForARobot) {
  SourceDeclaration declaration;
  declaration.robot_id = RobotId(2);
  msg::SourceReport wire = ToMsg(declaration, kContext);
  wire.kind(msg::SOURCE_REPORT_KIND_CANDIDATE);
  EXPECT_FALSE(FromMsg(wire).confirmed);
  EXPECT_FALSE(ForRobot(wire).has_value());
}

TEST(WireTest, ASampleBatchKeepsEverySampleInOrder) {
  std::vector<Sample> samples;
  for (std::uint64_t i = 0; i < 3; ++i) {
    samples.push_back({.robot_id = RobotId(3), .seq = 10 + i, .mission_time_s = 3.0 * i,
                       .uv_S = Uv(0.5 + i, 1.0), .amplitude_mps2 = 1e-4 * (i + 1)});
  }
  const msg::VibrationSampleBatch wire = ToMsg(RobotId(3), 4, samples, kContext);
  const std::vector<Sample> robots_view = ForRobot(wire);
  const std::vector<SampleRecord> twins_view = FromMsg(wire);
  ASSERT_EQ(robots_view.size(), 3u);
  ASSERT_EQ(twins_view.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(robots_view[i].seq, samples[i].seq);
    EXPECT_EQ(robots_view[i].uv_S, samples[i].uv_S);
    EXPECT_EQ(robots_view[i].amplitude_mps2, samples[i].amplitude_mps2);
    EXPECT_EQ(twins_view[i].seq, samples[i].seq);
    EXPECT_EQ(twins_view[i].mission_time_s, samples[i].mission_time_s);
    EXPECT_EQ(twins_view[i].amplitude_mps2, samples[i].amplitude_mps2);
    EXPECT_TRUE(twins_view[i].p_W.isApprox(kSurface.PointAt(samples[i].uv_S)));
  }
}

TEST(WireTest, ADeclarationIsAConfirmedReportForTheTwin) {
  SourceDeclaration declaration;
  declaration.robot_id = RobotId(2);
  declaration.seq = 1;
  declaration.mission_time_s = 400.0;
  declaration.uv_S = Uv(2.0, 3.0);
  declaration.peak_mps2 = 5e-4;
  declaration.niche_members = {RobotId(2), RobotId(6)};
  const msg::SourceReport wire = ToMsg(declaration, kContext);
  const SourceReportRecord record = FromMsg(wire);
  EXPECT_TRUE(record.confirmed);
  EXPECT_EQ(record.uv_S, declaration.uv_S);
  EXPECT_EQ(record.peak_mps2, declaration.peak_mps2);
  EXPECT_EQ(record.niche_members, declaration.niche_members);
  const std::optional<SourceDeclaration> back = ForRobot(wire);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->uv_S, declaration.uv_S);
  EXPECT_EQ(back->niche_members, declaration.niche_members);
  EXPECT_FALSE(record.refines_seq.has_value());
  EXPECT_FALSE(back->refines_seq.has_value());
}

TEST(WireTest, ARefinementIsARefinedReportNamingTheOneItCorrects) {
  SourceDeclaration refinement;
  refinement.robot_id = RobotId(2);
  refinement.seq = 3;
  refinement.refines_seq = 0;  // seq 0 is a valid report to refine: kind tells it from "none"
  refinement.uv_S = Uv(2.0, 2.6);
  const msg::SourceReport wire = ToMsg(refinement, kContext);
  EXPECT_EQ(wire.kind(), msg::SOURCE_REPORT_KIND_REFINED);
  EXPECT_EQ(wire.refines_seq(), 0u);
  const SourceReportRecord record = FromMsg(wire);
  EXPECT_TRUE(record.confirmed);
  EXPECT_EQ(record.refines_seq, std::optional<std::uint64_t>(0));
  const std::optional<SourceDeclaration> back = ForRobot(wire);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->refines_seq, std::optional<std::uint64_t>(0));
  EXPECT_EQ(back->uv_S, refinement.uv_S);
}

}  // namespace
}  // namespace swarmtwin::wire
