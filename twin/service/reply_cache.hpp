#pragma once
/// The last answer the twin gave each query client, so that a request a client repeats (it got no
/// reply in time) is answered from the cache and never applied twice — a repeated COMMAND must not
/// pause twice. Bounded: at most `capacity` clients are remembered and the least recently used one
/// is forgotten first, so a client that keeps retrying is never the one evicted.
/// Not thread-safe: the twin's query thread is its only user.

#include <cstddef>
#include <cstdint>
#include <list>
#include <unordered_map>
#include <utility>
#include <vector>

namespace swarmtwin::twin {

template <typename Reply>
class ReplyCache {
 public:
  enum class Lookup {
    kNew,     ///< a request this client has not sent before: answer it, then Store
    kRepeat,  ///< the client's last request again: send `*replies` again
    kStale,   ///< older than the client's last request: drop it
  };

  explicit ReplyCache(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

  /// Looks up (client, request_id); on kRepeat points *replies at the cached answer (valid until the
  /// next Store). A hit makes the client the most recently used.
  Lookup Find(std::uint32_t client, std::uint64_t request_id, const std::vector<Reply>** replies) {
    const auto it = index_.find(client);
    if (it == index_.end()) return Lookup::kNew;
    lru_.splice(lru_.begin(), lru_, it->second);
    const Entry& entry = *it->second;
    if (request_id > entry.request_id) return Lookup::kNew;
    if (request_id < entry.request_id) return Lookup::kStale;
    *replies = &entry.replies;
    return Lookup::kRepeat;
  }

  /// Remembers the answer to the client's newest request, evicting the least recently used
  /// client when full.
  void Store(std::uint32_t client, std::uint64_t request_id, std::vector<Reply> replies) {
    if (const auto it = index_.find(client); it != index_.end()) {
      it->second->request_id = request_id;
      it->second->replies = std::move(replies);
      lru_.splice(lru_.begin(), lru_, it->second);
      return;
    }
    if (lru_.size() >= capacity_) {
      index_.erase(lru_.back().client);
      lru_.pop_back();
    }
    lru_.push_front(Entry{client, request_id, std::move(replies)});
    index_[client] = lru_.begin();
  }

  std::size_t size() const { return lru_.size(); }
  std::size_t capacity() const { return capacity_; }

 private:
  struct Entry {
    std::uint32_t client;
    std::uint64_t request_id;
    std::vector<Reply> replies;
  };
  std::size_t capacity_;
  std::list<Entry> lru_;  // most recently used first
  std::unordered_map<std::uint32_t, typename std::list<Entry>::iterator> index_;
};

}  // namespace swarmtwin::twin
