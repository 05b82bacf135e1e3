#pragma once
/// The gateway's one mission view of a twin sharded by region (swarmtwin-twin --shard K/M): the
/// shards' statuses and tiles merged as an unsharded twin would publish them
/// (services/wire/shard_status.hpp); shards not heard yet are listed as missing in the status. A
/// shard that stops keeps its last status (its cells stay counted) and is listed as silent once
/// it has sent no status for ShardStatusBoard::kDefaultSilentAfter; an unsharded twin that stops
/// is silent the same way. Thread-safe: DDS callbacks of several threads and the gateway's poll
/// thread call it.

#include "services/wire/shard_status.hpp"

#include <mutex>
#include <optional>

namespace swarmtwin::gateway {

class ShardView {
 public:
  /// The mission's status merged with this one.
  /// @throws swarmtwin::Error (kInvalidArgument) for a shard_index not below its shard_count.
  wire::MergedStatus OnStatus(const msg::MissionStatus& status);
  /// The merged status when the set of silent shards changed since the last status handed out
  /// (by OnStatus or by this), else nullopt; called periodically, as no status arrives from a
  /// shard that stopped.
  std::optional<wire::MergedStatus> OnClock();
  /// The tile merged over the shards, or nullopt for a replayed older version.
  std::optional<msg::CoverageTile> OnTile(const msg::CoverageTile& tile);

 private:
  std::mutex mutex_;
  wire::ShardStatusBoard statuses_;
  std::vector<int> silent_;  // of the last status handed out
  wire::ShardTileBoard tiles_;
};

}  // namespace swarmtwin::gateway
