#include "services/dds/qos.hpp"

#include "services/common/error.hpp"

namespace swarmtwin::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {
constexpr std::int32_t kKeyedInstances = 4096;
// Robots a reader of the robot-keyed topics keeps apart (IngestParams::max_robots): 10 hosts of
// 1000 robot ids each fit (SCALE.md section 7).
constexpr std::int32_t kRobotInstances = 16384;
constexpr std::int32_t kSampleHistoryPerRobot = 4096;  // batches a robot keeps for late joiners
constexpr std::int32_t kKeepAllBound = 1024;
// Commands a late-matched robot or twin replays, in order (pause, resume, ... end consistent).
constexpr std::int32_t kCommandHistory = 64;
// The status writers' liveliness lease (a multiple of 4: the announcement period is a quarter).
constexpr std::int32_t kStatusLeaseS = 4;
// Events a late joiner gets (the IDL's EVENT_HISTORY); the twin keeps more for queries.
constexpr std::int32_t kEventHistory = 256;

template <typename Qos>
void ApplyCommon(Qos& qos, const TopicQos& t) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind =
      t.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = t.keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = t.depth;
  qos.resource_limits().max_instances = t.max_instances;
  qos.resource_limits().max_samples_per_instance = t.depth;
  qos.resource_limits().max_samples = t.max_instances * t.depth;
  // Allocate as samples arrive instead of preallocating max_samples payloads of the maximum size.
  qos.resource_limits().allocated_samples = std::min<std::int32_t>(t.depth, 64);
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (t.large_data) {
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  }
  // Data sharing lost samples in reliable mode on this platform (DESIGN.md §5): keep it off.
  qos.data_sharing().off();
}
}  // namespace

std::string_view TopicName(TopicId topic) {
  switch (topic) {
    case TopicId::kRobotState: return "swarmtwin/robot/state";
    case TopicId::kSamples: return "swarmtwin/robot/samples";
    case TopicId::kSourceReport: return "swarmtwin/robot/source_report";
    case TopicId::kNiche: return "swarmtwin/swarm/niche";
    case TopicId::kConfirmedSource: return "swarmtwin/twin/source";
    case TopicId::kStatus: return "swarmtwin/twin/status";
    case TopicId::kCoverageTile: return "swarmtwin/twin/coverage_tile";
    case TopicId::kCommand: return "swarmtwin/mission/command";
    case TopicId::kQueryRequest: return "swarmtwin/query/request";
    case TopicId::kQueryReply: return "swarmtwin/query/reply";
    case TopicId::kEvent: return "swarmtwin/twin/event";
    case TopicId::kAlarms: return "swarmtwin/twin/alarms";
    case TopicId::kCommandProgress: return "swarmtwin/twin/command_progress";
  }
  SWARMTWIN_DEMAND(false);
}

TopicQos QosOf(TopicId topic) {
  switch (topic) {
    case TopicId::kRobotState:
      return {.transient_local = true, .keep_all = false, .depth = 1,
              .max_instances = kRobotInstances, .liveliness_lease_s = 10};
    case TopicId::kSamples:
      return {.transient_local = true, .keep_all = false, .depth = kSampleHistoryPerRobot,
              .max_instances = kRobotInstances};
    case TopicId::kSourceReport:
      return {.transient_local = true, .keep_all = true, .depth = kKeepAllBound, .max_instances = 1};
    case TopicId::kNiche:
      return {.transient_local = false, .keep_all = true, .depth = kKeepAllBound, .max_instances = 1};
    case TopicId::kConfirmedSource:
      return {.transient_local = true, .keep_all = false, .depth = 1,
              .max_instances = kKeyedInstances};
    case TopicId::kStatus:
      // The writer's liveliness is how readers tell a shard whose process is gone
      // (services/wire/shard_status.hpp): MANUAL_BY_TOPIC (see WriterQos), 4 s, four of the
      // twin's 1 s status keepalives, well under the participant lease (10 s in the loopback
      // profile). Readers of every vendor may leave liveliness at its default (AUTOMATIC,
      // infinite), which this offer satisfies.
      return {.transient_local = true, .keep_all = false, .depth = 1,
              .max_instances = kKeyedInstances, .liveliness_lease_s = kStatusLeaseS};
    case TopicId::kCoverageTile:
      return {.transient_local = true, .keep_all = false, .depth = 1,
              .max_instances = kKeyedInstances};
    case TopicId::kCommand:
      return {.transient_local = true, .keep_all = false, .depth = kCommandHistory, .max_instances = 1};
    case TopicId::kQueryRequest:
      return {.transient_local = false, .keep_all = true, .depth = kKeepAllBound, .max_instances = 1,
              .liveliness_lease_s = 0, .large_data = false};
    case TopicId::kQueryReply:
      return {.transient_local = false, .keep_all = true, .depth = kKeepAllBound, .max_instances = 1,
              .liveliness_lease_s = 0, .large_data = true};
    case TopicId::kEvent:
      return {.transient_local = true, .keep_all = false, .depth = kEventHistory, .max_instances = 1};
    case TopicId::kAlarms:
      return {.transient_local = true, .keep_all = false, .depth = 1, .max_instances = kKeyedInstances,
              .liveliness_lease_s = 0, .large_data = true};
    case TopicId::kCommandProgress:
      return {.transient_local = true, .keep_all = false, .depth = kCommandHistory, .max_instances = 1};
  }
  SWARMTWIN_DEMAND(false);
}

fdds::DataWriterQos WriterQos(TopicId topic) {
  const TopicQos t = QosOf(topic);
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  ApplyCommon(qos, t);
  if (t.liveliness_lease_s > 0) {
    // Status is MANUAL_BY_TOPIC, asserted by every write: Fast DDS 2.9.1 renews every AUTOMATIC
    // writer a reader knows whenever any participant's liveliness message arrives
    // (WLPListener::onNewCacheChangeAdded asserts by kind, not by sender), so a killed shard's
    // AUTOMATIC writer stayed alive as long as its peers did, until the participant lease
    // unmatched it (measured: 10 s, the lease, instead of 4 s). A write is asserted per writer.
    qos.liveliness().kind =
        topic == TopicId::kStatus ? fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS : fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(t.liveliness_lease_s, 0);
    qos.liveliness().announcement_period =
        eprosima::fastrtps::Duration_t(t.liveliness_lease_s / 4, 0);
  }
  // Repair losses fast: the 3 s default heartbeat stalls reliable bursts.
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
  if (t.large_data) qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  // Query clients filter the replies on arrival (reply_filter.hpp), not the twin's writer: with
  // the writer filtering, 32 clients polling had a round-trip p99 of 123 ms instead of 8-13 ms
  // (BENCHMARKS.md section f).
  if (topic == TopicId::kQueryReply) qos.writer_resource_limits().reader_filters_allocation = {0, 0, 1};
  return qos;
}

fdds::DataReaderQos ReaderQos(TopicId topic) {
  const TopicQos t = QosOf(topic);
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  ApplyCommon(qos, t);
  return qos;
}

}  // namespace swarmtwin::dds
