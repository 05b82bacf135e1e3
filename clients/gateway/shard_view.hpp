#pragma once
/// The gateway's one mission view of a twin sharded by region (swarmtwin-twin --shard K/M): the
/// shards' statuses and tiles merged as an unsharded twin would publish them
/// (services/wire/shard_status.hpp); shards not heard yet are listed as missing in the status. A
/// shard that stops keeps its last status here: liveliness is not followed. A twin that is not
/// sharded passes through unchanged. Thread-safe: DDS callbacks of several
/// threads call it.

#include "services/wire/shard_status.hpp"

#include <mutex>
#include <optional>

namespace swarmtwin::gateway {

class ShardView {
 public:
  /// The mission's status merged with this one.
  /// @throws swarmtwin::Error (kInvalidArgument) for a shard_index not below its shard_count.
  wire::MergedStatus OnStatus(const msg::MissionStatus& status);
  /// The tile merged over the shards, or nullopt for a replayed older version.
  std::optional<msg::CoverageTile> OnTile(const msg::CoverageTile& tile);

 private:
  std::mutex mutex_;
  wire::ShardStatusBoard statuses_;
  wire::ShardTileBoard tiles_;
};

}  // namespace swarmtwin::gateway
