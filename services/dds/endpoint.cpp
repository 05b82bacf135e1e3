#include "services/dds/endpoint.hpp"

namespace swarmtwin::dds::detail {

std::string TopicLabel(TopicId topic) { return std::string(TopicName(topic)); }

}  // namespace swarmtwin::dds::detail
