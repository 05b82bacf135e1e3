#include "twin/service/reply_cache.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarmtwin::twin {
namespace {

using Cache = ReplyCache<std::string>;

Cache::Lookup Find(Cache& cache, std::uint32_t client, std::uint64_t request, std::string* got = nullptr) {
  const std::vector<std::string>* replies = nullptr;
  const Cache::Lookup lookup = cache.Find(client, request, &replies);
  if (got != nullptr && replies != nullptr) *got = replies->front();
  return lookup;
}

TEST(ReplyCacheTest, ARepeatedRequestIsAnsweredFromTheCache) {
  Cache cache(4);
  EXPECT_EQ(Find(cache, 7, 1), Cache::Lookup::kNew);
  cache.Store(7, 1, {"paused"});
  std::string got;
  EXPECT_EQ(Find(cache, 7, 1, &got), Cache::Lookup::kRepeat);
  EXPECT_EQ(got, "paused");
  EXPECT_EQ(Find(cache, 7, 0), Cache::Lookup::kStale);
  EXPECT_EQ(Find(cache, 7, 2), Cache::Lookup::kNew);
}

TEST(ReplyCacheTest, SixtyFiveClientsEvictOnlyTheLeastRecentlyUsed) {
  Cache cache(64);
  for (std::uint32_t client = 1; client <= 64; ++client) cache.Store(client, 10, {"c" + std::to_string(client)});
  // Client 2 retries: it becomes the most recently used.
  EXPECT_EQ(Find(cache, 2, 10), Cache::Lookup::kRepeat);
  cache.Store(65, 10, {"c65"});
  EXPECT_EQ(cache.size(), 64u);
  // Client 1 was the least recently used: a retry of its command is now new (and would be
  // refused by the model's phase rules, not applied from a wiped cache by everyone).
  EXPECT_EQ(Find(cache, 1, 10), Cache::Lookup::kNew);
  for (std::uint32_t client = 2; client <= 65; ++client) {
    std::string got;
    ASSERT_EQ(Find(cache, client, 10, &got), Cache::Lookup::kRepeat) << "client " << client;
    EXPECT_EQ(got, "c" + std::to_string(client));
  }
}

TEST(ReplyCacheTest, StoringANewerRequestReplacesTheClientsAnswer) {
  Cache cache(2);
  cache.Store(1, 1, {"a"});
  cache.Store(1, 2, {"b"});
  EXPECT_EQ(cache.size(), 1u);
  std::string got;
  EXPECT_EQ(Find(cache, 1, 2, &got), Cache::Lookup::kRepeat);
  EXPECT_EQ(got, "b");
  EXPECT_EQ(Find(cache, 1, 1), Cache::Lookup::kStale);
}

}  // namespace
}  // namespace swarmtwin::twin
