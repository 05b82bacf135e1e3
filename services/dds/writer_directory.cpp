#include "services/dds/writer_directory.hpp"

#include <algorithm>
#include <cstdio>
#include <mutex>

namespace swarmtwin::dds {

using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

std::optional<std::vector<std::string>> WriterDirectory::PartitionsOf(
    const eprosima::fastrtps::rtps::GUID_t& writer) const {
  std::shared_lock lock(mutex_);
  const auto it = partitions_.find(writer);
  if (it == partitions_.end()) return std::nullopt;
  return it->second;
}

std::size_t WriterDirectory::size() const {
  std::shared_lock lock(mutex_);
  return partitions_.size();
}

std::size_t WriterDirectory::writers_without_xcdr1() const {
  std::shared_lock lock(mutex_);
  return without_xcdr1_.size();
}

namespace {
// An empty list means the default, XCDR1.
bool OffersXcdr1(const std::vector<eprosima::fastdds::dds::DataRepresentationId_t>& offered) {
  return offered.empty() ||
         std::find(offered.begin(), offered.end(), eprosima::fastdds::dds::XCDR_DATA_REPRESENTATION) !=
             offered.end();
}
}  // namespace

void WriterDirectory::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                             WriterDiscoveryInfo&& info) {
  const auto& guid = info.info.guid();
  std::unique_lock lock(mutex_);
  switch (info.status) {
    case WriterDiscoveryInfo::DISCOVERED_WRITER:
    case WriterDiscoveryInfo::CHANGED_QOS_WRITER: {
      partitions_[guid] = info.info.m_qos.m_partition.getNames();
      const std::string topic = info.info.topicName().to_string();
      if (topic.rfind("swarmtwin/", 0) == 0 && !OffersXcdr1(info.info.m_qos.representation.m_value) &&
          without_xcdr1_.emplace(guid, topic).second) {
        std::fprintf(stderr,
                     "swarmtwin: a writer of %s offers no XCDR1 data representation and can never "
                     "match; expected XCDR1 (idl/README.md, Interoperability)\n",
                     topic.c_str());
      }
      break;
    }
    case WriterDiscoveryInfo::REMOVED_WRITER:
      // Kept: samples of a writer that went may still wait in a reader's history. A mission has
      // a few dozen writers, so the directory stays small.
      break;
  }
}

}  // namespace swarmtwin::dds
