#include "services/dds/loss_injection.hpp"

#include "services/common/error.hpp"

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>

namespace swarmtwin::dds {

namespace {
constexpr const char* kValidForm =
    "expected a percentage 0..100 for every kind, or kind=percentage[,...] with kinds data, frag, "
    "heartbeat, acknack, gap, and optionally seed=N or periodic=1";

// As config/dds/fastdds-loopback.xml's maxInitialPeersRange.
constexpr std::uint32_t kInitialPeerSlots = 32;

// Fast DDS 2.9.1's test transport probes only 4 participant slots per initial peer, whatever its
// descriptor's maxInitialPeersRange says: test_UDPv4Transport constructs its UDPv4Transport base
// with a default configuration, and that is what fills in the ports of an initial peer. Two
// participants in slots 4 and up then never met: a twin started after four robot processes (slot
// 4) and a fifth process (slot 5) found no twin (tests/faults/discovery_slots_test.cpp). So every
// UDPv4 initial peer without a port becomes the metatraffic ports of the first 32 slots, as the
// RTPS port mapping gives them for the domain.
void ExpandInitialPeers(int domain_id, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  using eprosima::fastrtps::rtps::Locator_t;
  eprosima::fastrtps::rtps::LocatorList_t expanded;
  for (const Locator_t& peer : qos.wire_protocol().builtin.initialPeersList) {
    if (peer.kind != LOCATOR_KIND_UDPv4 || peer.port != 0) {
      expanded.push_back(peer);
      continue;
    }
    for (std::uint32_t slot = 0; slot < kInitialPeerSlots; ++slot) {
      Locator_t locator = peer;
      locator.port = qos.wire_protocol().port.getUnicastPort(static_cast<std::uint32_t>(domain_id), slot);
      expanded.push_back(locator);
    }
  }
  qos.wire_protocol().builtin.initialPeersList = expanded;
}

// One seeded random stream for every drop decision of a participant (the transport sends from
// several threads).
class DropDice {
 public:
  explicit DropDice(std::uint64_t seed) : rng_(seed) {}
  bool Roll(std::uint8_t percent) {
    if (percent == 0) return false;
    std::lock_guard lock(mutex_);
    return std::uniform_int_distribution<int>(0, 99)(rng_) < percent;
  }

 private:
  std::mutex mutex_;
  std::mt19937_64 rng_;
};

std::uint8_t ParsePercentage(const std::string& text, const std::string& part) {
  char* end = nullptr;
  const long value = std::strtol(part.c_str(), &end, 10);
  if (part.empty() || *end != '\0' || value < 0 || value > 100) {
    throw Error(ErrorCode::kInvalidArgument, "SWARMTWIN_DDS_TEST_LOSS=\"" + text + "\": \"" + part +
                                                 "\" is not a percentage; " + kValidForm);
  }
  return static_cast<std::uint8_t>(value);
}
}  // namespace

LossPercentages ParseLossPercentages(const std::string& text) {
  LossPercentages loss;
  if (text.find('=') == std::string::npos) {
    const std::uint8_t all = ParsePercentage(text, text);
    loss.data = loss.frag = loss.heartbeat = loss.acknack = loss.gap = all;
    return loss;
  }
  std::stringstream parts(text);
  std::string part;
  while (std::getline(parts, part, ',')) {
    const auto eq = part.find('=');
    if (eq == std::string::npos) {  // a bare percentage: every kind
      const std::uint8_t all = ParsePercentage(text, part);
      loss.data = loss.frag = loss.heartbeat = loss.acknack = loss.gap = all;
      continue;
    }
    const std::string kind = part.substr(0, eq);
    if (kind == "seed") {
      loss.seed = std::strtoull(part.substr(eq + 1).c_str(), nullptr, 10);
      continue;
    }
    if (kind == "periodic") {
      loss.periodic = part.substr(eq + 1) == "1";
      continue;
    }
    const std::uint8_t value = ParsePercentage(text, part.substr(eq + 1));
    if (kind == "data") loss.data = value;
    else if (kind == "frag") loss.frag = value;
    else if (kind == "heartbeat") loss.heartbeat = value;
    else if (kind == "acknack") loss.acknack = value;
    else if (kind == "gap") loss.gap = value;
    else {
      throw Error(ErrorCode::kInvalidArgument, "SWARMTWIN_DDS_TEST_LOSS=\"" + text + "\": unknown kind \"" +
                                                   kind + "\"; " + kValidForm);
    }
  }
  return loss;
}

std::optional<LossPercentages> LossFromEnvironment() {
  const char* env = std::getenv("SWARMTWIN_DDS_TEST_LOSS");
  if (env == nullptr || *env == '\0') return std::nullopt;
  return ParseLossPercentages(env);
}

void ApplyLossInjection(const LossPercentages& loss, int domain_id, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->sendBufferSize = 4 * 1024 * 1024;
  udp->receiveBufferSize = 4 * 1024 * 1024;
  udp->maxInitialPeersRange = kInitialPeerSlots;  // ignored by the transport: ExpandInitialPeers
  if (loss.periodic) {
    // Fast DDS's own counters: every k-th message of a kind (GAP has no percentage in 2.9).
    udp->dropDataMessagesPercentage = loss.data;
    udp->dropDataFragMessagesPercentage = loss.frag;
    udp->dropHeartbeatMessagesPercentage = loss.heartbeat;
    udp->dropAckNackMessagesPercentage = loss.acknack;
    udp->dropGapMessagesPercentage = loss.gap;
  } else {
    auto dice = std::make_shared<DropDice>(loss.seed);
    const auto drop = [dice](std::uint8_t percent) {
      return [dice, percent](eprosima::fastrtps::rtps::CDRMessage_t&) { return dice->Roll(percent); };
    };
    udp->drop_data_messages_filter_ = drop(loss.data);
    udp->drop_data_frag_messages_filter_ = drop(loss.frag);
    udp->drop_heartbeat_messages_filter_ = drop(loss.heartbeat);
    udp->drop_ack_nack_messages_filter_ = drop(loss.acknack);
    udp->drop_gap_messages_filter_ = drop(loss.gap);
  }
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(udp);
  qos.transport().use_builtin_transports = false;
  ExpandInitialPeers(domain_id, qos);
}

}  // namespace swarmtwin::dds
