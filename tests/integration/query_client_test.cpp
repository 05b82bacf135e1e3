// QueryClient against an impostor twin on a real Fast DDS bus: replies for another client, and
// chunks that do not fit their request (chunk_count 0 or too large, an index past the count, a
// count that changes mid-reply), are ignored and counted; the one well-formed reply is returned
// whole and in order.
#include "services/dds/request_reply.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
using namespace std::chrono_literals;

namespace {

msg::QueryReply Chunk(const msg::QueryRequest& request, std::uint32_t client_id, std::uint32_t index,
                      std::uint32_t count) {
  msg::QueryReply reply;
  reply.client_id(client_id);
  reply.request_id(request.request_id());
  reply.kind(request.kind());
  reply.chunk_index(index);
  reply.chunk_count(count);
  return reply;
}

TEST(QueryClientTest, IgnoresAndCountsChunksThatDoNotFitTheRequest) {
  sdds::Participant twin_side;
  sdds::Reader<msg::QueryRequest> requests(twin_side);
  sdds::Writer<msg::QueryReply> replies(twin_side);
  sdds::Participant client_side;
  sdds::QueryClient client(client_side, 77);
  ASSERT_TRUE(swarmtwin::test::WaitUntil([&] { return client.TwinMatched(); }, 30s));

  // The impostor answers the first request it sees with garbage, then with one good reply of
  // three chunks, written out of order.
  std::thread impostor([&] {
    std::vector<msg::QueryRequest> seen;
    ASSERT_TRUE(swarmtwin::test::WaitUntil([&] {
      for (auto& r : requests.Take()) seen.push_back(r);
      return !seen.empty();
    }, 30s));
    const msg::QueryRequest& request = seen.front();
    replies.Write(Chunk(request, 78, 0, 1));                                   // another client
    replies.Write(Chunk(request, 77, 0, 0));                                   // no chunks
    replies.Write(Chunk(request, 77, 0, sdds::QueryClient::kMaxReplyChunks + 1));  // too many
    replies.Write(Chunk(request, 77, 5, 3));                                   // index past count
    replies.Write(Chunk(request, 77, 2, 3));                                   // good
    replies.Write(Chunk(request, 77, 1, 4));                                   // count changed
    replies.Write(Chunk(request, 77, 0, 3));                                   // good
    replies.Write(Chunk(request, 77, 1, 3));                                   // good: complete
  });
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_STATUS);
  const std::vector<msg::QueryReply> reply = client.Request(request, 30s);
  impostor.join();
  ASSERT_EQ(reply.size(), 3u);
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(reply[i].chunk_index(), i);
    EXPECT_EQ(reply[i].chunk_count(), 3u);
    EXPECT_EQ(reply[i].client_id(), 77u);
  }
  EXPECT_EQ(client.ignored_replies(), 5u);
}

}  // namespace
