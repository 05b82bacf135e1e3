#include "services/dds/participant.hpp"

#include "services/common/error.hpp"
#include "services/dds/check.hpp"
#include "services/dds/discovery.hpp"
#include "services/dds/loss_injection.hpp"
#include "services/dds/partitions.hpp"
#include "services/dds/reply_filter.hpp"
#include "services/dds/security.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <algorithm>
#include <memory>

#include <cstdlib>
#include <filesystem>
#include <string>

#ifndef SWARMTWIN_CONFIG_DIR
#error "SWARMTWIN_CONFIG_DIR must name the config/ folder"
#endif

namespace swarmtwin::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string DefaultProfileFile() {
  if (const char* env = std::getenv("SWARMTWIN_DDS_PROFILE"); env != nullptr && *env != '\0') {
    return env;
  }
  // SWARMTWIN_DISCOVERY=ds (services/dds/discovery.hpp): the Discovery Server's client profile.
  if (DiscoveryProfileName()) return std::string(SWARMTWIN_CONFIG_DIR) + "/dds/fastdds-discovery-server.xml";
  return std::string(SWARMTWIN_CONFIG_DIR) + "/dds/fastdds-loopback.xml";
}

namespace {
void DropSharedMemory(fdds::DomainParticipantQos& qos) {
  auto& transports = qos.transport().user_transports;
  std::erase_if(transports, [](const auto& descriptor) {
    return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(descriptor) != nullptr;
  });
  if (qos.transport().use_builtin_transports) {  // the built-ins are UDPv4 and shared memory
    qos.transport().use_builtin_transports = false;
    transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
}

bool HasSharedMemory(const fdds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return true;
  return std::any_of(qos.transport().user_transports.begin(), qos.transport().user_transports.end(), [](const auto& d) {
    return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(d) != nullptr;
  });
}

// The slots unicast discovery probes: the UDP transport's maxInitialPeersRange (4 for the built-in).
int ProbedSlots(const fdds::DomainParticipantQos& qos) {
  std::uint32_t slots = 4;
  for (const auto& d : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(d)) slots = d->maxInitialPeersRange;
  }
  return static_cast<int>(slots);
}

// A participant with shared memory takes a slot no crashed process held within its lease
// (services/dds/participant_slot.hpp); without shared memory, or when none is free, Fast DDS
// chooses as before.
std::optional<SlotLease> LeaseSlot(int domain_id, fdds::DomainParticipantQos& qos) {
  if (!HasSharedMemory(qos) || qos.wire_protocol().participant_id >= 0) return std::nullopt;
  const auto& port = qos.wire_protocol().port;
  const SlotPorts ports{.port_base = static_cast<int>(port.portBase),
                        .domain_gain = static_cast<int>(port.domainIDGain),
                        .participant_gain = static_cast<int>(port.participantIDGain),
                        .metatraffic_unicast_offset = static_cast<int>(port.offsetd1),
                        .user_unicast_offset = static_cast<int>(port.offsetd3)};
  // The peers' lease on the dead participant, and a margin for their lease checks.
  const auto lease = std::chrono::seconds(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds) +
                     std::chrono::seconds(5);
  auto slot = SlotLease::Acquire(domain_id, ProbedSlots(qos), lease, ports);
  if (slot) qos.wire_protocol().participant_id = slot->slot();
  return slot;
}

std::string SecureProfileFile() {
  if (const char* env = std::getenv("SWARMTWIN_DDS_PROFILE"); env != nullptr && *env != '\0') {
    return env;
  }
  return std::string(SWARMTWIN_CONFIG_DIR) + "/dds/fastdds-secure.xml";
}
}  // namespace

int DefaultDomainId() {
  const char* env = std::getenv("SWARMTWIN_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long value = std::strtol(env, &end, 10);
  if (*end != '\0' || value < 0 || value > 232) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string("SWARMTWIN_DOMAIN_ID: expected an integer in [0, 232], got \"") + env +
                    "\"");
  }
  return static_cast<int>(value);
}

