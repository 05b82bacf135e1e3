// QueryClient against an impostor twin on a real Fast DDS bus: replies for another client, and
// chunks that do not fit their request (chunk_count 0 or too large, an index past the count, a
// count that changes mid-reply), are ignored and counted; the one well-formed reply is returned
// whole and in order. Of a twin sharded by region, every shard's reply is collected. Replies for
// another client never reach a client's filtered reader.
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

// An impostor twin (a request reader and a reply writer) and client 77, matched both ways: the
// impostor answers once, so a reply written before its writer matched the client's reader would
// be lost (a real twin answers the client's repeated request again).
class QueryClientTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(swarmtwin::test::WaitUntil(
        [&] { return client.TwinMatched() && requests.matched() > 0 && replies.matched() > 0; }, 30s));
  }
  // The first request the impostor sees.
  msg::QueryRequest FirstRequest() {
    std::vector<msg::QueryRequest> seen;
    EXPECT_TRUE(swarmtwin::test::WaitUntil([&] {
      for (auto& r : requests.Take()) seen.push_back(r);
      return !seen.empty();
    }, 30s));
    return seen.empty() ? msg::QueryRequest{} : seen.front();
  }

  sdds::Participant twin_side;
  sdds::Reader<msg::QueryRequest> requests{twin_side};
  sdds::Writer<msg::QueryReply> replies{twin_side};
  sdds::Participant client_side;
  sdds::QueryClient client{client_side, 77};
};

TEST_F(QueryClientTest, IgnoresAndCountsChunksThatDoNotFitTheRequest) {
  // The impostor answers the first request it sees with garbage, then with one good reply of
  // three chunks, written out of order.
  std::thread impostor([&] {
    const msg::QueryRequest request = FirstRequest();
    replies.Write(Chunk(request, 78, 0, 1));  // another client: never arrives (reply_filter.hpp)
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
  EXPECT_EQ(client.ignored_replies(), 4u);
}

TEST_F(QueryClientTest, RepliesToAnotherClientReachOnlyAClientOfEveryReply) {
  // Client 79 takes every reply on the bus (the behaviour without the filter); client 77's
  // reply reaches it, and it counts it as another client's. Client 77 sees nothing of 79's.
  sdds::QueryClient every{client_side, 79, sdds::ReplyDelivery::kEveryReply};
  ASSERT_TRUE(swarmtwin::test::WaitUntil([&] { return every.TwinMatched() && replies.matched() > 1; }, 30s));
  std::thread impostor([&] {
    const msg::QueryRequest request = FirstRequest();
    replies.Write(Chunk(request, 79, 0, 1));
    replies.Write(Chunk(request, 77, 0, 1));
  });
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_STATUS);
  ASSERT_EQ(client.Request(request, 30s).size(), 1u);
  impostor.join();
  EXPECT_TRUE(swarmtwin::test::WaitUntil([&] { return every.ignored_replies() == 2; }, 10s))
      << every.ignored_replies();
  EXPECT_EQ(client.ignored_replies(), 0u);
}

msg::QueryReply ShardChunk(const msg::QueryRequest& request, std::uint16_t shard, std::uint16_t shards,
                           std::uint32_t index, std::uint32_t count) {
  msg::QueryReply reply = Chunk(request, 77, index, count);
  reply.shard_index(shard);
  reply.shard_count(shards);
  return reply;
}

TEST_F(QueryClientTest, CollectsTheReplyOfEveryShardOfAShardedTwin) {
  // Two shards answer one request, shard 1 in two chunks; chunks that claim another shard count
  // or a shard past the count are ignored.
  std::thread shards([&] {
    const msg::QueryRequest request = FirstRequest();
    replies.Write(ShardChunk(request, 1, 2, 0, 2));
    replies.Write(ShardChunk(request, 0, 3, 0, 1));  // another shard count
    replies.Write(ShardChunk(request, 2, 2, 0, 1));  // no shard 2 of 2
    replies.Write(ShardChunk(request, 0, 2, 0, 1));
    std::this_thread::sleep_for(200ms);              // the client waits for shard 1's last chunk
    replies.Write(ShardChunk(request, 1, 2, 1, 2));
  });
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_STATUS);
  const auto reply = client.RequestAllShards(request, 30s);
  shards.join();
  ASSERT_EQ(reply.size(), 2u);
  ASSERT_EQ(reply[0].size(), 1u);
  EXPECT_EQ(reply[0][0].shard_index(), 0);
  ASSERT_EQ(reply[1].size(), 2u);
  EXPECT_EQ(reply[1][1].chunk_index(), 1u);
  EXPECT_EQ(client.ignored_replies(), 2u);
}

}  // namespace
