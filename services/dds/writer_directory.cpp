#include "services/dds/writer_directory.hpp"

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

void WriterDirectory::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                             WriterDiscoveryInfo&& info) {
  const auto& guid = info.info.guid();
  std::unique_lock lock(mutex_);
  switch (info.status) {
    case WriterDiscoveryInfo::DISCOVERED_WRITER:
    case WriterDiscoveryInfo::CHANGED_QOS_WRITER:
      partitions_[guid] = info.info.m_qos.m_partition.getNames();
      break;
    case WriterDiscoveryInfo::REMOVED_WRITER:
      // Kept: samples of a writer that went may still wait in a reader's history. A mission has
      // a few dozen writers, so the directory stays small.
      break;
  }
}

}  // namespace swarmtwin::dds
