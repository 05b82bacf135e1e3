#include "services/dds/participant.hpp"

#include "services/common/error.hpp"
#include "services/dds/check.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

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
  return std::string(SWARMTWIN_CONFIG_DIR) + "/dds/fastdds-loopback.xml";
}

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
  const std::string file = options.profile_file.empty() ? DefaultProfileFile() : options.profile_file;
  if (!std::filesystem::exists(file)) {
    throw Error(ErrorCode::kNotFound, "DDS profile file " + file + " does not exist");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Loading the same file twice is harmless for Fast DDS; a broken file is reported here.
  CheckDds(factory->load_XML_profiles_file(file), "load_XML_profiles_file(" + file + ")");
  domain_id_ = options.domain_id >= 0 ? options.domain_id : DefaultDomainId();

  fdds::DomainParticipantQos qos;
  CheckDds(factory->get_participant_qos_from_profile(options.profile_name, qos),
           "get_participant_qos_from_profile(" + options.profile_name + " in " + file + ")");
  qos.name(options.name.empty() ? "swarmtwin" : options.name);
  participant_ = CheckCreated(factory->create_participant(domain_id_, qos),
                              "create_participant(domain " + std::to_string(domain_id_) + ")");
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
