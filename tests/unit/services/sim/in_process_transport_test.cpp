#include "services/sim/in_process_transport.hpp"

#include <gtest/gtest.h>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

SwarmOutbox Outbox(std::uint32_t id, std::uint64_t seq) {
  SwarmOutbox outbox;
  outbox.robot_id = RobotId(id);
  PeerState state;
  state.robot_id = RobotId(id);
  state.seq = seq;
  outbox.state = state;
  outbox.samples = {Sample{RobotId(id), seq, 0.0, Uv(1.0, 1.0), 1e-4}};
  return outbox;
}

TEST(InProcessTransportTest, DeliversOnlyAfterEndStepAndNotToThePublisher) {
  InProcessTransport transport({RobotId(1), RobotId(2), RobotId(3)});
  transport.Publish(Outbox(1, 0));
  EXPECT_TRUE(transport.Collect(RobotId(2)).states.empty());
  transport.EndStep(0);
  const SwarmInbox inbox2 = transport.Collect(RobotId(2));
  ASSERT_EQ(inbox2.states.size(), 1u);
  EXPECT_EQ(inbox2.states[0].robot_id, RobotId(1));
  EXPECT_EQ(inbox2.samples.size(), 1u);
  EXPECT_TRUE(transport.Collect(RobotId(1)).states.empty());
  EXPECT_TRUE(transport.Collect(RobotId(2)).states.empty());  // taken
}

TEST(InProcessTransportTest, InboxIsSortedByRobotAndSeqWhateverThePublishOrder) {
  InProcessTransport transport({RobotId(1), RobotId(2), RobotId(3), RobotId(9)});
  transport.Publish(Outbox(3, 5));
  transport.Publish(Outbox(1, 7));
  transport.EndStep(0);
  transport.Publish(Outbox(2, 1));
  transport.Publish(Outbox(1, 8));
  transport.EndStep(1);
  const SwarmInbox inbox = transport.Collect(RobotId(9));
  ASSERT_EQ(inbox.states.size(), 4u);
  EXPECT_EQ(inbox.states[0].robot_id, RobotId(1));
  EXPECT_EQ(inbox.states[0].seq, 7u);
  EXPECT_EQ(inbox.states[1].seq, 8u);
  EXPECT_EQ(inbox.states[2].robot_id, RobotId(2));
  EXPECT_EQ(inbox.states[3].robot_id, RobotId(3));
}

TEST(InProcessTransportTest, NicheMessagesGoOnlyToTheAddressee) {
  InProcessTransport transport({RobotId(1), RobotId(2), RobotId(3)});
  SwarmOutbox outbox;
  outbox.robot_id = RobotId(1);
  outbox.niche_messages = {
      NicheMessage{NicheMessageKind::kRequest, RobotId(1), RobotId(3), 1, 0, Uv(1, 1), 0.0}};
  transport.Publish(outbox);
  transport.EndStep(0);
  EXPECT_TRUE(transport.Collect(RobotId(2)).niche_messages.empty());
  EXPECT_EQ(transport.Collect(RobotId(3)).niche_messages.size(), 1u);
}

TEST(InProcessTransportTest, InjectedCommandsReachEveryRobot) {
  InProcessTransport transport({RobotId(1), RobotId(2)});
  transport.InjectCommand(MissionCommand{MissionCommandKind::kPause, 1, 0.0});
  EXPECT_EQ(transport.Collect(RobotId(1)).commands.size(), 1u);
  EXPECT_EQ(transport.Collect(RobotId(2)).commands.size(), 1u);
}

TEST(InProcessTransportTest, UnknownRobotIsNotFound) {
  InProcessTransport transport({RobotId(1)});
  try {
    transport.Collect(RobotId(4));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNotFound);
    EXPECT_NE(std::string(e.what()).find("unknown robot id 4"), std::string::npos) << e.what();
  }
}

TEST(InProcessTransportTest, DuplicateIdsAreRejected) {
  EXPECT_THROW(InProcessTransport({RobotId(1), RobotId(1)}), Error);
}

}  // namespace
}  // namespace swarmtwin
