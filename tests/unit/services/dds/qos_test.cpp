// The QoS built in services/dds/qos.cpp is the one documented in idl/README.md, row by row.
#include "services/dds/qos.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

using namespace swarmtwin::dds;
namespace fdds = eprosima::fastdds::dds;

namespace {
struct DocRow {
  std::string durability;
  std::string history;
};

std::map<std::string, DocRow> ReadQosTable() {
  std::ifstream in(std::string(SWARMTWIN_SOURCE_DIR) + "/idl/README.md");
  std::map<std::string, DocRow> rows;
  std::string line;
  const std::regex row(R"(^\| `(swarmtwin/[a-z_/]+)` \|[^|]*\|[^|]*\|[^|]*\| ([A-Z]+) \| ([^|]+) \|)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, row)) rows[m[1]] = {m[2], m[3]};
  }
  return rows;
}
}  // namespace

TEST(Qos, EveryTopicHasARowInTheIdlReadme) {
  const auto rows = ReadQosTable();
  EXPECT_EQ(rows.size(), kAllTopics.size());
  for (TopicId topic : kAllTopics) {
    EXPECT_TRUE(rows.count(std::string(TopicName(topic)))) << TopicName(topic);
  }
}

TEST(Qos, DurabilityAndHistoryMatchTheIdlReadme) {
  const auto rows = ReadQosTable();
  for (TopicId topic : kAllTopics) {
    const auto it = rows.find(std::string(TopicName(topic)));
    ASSERT_NE(it, rows.end()) << TopicName(topic);
    const TopicQos q = QosOf(topic);
    EXPECT_EQ(it->second.durability, q.transient_local ? "TL" : "VOLATILE") << TopicName(topic);
    const std::string history = it->second.history;
    if (q.keep_all) {
      EXPECT_EQ(history.rfind("KEEP_ALL", 0), 0u) << TopicName(topic) << ": " << history;
    } else {
      EXPECT_EQ(history.rfind("KEEP_LAST " + std::to_string(q.depth), 0), 0u)
          << TopicName(topic) << ": " << history;
    }
  }
}

TEST(Qos, WritersAndReadersAreReliableAndConsistent) {
  for (TopicId topic : kAllTopics) {
    const auto w = WriterQos(topic);
    const auto r = ReaderQos(topic);
    EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << TopicName(topic);
    EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << TopicName(topic);
    EXPECT_EQ(w.durability().kind, r.durability().kind) << TopicName(topic);
    EXPECT_GE(w.resource_limits().max_samples,
              w.resource_limits().max_instances * w.resource_limits().max_samples_per_instance);
    EXPECT_GE(w.resource_limits().max_samples_per_instance, w.history().depth);
  }
}

TEST(Qos, KeyedTopicsAllowThousandsOfRobots) {
  for (TopicId topic : {TopicId::kRobotState, TopicId::kSamples, TopicId::kCoverageTile}) {
    EXPECT_GE(ReaderQos(topic).resource_limits().max_instances, 1000) << TopicName(topic);
    EXPECT_GE(WriterQos(topic).resource_limits().max_instances, 1000) << TopicName(topic);
  }
}
