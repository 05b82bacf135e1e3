#pragma once
/// Query replies taken by their asker only: a content filter on QueryReply.client_id.
///
/// Every query client's reply reader is on a content-filtered topic of class kReplyFilterClass
/// with the expression kReplyFilterExpression and its client id as parameter %0; every swarmtwin
/// participant registers the filter's factory (Participant's constructor). The reader evaluates it
/// on the serialized reply as it arrives, so another client's reply is dropped before it is
/// deserialized, stored or handed to QueryClient. Measured with 32 clients polling one twin:
/// round-trip p50 2.6 ms instead of 5.6 ms, p99 8 ms instead of 21 ms (BENCHMARKS.md section f).
///
/// The twin's reply writer does not filter (services/dds/qos.cpp): Fast DDS can evaluate a
/// reader's filter on the writer's side and send the reply only to its asker (a GAP to the
/// others), but measured so, the round-trip p99 of 32 clients was 123 ms instead of 8-13 ms, near
/// the writer's 100 ms heartbeat period (not diagnosed further). Every reply still crosses the network to every client; QueryClient also checks the id
/// of every reply it takes, since anyone may write on the bus.

#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <optional>
#include <string_view>

namespace swarmtwin::dds {

/// The filter class name every swarmtwin participant registers.
inline constexpr const char* kReplyFilterClass = "SWARMTWIN_REPLY_CLIENT";
/// The one expression the class accepts; parameter %0 is the client id in decimal (1..2^32-1).
inline constexpr const char* kReplyFilterExpression = "client_id = %0";

/// The factory of the filter; stateless, one per process, it outlives every participant.
eprosima::fastdds::dds::IContentFilterFactory& ReplyFilterFactory();

/// The client id a serialized QueryReply is addressed to (its second member, after request_id);
/// nullopt if the payload is too short to hold one or has no CDR encapsulation.
std::optional<std::uint32_t> ReplyClientId(const eprosima::fastrtps::rtps::SerializedPayload_t& payload);

/// The client id a filter parameter names; nullopt unless it is a decimal integer in 1..2^32-1.
std::optional<std::uint32_t> ParseReplyFilterClientId(std::string_view parameter);

}  // namespace swarmtwin::dds
