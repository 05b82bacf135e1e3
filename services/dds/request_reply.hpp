#pragma once
/// The client side of swarmtwin's request/reply (idl/README.md): correlation by client_id and
/// request_id, chunked replies reassembled, replies for other clients ignored, bounded waits.

#include "services/dds/endpoint.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <vector>

namespace swarmtwin::dds {

std::string QueryKindName(msg::QueryKind kind);

/// Which replies reach a QueryClient's reader.
enum class ReplyDelivery {
  kToAsker,    ///< its own only: the reply reader filters on its client id (reply_filter.hpp)
  kEveryReply  ///< every reply on the bus, as before the filter (the baseline of benchmarks)
};

/// Thread-safe: several threads may issue requests through one client.
class QueryClient {
 public:
  /// client_id 0 picks a random non-zero id.
  /// @throws swarmtwin::Error (kMiddleware) if the reply reader cannot be created (e.g. another
  /// client of the same client_id on this participant).
  explicit QueryClient(Participant& participant, std::uint32_t client_id = 0,
                       ReplyDelivery delivery = ReplyDelivery::kToAsker);

  /// Sends request (its client_id and request_id are filled in) and returns every chunk of the
  /// reply in chunk_index order. An error reply is returned as it is (check error_code).
  /// @throws swarmtwin::Error (kTimeout) naming the query if no twin matched or the reply did not
  /// complete within timeout. Of a twin sharded by region (every shard answers), the first
  /// shard's reply to complete.
  std::vector<msg::QueryReply> Request(msg::QueryRequest request, std::chrono::milliseconds timeout);
  /// Every shard's reply (shard_count of them, by the replies), in shard_index order, each
  /// complete; one for a twin that is not sharded.
  /// @throws swarmtwin::Error (kTimeout) as Request, naming the shards whose reply did not
  /// complete.
  std::vector<std::vector<msg::QueryReply>> RequestAllShards(msg::QueryRequest request,
                                                             std::chrono::milliseconds timeout);

  std::uint32_t client_id() const { return client_id_; }
  /// True while a twin's request reader and reply writer are both matched.
  bool TwinMatched() const { return writer_.matched() > 0 && reader_.matched() > 0; }
  /// Replies ignored: for another client (none reach it with kToAsker from a Fast DDS twin) or no
  /// request in flight, or a chunk that does not fit
  /// its request (chunk_count 0 or over kMaxReplyChunks, an index >= chunk_count, a chunk_count
  /// other than its shard's first chunk's, a shard_index >= shard_count, a shard_count other
  /// than the request's first reply's).
  std::uint64_t ignored_replies() const;

  /// The most chunks a reply may have (a map export of 60000 bytes per chunk: 3.9 GB).
  static constexpr std::uint32_t kMaxReplyChunks = 1u << 16;

 private:
  void OnReply(const msg::QueryReply& reply);
  std::vector<std::vector<msg::QueryReply>> Collect(msg::QueryRequest request, std::chrono::milliseconds timeout,
                                                    bool all_shards);

  // The replies to one request in flight: shard_index -> chunk_index -> reply.
  struct Pending {
    std::uint32_t shard_count{0};  // 0 until the first reply
    std::map<std::uint32_t, std::map<std::uint32_t, msg::QueryReply>> shards;
  };

  std::uint32_t client_id_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t next_request_id_{1};
  std::uint64_t ignored_{0};
  std::map<std::uint64_t, Pending> pending_;  // by request_id
  Writer<msg::QueryRequest> writer_;
  Reader<msg::QueryReply> reader_;
};

}  // namespace swarmtwin::dds
