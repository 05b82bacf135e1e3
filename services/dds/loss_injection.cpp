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

void ApplyLossInjection(const LossPercentages& loss, eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1"};
  udp->sendBufferSize = 4 * 1024 * 1024;
  udp->receiveBufferSize = 4 * 1024 * 1024;
  udp->maxInitialPeersRange = 32;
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
}

}  // namespace swarmtwin::dds
