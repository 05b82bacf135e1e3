#include "services/history/recorded.hpp"

#include "services/dds/raw_endpoint.hpp"

namespace swarmtwin::history {

std::optional<double> MissionTimeOf(dds::TopicId topic, std::span<const std::uint8_t> cdr) {
  switch (topic) {
    case dds::TopicId::kRobotState:
      if (const auto m = dds::DecodeRaw<msg::RobotState>(cdr)) return m->mission_time_s();
      return std::nullopt;
    case dds::TopicId::kSamples:
      if (const auto m = dds::DecodeRaw<msg::VibrationSampleBatch>(cdr); m && !m->samples().empty()) {
        return m->samples().back().mission_time_s();
      }
      return std::nullopt;
    case dds::TopicId::kSourceReport:
      if (const auto m = dds::DecodeRaw<msg::SourceReport>(cdr)) return m->mission_time_s();
      return std::nullopt;
    case dds::TopicId::kNiche:
      if (const auto m = dds::DecodeRaw<msg::NicheMessage>(cdr)) return m->mission_time_s();
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

bool IsRobotSide(dds::TopicId topic) {
  return topic == dds::TopicId::kRobotState || topic == dds::TopicId::kSamples ||
         topic == dds::TopicId::kSourceReport || topic == dds::TopicId::kNiche;
}

}  // namespace swarmtwin::history
