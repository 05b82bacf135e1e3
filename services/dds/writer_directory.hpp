#pragma once
/// The partitions of every remote writer a participant discovered, by writer GUID. Fast DDS 2.9.1
/// returns UNSUPPORTED from DataReader::get_matched_publication_data, so the partitions are learnt
/// from the participant listener's on_publisher_discovery. Fast DDS reports a remote writer there
/// (PDP::addWriterProxyData) before it pairs the writer with any local reader, so a sample's
/// writer is always known before its first sample can arrive, provided the directory is the
/// participant's listener from its creation (Participant does that).
/// Thread-safe: written from Fast DDS's discovery thread, read from any.

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/Guid.h>

#include <map>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

namespace swarmtwin::dds {

class WriterDirectory final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// The partitions of a discovered remote writer (empty: the default partition); nullopt if no
  /// such writer was discovered (a writer of this same participant). Writers that went are kept.
  std::optional<std::vector<std::string>> PartitionsOf(const eprosima::fastrtps::rtps::GUID_t& writer) const;
  std::size_t size() const;
  /// Discovered writers of a swarmtwin topic that do not offer XCDR1, the only representation
  /// swarmtwin's readers accept (idl/README.md): they never match, and Fast DDS 2.9.1 raises no
  /// incompatible-QoS status for it, so they are counted (and logged) here.
  std::size_t writers_without_xcdr1() const;

 private:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  mutable std::shared_mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::vector<std::string>> partitions_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::string> without_xcdr1_;  // -> topic
};

}  // namespace swarmtwin::dds
