// SWARMTWIN_DDS_TEST_LOSS parsing (services/dds/loss_injection.hpp): the forms it takes and the
// errors that name what is wrong.
#include "services/dds/loss_injection.hpp"
#include "tests/support/error_message.hpp"

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <gtest/gtest.h>

namespace sdds = swarmtwin::dds;
using swarmtwin::test::ErrorMessage;

TEST(LossInjection, BarePercentageAppliesToEveryKind) {
  const auto loss = sdds::ParseLossPercentages("30");
  EXPECT_EQ(loss.data, 30);
  EXPECT_EQ(loss.frag, 30);
  EXPECT_EQ(loss.heartbeat, 30);
  EXPECT_EQ(loss.acknack, 30);
  EXPECT_EQ(loss.gap, 30);
  EXPECT_FALSE(loss.periodic);
  EXPECT_EQ(loss.seed, 1u);
}

TEST(LossInjection, KindsNotNamedDropNothing) {
  const auto loss = sdds::ParseLossPercentages("data=10,acknack=5,seed=9,periodic=1");
  EXPECT_EQ(loss.data, 10);
  EXPECT_EQ(loss.acknack, 5);
  EXPECT_EQ(loss.heartbeat, 0);
  EXPECT_EQ(loss.seed, 9u);
  EXPECT_TRUE(loss.periodic);
}

TEST(LossInjection, RejectsAPercentageOutOfRange) {
  const std::string message = ErrorMessage([] { sdds::ParseLossPercentages("data=101"); });
  EXPECT_NE(message.find("\"101\" is not a percentage"), std::string::npos) << message;
  EXPECT_NE(message.find("0..100"), std::string::npos) << message;
}

TEST(LossInjection, RejectsAnUnknownKindNamingTheValidOnes) {
  const std::string message = ErrorMessage([] { sdds::ParseLossPercentages("heartbeats=10"); });
  EXPECT_NE(message.find("unknown kind \"heartbeats\""), std::string::npos) << message;
  EXPECT_NE(message.find("data, frag, heartbeat, acknack, gap"), std::string::npos) << message;
}

TEST(LossInjection, ReplacesTheTransportsWithTheTestTransportAndNoSharedMemory) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  qos.transport().use_builtin_transports = true;
  sdds::ApplyLossInjection(sdds::ParseLossPercentages("10"), 0, qos);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::test_UDPv4TransportDescriptor*>(
      qos.transport().user_transports.front().get());
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
  // Random drops go through the filters; the periodic counters stay at 0.
  EXPECT_EQ(udp->dropDataMessagesPercentage, 0);
}

TEST(LossInjection, GivesEveryInitialPeerWithoutAPortThe32ParticipantSlotsOfTheDomain) {
  // The test transport itself probes only 4 slots (loss_injection.cpp), so the ports are explicit.
  eprosima::fastdds::dds::DomainParticipantQos qos;
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  eprosima::fastrtps::rtps::Locator_t explicit_port = peer;
  explicit_port.port = 9000;
  qos.wire_protocol().builtin.initialPeersList.push_back(explicit_port);
  sdds::ApplyLossInjection(sdds::ParseLossPercentages("0"), 3, qos);
  std::vector<std::uint32_t> ports;
  for (const auto& locator : qos.wire_protocol().builtin.initialPeersList) ports.push_back(locator.port);
  ASSERT_EQ(ports.size(), 33u);
  // Domain 3: 7400 + 250 * 3 + 10 + 2 * slot.
  EXPECT_EQ(ports.front(), 8160u);
  EXPECT_EQ(ports[31], 8160u + 2u * 31u);
  EXPECT_EQ(ports.back(), 9000u) << "a peer with a port of its own is kept as it is";
}
