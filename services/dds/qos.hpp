#pragma once
/// The QoS of every swarmtwin topic, built in this one place to match idl/README.md.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <array>
#include <cstdint>
#include <string_view>

namespace swarmtwin::dds {

enum class TopicId {
  kRobotState,
  kSamples,
  kSourceReport,
  kNiche,
  kConfirmedSource,
  kStatus,
  kCoverageTile,
  kCommand,
  kQueryRequest,
  kQueryReply,
  kEvent,
  kAlarms,
  kCommandProgress,
};

inline constexpr std::array<TopicId, 13> kAllTopics{
    TopicId::kRobotState, TopicId::kSamples,      TopicId::kSourceReport, TopicId::kNiche,
    TopicId::kConfirmedSource, TopicId::kStatus,  TopicId::kCoverageTile, TopicId::kCommand,
    TopicId::kQueryRequest, TopicId::kQueryReply, TopicId::kEvent,        TopicId::kAlarms,
    TopicId::kCommandProgress};

/// The topic's name on the wire, e.g. "swarmtwin/robot/state".
std::string_view TopicName(TopicId topic);

/// How a topic's endpoints keep and deliver data: the rows of idl/README.md's QoS table.
struct TopicQos {
  bool transient_local{false};
  bool keep_all{false};
  std::int32_t depth{1};            ///< KEEP_LAST depth (per instance); for KEEP_ALL, max per instance
  std::int32_t max_instances{1};    ///< robot-keyed topics: 16384; other keyed ones: 4096; keyless: 1
  std::int32_t liveliness_lease_s{0};  ///< 0 = infinite
  bool large_data{false};           ///< asynchronous publishing and dynamic payload memory
};

TopicQos QosOf(TopicId topic);
eprosima::fastdds::dds::DataWriterQos WriterQos(TopicId topic);
eprosima::fastdds::dds::DataReaderQos ReaderQos(TopicId topic);

}  // namespace swarmtwin::dds
