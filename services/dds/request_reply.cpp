#include "services/dds/request_reply.hpp"

#include "services/dds/reply_filter.hpp"

#include <algorithm>
#include <random>

namespace swarmtwin::dds {

std::string QueryKindName(msg::QueryKind kind) {
  switch (kind) {
    case msg::QUERY_KIND_STATUS: return "STATUS";
    case msg::QUERY_KIND_ROBOTS: return "ROBOTS";
    case msg::QUERY_KIND_SOURCES: return "SOURCES";
    case msg::QUERY_KIND_CERTAINTY_AT: return "CERTAINTY_AT";
    case msg::QUERY_KIND_REGION_COVERAGE: return "REGION_COVERAGE";
    case msg::QUERY_KIND_LEAST_COVERED: return "LEAST_COVERED";
    case msg::QUERY_KIND_MAP_EXPORT: return "MAP_EXPORT";
    case msg::QUERY_KIND_COMMAND: return "COMMAND";
    case msg::QUERY_KIND_EVENTS: return "EVENTS";
    case msg::QUERY_KIND_ALARMS: return "ALARMS";
    case msg::QUERY_KIND_ALARM_ACTION: return "ALARM_ACTION";
    case msg::QUERY_KIND_COMMANDS: return "COMMANDS";
  }
  return "kind " + std::to_string(static_cast<int>(kind));
}

namespace {
std::uint32_t RandomClientId() {
  // Client ids only need to differ between concurrent clients; not part of any mission result.
  std::random_device device;
  std::uint32_t id = 0;
  while (id == 0) id = device();
  return id;
}
// The reply reader's filter: a content-filtered topic of its own per client.
std::optional<ContentFilter> RepliesTo(std::uint32_t client_id, ReplyDelivery delivery) {
  if (delivery == ReplyDelivery::kEveryReply) return std::nullopt;
  return ContentFilter{.topic_name = std::string(TopicName(TopicId::kQueryReply)) + "/to-" + std::to_string(client_id),
                       .class_name = kReplyFilterClass,
                       .expression = kReplyFilterExpression,
                       .parameters = {std::to_string(client_id)}};
}
}  // namespace

QueryClient::QueryClient(Participant& participant, std::uint32_t client_id, ReplyDelivery delivery)
    : client_id_(client_id != 0 ? client_id : RandomClientId()),
      writer_(participant),
      reader_(participant, ReaderQos(TopicId::kQueryReply), RepliesTo(client_id_, delivery),
              [this](const msg::QueryReply& reply, const auto&) { OnReply(reply); }) {}

std::uint64_t QueryClient::ignored_replies() const {
  std::lock_guard lock(mutex_);
  return ignored_;
}

void QueryClient::OnReply(const msg::QueryReply& reply) {
  {
    std::lock_guard lock(mutex_);
    auto it = pending_.find(reply.request_id());
    if (reply.client_id() != client_id_ || it == pending_.end()) {
      ++ignored_;
      return;
    }
    // Replies come from the bus, where anyone may write: a chunk must fit the request's one
    // shard_count (set by its first reply) and its shard's one chunk_count (set by the shard's
    // first chunk), or it is ignored.
    Pending& pending = it->second;
    const std::uint32_t shards = reply.shard_count() == 0 ? 1 : reply.shard_count();
    const std::uint32_t count = reply.chunk_count();
    const auto shard = pending.shards.find(reply.shard_index());
    const bool fits = reply.shard_index() < shards && (pending.shard_count == 0 || pending.shard_count == shards) &&
                      count >= 1 && count <= kMaxReplyChunks && reply.chunk_index() < count &&
                      (shard == pending.shards.end() || shard->second.begin()->second.chunk_count() == count);
    if (!fits) {
      ++ignored_;
      return;
    }
    pending.shard_count = shards;
    pending.shards[reply.shard_index()][reply.chunk_index()] = reply;
    cv_.notify_all();  // under the lock: see dds::detail::MatchWaiter
  }
}

std::vector<msg::QueryReply> QueryClient::Request(msg::QueryRequest request, std::chrono::milliseconds timeout) {
  return std::move(Collect(std::move(request), timeout, /*all_shards=*/false).front());
}

std::vector<std::vector<msg::QueryReply>> QueryClient::RequestAllShards(msg::QueryRequest request,
                                                                        std::chrono::milliseconds timeout) {
  return Collect(std::move(request), timeout, /*all_shards=*/true);
}

std::vector<std::vector<msg::QueryReply>> QueryClient::Collect(msg::QueryRequest request,
                                                               std::chrono::milliseconds timeout, bool all_shards) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::string what = QueryKindName(request.kind()) + " query";
  auto remaining = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
        std::max(deadline - std::chrono::steady_clock::now(), std::chrono::steady_clock::duration{}));
  };
  if (!writer_.WaitForMatch(1, remaining()) || !reader_.WaitForMatch(1, remaining())) {
    throw Error(ErrorCode::kTimeout,
                "no twin answered the " + what + " within " + std::to_string(timeout.count()) +
                    " ms: no swarmtwin-twin matched on DDS domain " +
                    std::to_string(DefaultDomainId()) + " (is it running, with the same profile?)");
  }
  std::uint64_t id = 0;
  {
    std::lock_guard lock(mutex_);
    id = next_request_id_++;
    pending_[id];
  }
  request.client_id(client_id_);
  request.request_id(id);
  // However this call ends (a reply, a timeout, a write that throws), the request is forgotten.
  struct Forget {
    QueryClient* client;
    std::uint64_t id;
    ~Forget() {
      std::lock_guard forget_lock(client->mutex_);
      client->pending_.erase(id);
    }
  } forget{this, id};

  // A volatile request written right after discovery can reach the twin before the twin's reply
  // writer has matched this reader, and the reply is then lost. So a request with no reply yet is
  // written again (same request_id) after a growing interval; the twin answers a repeated request
  // from its cache, never twice. Once every shard waited for has begun to answer, the rest of the
  // chunks are on their way and the request is not written again.
  auto resend_after = std::chrono::milliseconds(100);
  std::unique_lock lock(mutex_);
  const auto shard_complete = [](const std::map<std::uint32_t, msg::QueryReply>& chunks) {
    // Indices are < chunk_count and unique (map keys): n of them are exactly 0..n-1.
    return chunks.size() == chunks.begin()->second.chunk_count();
  };
  const auto complete_now = [&] {
    const Pending& pending = pending_[id];
    if (!all_shards) return std::any_of(pending.shards.begin(), pending.shards.end(), [&](const auto& shard) {
      return shard_complete(shard.second);
    });
    return pending.shard_count > 0 && pending.shards.size() == pending.shard_count &&
           std::all_of(pending.shards.begin(), pending.shards.end(),
                       [&](const auto& shard) { return shard_complete(shard.second); });
  };
  const auto all_answering = [&] {
    const Pending& pending = pending_[id];
    return all_shards ? pending.shard_count > 0 && pending.shards.size() == pending.shard_count
                      : !pending.shards.empty();
  };
  bool complete = false;
  while (!complete && std::chrono::steady_clock::now() < deadline) {
    lock.unlock();
    writer_.Write(request);
    lock.lock();
    const auto wake = std::min(deadline, std::chrono::steady_clock::now() + resend_after);
    complete = cv_.wait_until(lock, wake, complete_now);
    if (!complete && all_answering()) complete = cv_.wait_until(lock, deadline, complete_now);
    resend_after *= 2;
  }
  Pending pending = std::move(pending_[id]);
  lock.unlock();
  if (!complete) {
    std::string missing;
    for (std::uint32_t k = 0; all_shards && k < pending.shard_count; ++k) {
      const auto shard = pending.shards.find(k);
      if (shard == pending.shards.end() || !shard_complete(shard->second)) {
        missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      }
    }
    throw Error(ErrorCode::kTimeout, "the twin did not complete its reply to the " + what + " (request " +
                                         std::to_string(id) + ") within " + std::to_string(timeout.count()) + " ms" +
                                         (missing.empty() ? "" : "; shards not complete: " + missing + " of " +
                                                                     std::to_string(pending.shard_count)));
  }
  std::vector<std::vector<msg::QueryReply>> out;
  for (auto& [shard, chunks] : pending.shards) {
    if (!shard_complete(chunks)) continue;
    auto& replies = out.emplace_back();
    for (auto& [index, reply] : chunks) replies.push_back(std::move(reply));
  }
  return out;
}

}  // namespace swarmtwin::dds
