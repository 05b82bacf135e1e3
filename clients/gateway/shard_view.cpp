#include "clients/gateway/shard_view.hpp"

namespace swarmtwin::gateway {

wire::MergedStatus ShardView::OnStatus(const msg::MissionStatus& status) {
  std::lock_guard lock(mutex_);
  wire::MergedStatus merged = statuses_.Update(status);
  silent_ = merged.silent_shards;
  return merged;
}

std::optional<wire::MergedStatus> ShardView::OnClock() {
  std::lock_guard lock(mutex_);
  std::optional<wire::MergedStatus> merged = statuses_.Current();
  if (!merged || merged->silent_shards == silent_) return std::nullopt;
  silent_ = merged->silent_shards;
  return merged;
}

std::optional<wire::MergedStatus> ShardView::OnAlive(const msg::MissionStatus& status, bool alive) {
  std::lock_guard lock(mutex_);
  if (!statuses_.SetAlive(status, alive)) return std::nullopt;
  std::optional<wire::MergedStatus> merged = statuses_.Current();
  if (merged) silent_ = merged->silent_shards;
  return merged;
}

std::optional<wire::MergedStatus> ShardView::Current() {
  std::lock_guard lock(mutex_);
  return statuses_.Current();
}

std::optional<msg::CoverageTile> ShardView::OnTile(const msg::CoverageTile& tile) {
  std::lock_guard lock(mutex_);
  return tiles_.Update(tile);
}

}  // namespace swarmtwin::gateway
