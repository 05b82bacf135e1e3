#include "services/dds/raw_endpoint.hpp"

#include "services/dds/endpoint.hpp"

#include <cstdio>

namespace swarmtwin::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
template <typename T>
fdds::TypeSupport Make() {
  return fdds::TypeSupport(new RawType<T>());
}
}  // namespace

fdds::TypeSupport RawTypeOf(TopicId topic) {
  switch (topic) {
    case TopicId::kRobotState: return Make<msg::RobotState>();
    case TopicId::kSamples: return Make<msg::VibrationSampleBatch>();
    case TopicId::kSourceReport: return Make<msg::SourceReport>();
    case TopicId::kNiche: return Make<msg::NicheMessage>();
    case TopicId::kConfirmedSource: return Make<msg::ConfirmedSource>();
    case TopicId::kStatus: return Make<msg::MissionStatus>();
    case TopicId::kCoverageTile: return Make<msg::CoverageTile>();
    case TopicId::kCommand: return Make<msg::MissionCommand>();
    case TopicId::kQueryRequest: return Make<msg::QueryRequest>();
    case TopicId::kQueryReply: return Make<msg::QueryReply>();
    case TopicId::kEvent: return Make<msg::MissionEvent>();
    case TopicId::kAlarms: return Make<msg::AlarmList>();
    case TopicId::kCommandProgress: return Make<msg::CommandProgress>();
  }
  ThrowInvalidArgument("RawTypeOf: unknown topic id " + std::to_string(static_cast<int>(topic)));
}

std::optional<TopicId> TopicOfName(std::string_view name) {
  for (const auto topic : kAllTopics) {
    if (TopicName(topic) == name) return topic;
  }
  return std::nullopt;
}

std::string TypeNameOf(TopicId topic) { return RawTypeOf(topic).get_type_name(); }

RawReader::RawReader(Participant& participant, TopicId topic, Callback callback)
    : participant_(participant), topic_(topic), callback_(std::move(callback)) {
  const std::string name(TopicName(topic));
  auto* description = participant.TopicFor(name, RawTypeOf(topic));
  reader_ = CheckCreated(participant.SubscriberFor(topic)->create_datareader(
                             description, ReaderQos(topic), this, fdds::StatusMask::all()),
                         "create_datareader(" + name + ", raw)");
}

RawReader::~RawReader() {
  reader_->set_listener(nullptr);
  if (participant_.SubscriberFor(topic_)->delete_datareader(reader_) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "swarmtwin: delete_datareader(raw) failed\n");
  }
}

void RawReader::on_data_available(fdds::DataReader* reader) {
  RawSample sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    try {
      callback_(RawReceived{topic_, &sample, &info});
    } catch (const std::exception& e) {  // nothing may escape into middleware threads
      if (++callback_failures_ == 1) {
        std::fprintf(stderr, "swarmtwin: raw handler for %s failed: %s\n", detail::TopicLabel(topic_).c_str(),
                     e.what());
      }
    }
  }
}

void RawReader::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) {
  matched_ = status.current_count;
}

void RawReader::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) {
  samples_lost_ = static_cast<std::uint64_t>(status.total_count);
}

RawWriter::RawWriter(Participant& participant, TopicId topic) : participant_(participant), topic_(topic) {
  const std::string name(TopicName(topic));
  auto* description = participant.TopicFor(name, RawTypeOf(topic));
  writer_ = CheckCreated(participant.publisher()->create_datawriter(description, WriterQos(topic)),
                         "create_datawriter(" + name + ", raw)");
}

RawWriter::~RawWriter() {
  if (participant_.publisher()->delete_datawriter(writer_) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "swarmtwin: delete_datawriter(raw) failed\n");
  }
}

void RawWriter::Write(const RawSample& sample) {
  if (!writer_->write(const_cast<RawSample*>(&sample))) {
    throw Error(ErrorCode::kMiddleware, "write(" + detail::TopicLabel(topic_) + ", " +
                                            std::to_string(sample.bytes.size()) +
                                            " raw bytes) failed: the writer refused the sample");
  }
}

bool RawWriter::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  const auto code = writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
      static_cast<std::int32_t>(timeout.count() / 1000),
      static_cast<std::uint32_t>((timeout.count() % 1000) * 1'000'000)));
  if (code == ReturnCode_t::RETCODE_TIMEOUT) return false;
  CheckDds(code, "wait_for_acknowledgments(" + detail::TopicLabel(topic_) + ", raw)");
  return true;
}

int RawWriter::matched() const {
  fdds::PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace swarmtwin::dds
