#pragma once
/// Packet-loss injection for fault tests: Fast DDS's own test transport
/// (eprosima::fastdds::rtps::test_UDPv4TransportDescriptor), which drops a given percentage of the
/// messages of each RTPS kind it sends. Off unless $SWARMTWIN_DDS_TEST_LOSS is set; never for
/// production use.
///
/// $SWARMTWIN_DDS_TEST_LOSS is a comma-separated list of a percentage for every kind ("10") and/or
/// kind=percentage, kinds data, frag, heartbeat, acknack, gap ("data=30,acknack=10"; kinds
/// not named drop nothing), plus optionally seed=N (default 1) and periodic=1. Percentages are
/// integers in [0, 100]. By default each message is dropped at random with its kind's
/// probability, from a stream seeded with `seed` (the transport's drop filters); periodic=1 uses
/// the transport's own percentage counters instead, which drop exactly every k-th message of a
/// kind: regular traffic can then alias with the pattern and lose the same message every time
/// (measured in RELIABILITY.md). When it is set (even to "0"),
/// the participant's user transports are replaced by the test transport on 127.0.0.1 only (4 MiB
/// socket buffers, 32 initial peer slots, as config/dds/fastdds-loopback.xml) and shared memory is
/// off, because shared memory would bypass both this and kernel (nftables) drops. "0" is thus the
/// loss-free UDP-only baseline. Messages are dropped on the sending side; discovery's participant
/// announcements are never dropped.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace swarmtwin::dds {

/// Drop percentages per RTPS message kind, each in [0, 100].
struct LossPercentages {
  std::uint8_t data{0};
  std::uint8_t frag{0};
  std::uint8_t heartbeat{0};
  std::uint8_t acknack{0};
  std::uint8_t gap{0};
  std::uint64_t seed{1};  ///< of the random drops
  bool periodic{false};   ///< every k-th message instead of random drops
};

/// Parses a $SWARMTWIN_DDS_TEST_LOSS value.
/// @throws swarmtwin::Error (kInvalidArgument) naming the value, the part that is wrong and the
/// valid form.
LossPercentages ParseLossPercentages(const std::string& text);

/// The percentages of $SWARMTWIN_DDS_TEST_LOSS; nullopt when it is unset or empty.
/// @throws swarmtwin::Error (kInvalidArgument) as ParseLossPercentages.
std::optional<LossPercentages> LossFromEnvironment();

/// Replaces the user transports of `qos` by the loss-injecting UDPv4 transport on 127.0.0.1, and
/// every UDPv4 initial peer without a port by explicit ports of the 32 participant slots of
/// `domain_id` (that transport would probe only 4).
void ApplyLossInjection(const LossPercentages& loss, int domain_id, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace swarmtwin::dds
