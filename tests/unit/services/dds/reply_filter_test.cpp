// The reply filter (services/dds/reply_filter.hpp): it reads the client id of a serialized reply,
// passes its own client's replies only, and refuses expressions and parameters it does not know.
#include "services/dds/reply_filter.hpp"

#include "query.h"
#include "queryPubSubTypes.h"

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace swarmtwin::dds;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

eprosima::fastrtps::rtps::SerializedPayload_t Serialized(std::uint32_t client_id) {
  swarmtwin::msg::QueryReply reply;
  reply.request_id(0x1122334455667788ULL);
  reply.client_id(client_id);
  reply.error_msg("a reply");
  swarmtwin::msg::QueryReplyPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&reply)());
  EXPECT_TRUE(type.serialize(&reply, &payload));
  return payload;
}

// A filter from the factory, or the factory's return code.
struct Made {
  ReturnCode_t code;
  fdds::IContentFilter* filter{nullptr};
};
Made Make(const char* expression, const std::vector<const char*>& parameters) {
  fdds::LoanableSequence<const char*> seq(static_cast<fdds::LoanableCollection::size_type>(parameters.size()));
  seq.length(static_cast<fdds::LoanableCollection::size_type>(parameters.size()));
  for (std::size_t i = 0; i < parameters.size(); ++i) seq[static_cast<fdds::LoanableCollection::size_type>(i)] = parameters[i];
  Made made{ReturnCode_t::RETCODE_OK};
  made.code = ReplyFilterFactory().create_content_filter(kReplyFilterClass, "swarmtwin::msg::QueryReply", nullptr,
                                                         expression, seq, made.filter);
  return made;
}

bool Passes(const fdds::IContentFilter& filter, std::uint32_t client_id) {
  return filter.evaluate(Serialized(client_id), {}, eprosima::fastrtps::rtps::GUID_t::unknown());
}

}  // namespace

TEST(ReplyFilter, ReadsTheClientIdOfASerializedReply) {
  EXPECT_EQ(ReplyClientId(Serialized(77)), 77u);
  EXPECT_EQ(ReplyClientId(Serialized(4'000'000'000u)), 4'000'000'000u);
}

TEST(ReplyFilter, APayloadTooShortForAClientIdHasNone) {
  auto payload = Serialized(77);
  payload.length = 4 + 8 + 2;  // the encapsulation, request_id and half of client_id
  EXPECT_EQ(ReplyClientId(payload), std::nullopt);
  payload.length = 2;
  EXPECT_EQ(ReplyClientId(payload), std::nullopt);
}

TEST(ReplyFilter, PassesItsOwnClientsRepliesOnly) {
  const Made made = Make(kReplyFilterExpression, {"77"});
  ASSERT_EQ(made.code, ReturnCode_t::RETCODE_OK);
  EXPECT_TRUE(Passes(*made.filter, 77));
  EXPECT_FALSE(Passes(*made.filter, 78));
  auto garbled = Serialized(77);
  garbled.length = 6;
  EXPECT_FALSE(made.filter->evaluate(garbled, {}, eprosima::fastrtps::rtps::GUID_t::unknown()));
  EXPECT_EQ(ReplyFilterFactory().delete_content_filter(kReplyFilterClass, made.filter), ReturnCode_t::RETCODE_OK);
}

TEST(ReplyFilter, NewParametersChangeTheClientOfAFilter) {
  Made made = Make(kReplyFilterExpression, {"77"});
  ASSERT_EQ(made.code, ReturnCode_t::RETCODE_OK);
  fdds::LoanableSequence<const char*> seq(1);
  seq.length(1);
  seq[0] = "78";
  ASSERT_EQ(ReplyFilterFactory().create_content_filter(kReplyFilterClass, "swarmtwin::msg::QueryReply", nullptr,
                                                       nullptr, seq, made.filter),
            ReturnCode_t::RETCODE_OK);
  EXPECT_TRUE(Passes(*made.filter, 78));
  EXPECT_FALSE(Passes(*made.filter, 77));
  ReplyFilterFactory().delete_content_filter(kReplyFilterClass, made.filter);
}

TEST(ReplyFilter, RefusesOtherExpressionsAndParameters) {
  EXPECT_EQ(Make("client_id > %0", {"77"}).code, ReturnCode_t::RETCODE_BAD_PARAMETER);
  EXPECT_EQ(Make(kReplyFilterExpression, {}).code, ReturnCode_t::RETCODE_BAD_PARAMETER);
  EXPECT_EQ(Make(kReplyFilterExpression, {"77", "78"}).code, ReturnCode_t::RETCODE_BAD_PARAMETER);
  for (const char* bad : {"0", "-1", "77x", "", "4294967296", " 77"}) {
    EXPECT_EQ(Make(kReplyFilterExpression, {bad}).code, ReturnCode_t::RETCODE_BAD_PARAMETER) << bad;
  }
  EXPECT_EQ(ParseReplyFilterClientId("4294967295"), 4294967295u);
}
