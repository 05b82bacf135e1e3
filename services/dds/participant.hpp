#pragma once
/// A DDS domain participant created from swarmtwin's XML profile, with one publisher, one subscriber
/// and one topic object per topic name. Deleting it deletes every entity it contains.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <string>

namespace swarmtwin::dds {

struct ParticipantOptions {
  /// Fast DDS XML profile file. Empty: $SWARMTWIN_DDS_PROFILE, else the installed default
  /// config/dds/fastdds-loopback.xml (loopback and shared memory only).
  std::string profile_file;
  /// Participant profile inside the file.
  std::string profile_name{"swarmtwin_participant"};
  /// DDS domain. Negative: $SWARMTWIN_DOMAIN_ID, else 0.
  int domain_id{-1};
  /// Shown by DDS tools; defaults to "swarmtwin".
  std::string name;
};

/// The profile file that ParticipantOptions{} resolves to.
std::string DefaultProfileFile();
/// The domain id that ParticipantOptions{} resolves to.
/// @throws swarmtwin::Error (kInvalidArgument) if $SWARMTWIN_DOMAIN_ID is not an integer in [0, 232].
int DefaultDomainId();

/// Thread-safe: topics may be created from several threads.
class Participant {
 public:
  /// @throws swarmtwin::Error (kNotFound) if the profile file cannot be loaded, (kMiddleware) if a
  /// participant cannot be created from it.
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }

  /// The topic of that name, created on first use with the type registered.
  eprosima::fastdds::dds::Topic* TopicFor(const std::string& name,
                                          const eprosima::fastdds::dds::TypeSupport& type);

 private:
  int domain_id_{0};
  eprosima::fastdds::dds::DomainParticipant* participant_{nullptr};
  eprosima::fastdds::dds::Publisher* publisher_{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber_{nullptr};
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace swarmtwin::dds