Participant::Participant(const ParticipantOptions& options) {
  const auto security_dir = SecurityDir(options.security_dir);
  secure_ = security_dir.has_value();
  const std::string identity = secure_ ? SecurityIdentity(options.identity) : options.identity;
  identity_partition_ = IdentityPartition(identity);
  std::optional<SecurityFiles> security_files;
  if (secure_) {
    security_files = SecurityFiles::InPki(*security_dir, identity);
    VerifySecurityFiles(*security_files);
  }
  const std::string file = !options.profile_file.empty() ? options.profile_file
                           : secure_                     ? SecureProfileFile()
                                                         : DefaultProfileFile();
  if (!std::filesystem::exists(file)) {
    throw Error(ErrorCode::kNotFound, "DDS profile file " + file + " does not exist");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Loading the same file twice is harmless for Fast DDS; a broken file is reported here.
  CheckDds(factory->load_XML_profiles_file(file), "load_XML_profiles_file(" + file + ")");
  domain_id_ = options.domain_id >= 0 ? options.domain_id : DefaultDomainId();

  fdds::DomainParticipantQos qos;
  // The secure profile has names of its own, so that secure and plain participants can live in
  // one process (Fast DDS refuses a second profile or transport of the same name).
  const std::string requested = ResolveParticipantProfile(options.profile_name, secure_);
  const std::string profile = secure_ && file == std::string(SWARMTWIN_CONFIG_DIR) + "/dds/fastdds-secure.xml" &&
                                          requested == "swarmtwin_participant"
                                  ? "swarmtwin_secure_participant"
                                  : requested;
  CheckDds(factory->get_participant_qos_from_profile(profile, qos),
           "get_participant_qos_from_profile(" + profile + " in " + file + ")");
  qos.name(options.name.empty() ? "swarmtwin" : options.name);
  if (security_files) ApplySecurity(*security_files, qos);
  if (!options.shared_memory) DropSharedMemory(qos);
  if (const auto loss = LossFromEnvironment()) ApplyLossInjection(*loss, domain_id_, qos);
  slot_ = LeaseSlot(domain_id_, qos);
  participant_ = factory->create_participant(domain_id_, qos, &writers_, fdds::StatusMask::none());
  if (participant_ == nullptr && slot_) {
    // The slot's ports were taken between the check and the bind: let Fast DDS choose.
    slot_.reset();
    qos.wire_protocol().participant_id = -1;
    participant_ = factory->create_participant(domain_id_, qos, &writers_, fdds::StatusMask::none());
  }
  participant_ = CheckCreated(participant_, "create_participant(domain " + std::to_string(domain_id_) + ")");
  // A query client's reply reader filters on its client id (services/dds/reply_filter.hpp).
  CheckDds(participant_->register_content_filter_factory(kReplyFilterClass, &ReplyFilterFactory()),
           std::string("register_content_filter_factory(") + kReplyFilterClass + ")");
  publisher_ = CheckCreated(participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT),
                            "create_publisher");
  subscriber_ = CheckCreated(participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT),
                             "create_subscriber");
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // Destructors must not throw; a failure here can only be logged.
  if (participant_->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "swarmtwin: delete_contained_entities failed\n");
  }
  if (fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_) !=
      ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "swarmtwin: delete_participant failed\n");
  }
}

namespace {
bool IsRobotTopic(TopicId topic) {
  return topic == TopicId::kRobotState || topic == TopicId::kSamples ||
         topic == TopicId::kSourceReport || topic == TopicId::kNiche;
}
}  // namespace

fdds::Publisher* Participant::PublisherFor(TopicId topic) {
  const bool bound = (IsRobotTopic(topic) && RobotOfPartition(identity_partition_)) ||
                     (topic == TopicId::kQueryRequest && !identity_partition_.empty() &&
                      !RobotOfPartition(identity_partition_));
  if (!bound) return publisher_;
  std::lock_guard lock(mutex_);
  if (identity_publisher_ == nullptr) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    qos.partition().push_back(identity_partition_.c_str());
    identity_publisher_ = CheckCreated(participant_->create_publisher(qos),
                                       "create_publisher(partition " + identity_partition_ + ")");
  }
  return identity_publisher_;
}

fdds::Subscriber* Participant::SubscriberFor(TopicId topic) {
  fdds::Subscriber** subscriber = nullptr;
  std::vector<std::string> partitions;
  if (IsRobotTopic(topic)) {
    subscriber = &robot_subscriber_;
    partitions = {std::string(kRobotPartitionPattern)};
  } else if (topic == TopicId::kQueryRequest) {
    subscriber = &request_subscriber_;
    partitions = {std::string(kOperatorPartition), std::string(kMonitorPartition)};
  } else {
    return subscriber_;
  }
  // Without security, writers in no partition are read too (robots of any vendor, as before).
  if (!secure_) partitions.emplace_back();
  std::lock_guard lock(mutex_);
  if (*subscriber == nullptr) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    std::string names;
    for (const auto& p : partitions) {
      qos.partition().push_back(p.c_str());
      names += (names.empty() ? "" : ", ") + (p.empty() ? std::string("\"\"") : p);
    }
    *subscriber = CheckCreated(participant_->create_subscriber(qos),
                               "create_subscriber(partitions " + names + ")");
  }
  return *subscriber;
}

fdds::Topic* Participant::TopicFor(const std::string& name, const fdds::TypeSupport& type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  CheckDds(type.register_type(participant_), "register_type(" + type.get_type_name() + ")");
  fdds::Topic* topic = CheckCreated(
      participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT),
      "create_topic(" + name + ")");
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace swarmtwin::dds
