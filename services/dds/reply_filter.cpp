#include "services/dds/reply_filter.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/topic/IContentFilter.hpp>

#include <charconv>
#include <cstring>
#include <exception>

namespace swarmtwin::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class ReplyFilter final : public fdds::IContentFilter {
 public:
  explicit ReplyFilter(std::uint32_t client_id) : client_id_(client_id) {}
  void set_client_id(std::uint32_t client_id) { client_id_ = client_id; }

  // Runs on the writer's (or the reader's) middleware thread; reads two fields, never throws.
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    const auto id = ReplyClientId(payload);
    return id && *id == client_id_;
  }

 private:
  std::uint32_t client_id_;
};

class ReplyFilterFactoryImpl final : public fdds::IContentFilterFactory {
 public:
  // Fast DDS calls this with expression nullptr to change the parameters of an existing filter.
  ReturnCode_t create_content_filter(const char*, const char*, const fdds::TopicDataType*, const char* expression,
                                     const ParameterSeq& parameters, fdds::IContentFilter*& filter) override {
    if (expression != nullptr && std::strcmp(expression, kReplyFilterExpression) != 0) {
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    if (expression == nullptr && filter == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    if (parameters.length() != 1 || parameters[0] == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    const auto id = ParseReplyFilterClientId(parameters[0]);
    if (!id) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    if (filter != nullptr) {
      static_cast<ReplyFilter*>(filter)->set_client_id(*id);
    } else {
      filter = new ReplyFilter(*id);
    }
    return ReturnCode_t::RETCODE_OK;
  }
  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter) override {
    delete static_cast<ReplyFilter*>(filter);
    return ReturnCode_t::RETCODE_OK;
  }
};

}  // namespace

fdds::IContentFilterFactory& ReplyFilterFactory() {
  static ReplyFilterFactoryImpl factory;
  return factory;
}

std::optional<std::uint32_t> ReplyClientId(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  if (payload.data == nullptr) return std::nullopt;
  try {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    std::uint64_t request_id = 0;
    std::uint32_t client_id = 0;
    cdr >> request_id >> client_id;
    return client_id;
  } catch (const std::exception&) {  // fastcdr's NotEnoughMemory / BadParam exceptions
    return std::nullopt;
  }
}

std::optional<std::uint32_t> ParseReplyFilterClientId(std::string_view parameter) {
  std::uint32_t id = 0;
  const auto [end, error] = std::from_chars(parameter.data(), parameter.data() + parameter.size(), id);
  if (error != std::errc() || end != parameter.data() + parameter.size() || id == 0) return std::nullopt;
  return id;
}

}  // namespace swarmtwin::dds
