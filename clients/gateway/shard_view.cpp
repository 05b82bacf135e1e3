#include "clients/gateway/shard_view.hpp"

namespace swarmtwin::gateway {

wire::MergedStatus ShardView::OnStatus(const msg::MissionStatus& status) {
  std::lock_guard lock(mutex_);
  return statuses_.Update(status);
}

std::optional<msg::CoverageTile> ShardView::OnTile(const msg::CoverageTile& tile) {
  std::lock_guard lock(mutex_);
  return tiles_.Update(tile);
}

}  // namespace swarmtwin::gateway
