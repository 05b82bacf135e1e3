#include "services/history/recorded.hpp"

#include "services/dds/raw_endpoint.hpp"

namespace swarmtwin::history {

namespace {
template <typename T>
DecodedMessage DecodeAs(std::span<const std::uint8_t> cdr) {
  if (auto m = dds::DecodeRaw<T>(cdr)) return std::move(*m);
  return std::monostate{};
}

struct TimeOf {
  std::optional<double> operator()(const msg::RobotState& m) const { return m.mission_time_s(); }
  std::optional<double> operator()(const msg::VibrationSampleBatch& m) const {
    if (m.samples().empty()) return std::nullopt;
    return m.samples().back().mission_time_s();
  }
  std::optional<double> operator()(const msg::SourceReport& m) const { return m.mission_time_s(); }
  std::optional<double> operator()(const msg::NicheMessage& m) const { return m.mission_time_s(); }
  template <typename Other>
  std::optional<double> operator()(const Other&) const {
    return std::nullopt;
  }
};
}  // namespace

bool Decodes(dds::TopicId topic) {
  return topic == dds::TopicId::kRobotState || topic == dds::TopicId::kSamples ||
         topic == dds::TopicId::kSourceReport || topic == dds::TopicId::kNiche || topic == dds::TopicId::kCommand;
}

DecodedMessage Decode(dds::TopicId topic, std::span<const std::uint8_t> cdr) {
  switch (topic) {
    case dds::TopicId::kRobotState: return DecodeAs<msg::RobotState>(cdr);
    case dds::TopicId::kSamples: return DecodeAs<msg::VibrationSampleBatch>(cdr);
    case dds::TopicId::kSourceReport: return DecodeAs<msg::SourceReport>(cdr);
    case dds::TopicId::kNiche: return DecodeAs<msg::NicheMessage>(cdr);
    case dds::TopicId::kCommand: return DecodeAs<msg::MissionCommand>(cdr);
    default: return std::monostate{};
  }
}

std::optional<double> MissionTimeOf(const DecodedMessage& message) { return std::visit(TimeOf{}, message); }

}  // namespace swarmtwin::history
