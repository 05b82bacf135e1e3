#pragma once
/// A DDS domain participant created from swarmtwin's XML profile, with one publisher, one subscriber
/// and one topic object per topic name. Deleting it deletes every entity it contains.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "services/dds/participant_slot.hpp"
#include "services/dds/qos.hpp"
#include "services/dds/writer_directory.hpp"

#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace swarmtwin::dds {

struct ParticipantOptions {
  /// Fast DDS XML profile file. Empty: $SWARMTWIN_DDS_PROFILE, else the installed default
  /// config/dds/fastdds-loopback.xml (loopback and shared memory only; with $SWARMTWIN_DISCOVERY
  /// set, config/dds/fastdds-discovery-server.xml), or with security
  /// config/dds/fastdds-secure.xml (the same transports; its profile is swarmtwin_secure_participant,
  /// used when profile_name is left at its default).
  std::string profile_file;
  /// Participant profile inside the file. Left at this default, $SWARMTWIN_DISCOVERY may name
  /// another (services/dds/discovery.hpp: "ds" is the Discovery Server's client).
  std::string profile_name{"swarmtwin_participant"};
  /// DDS domain. Negative: $SWARMTWIN_DOMAIN_ID, else 0.
  int domain_id{-1};
  /// Shown by DDS tools; defaults to "swarmtwin".
  std::string name;
  /// DDS Security: the mission PKI directory (services/dds/security.hpp). Empty:
  /// $SWARMTWIN_SECURITY_DIR; if that is unset too, security is off.
  std::string security_dir;
  /// The participant's identity in the PKI (twin, robot-N, operator-K, monitor-K). Empty:
  /// $SWARMTWIN_SECURITY_IDENTITY when security is on, else none. It also names the partition
  /// the identity-bound topics are written in (services/dds/partitions.hpp), with or without
  /// security.
  std::string identity;
  /// false: the profile's shared-memory transport is dropped, and data to and from this
  /// participant goes over its UDP transport (a profile of the built-in transports gets plain
  /// UDPv4). For a process that must come back after a SIGKILL: Fast DDS 2.9's shared-memory
  /// peers can go on writing into the dead process's port, and its successor, which takes the
  /// same participant slot, then receives nothing (RELIABILITY.md, "What was found", 8).
  bool shared_memory{true};
};

/// The profile file that ParticipantOptions{} resolves to.
std::string DefaultProfileFile();
/// The domain id that ParticipantOptions{} resolves to.
/// @throws swarmtwin::Error (kInvalidArgument) if $SWARMTWIN_DOMAIN_ID is not an integer in [0, 232].
int DefaultDomainId();

/// Thread-safe: topics may be created from several threads.
/// Fault tests: with $SWARMTWIN_DDS_TEST_LOSS set, the profile's transports are replaced by Fast
/// DDS's loss-injecting UDPv4 test transport on 127.0.0.1, shared memory off
/// (services/dds/loss_injection.hpp). Unset (the default), nothing changes.
class Participant {
 public:
  /// @throws swarmtwin::Error (kNotFound) if the profile file cannot be loaded, (kMiddleware) if a
  /// participant cannot be created from it; with security, (kNotFound, kInvalidArgument) naming
  /// the security file that is missing or not valid (VerifySecurityFiles).
  explicit Participant(const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  /// True when DDS Security is on for this participant.
  bool secure() const { return secure_; }
  /// The partition identity-bound topics are written in ("robot/3", "operator"); "" for none.
  const std::string& identity_partition() const { return identity_partition_; }
  /// The partitions of every remote writer discovered so far.
  const WriterDirectory& writers() const { return writers_; }
  /// The publisher (subscriber) for a topic's writers (readers): in the partitions of
  /// services/dds/partitions.hpp for the identity-bound topics, else the default one.
  eprosima::fastdds::dds::Publisher* PublisherFor(TopicId topic);
  eprosima::fastdds::dds::Subscriber* SubscriberFor(TopicId topic);

  /// The topic of that name, created on first use with the type registered.
  eprosima::fastdds::dds::Topic* TopicFor(const std::string& name,
                                          const eprosima::fastdds::dds::TypeSupport& type);

 private:
  int domain_id_{0};
  bool secure_{false};
  std::string identity_partition_;
  std::optional<SlotLease> slot_;  // with shared memory: the slot it holds; outlives the participant
  WriterDirectory writers_;  // the participant's listener: outlives it
  eprosima::fastdds::dds::DomainParticipant* participant_{nullptr};
  eprosima::fastdds::dds::Publisher* publisher_{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber_{nullptr};
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  eprosima::fastdds::dds::Publisher* identity_publisher_{nullptr};   // created on first use
  eprosima::fastdds::dds::Subscriber* robot_subscriber_{nullptr};    // created on first use
  eprosima::fastdds::dds::Subscriber* request_subscriber_{nullptr};  // created on first use
};

}  // namespace swarmtwin::dds
