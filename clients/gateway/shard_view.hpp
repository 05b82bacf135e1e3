#pragma once
/// The gateway's one mission view of a twin sharded by region (swarmtwin-twin --shard K/M): the
/// shards' statuses and tiles merged as an unsharded twin would publish them
/// (services/wire/shard_status.hpp). Shards not heard yet, and shards whose status writer is not
/// alive (their process or host stopped: DDS liveliness, OnAlive), are listed as missing and
/// their cells leave the totals; a shard heard again is merged again. An unsharded twin that
/// stops (or every shard) sends no status for ShardStatusBoard::kDefaultSilentAfter and is
/// silent: its figures stay as last reported. Thread-safe: DDS callbacks of
/// several threads and the gateway's threads call it.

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
  /// The merged status when the liveliness of status's shard changed (it stopped, or its
  /// restarted process wrote again), else nullopt.
  std::optional<wire::MergedStatus> OnAlive(const msg::MissionStatus& status, bool alive);
  /// The merged status as of now; nullopt before any status.
  std::optional<wire::MergedStatus> Current();
  /// The tile merged over the shards, or nullopt for a replayed older version.
  std::optional<msg::CoverageTile> OnTile(const msg::CoverageTile& tile);

 private:
  std::mutex mutex_;
  wire::ShardStatusBoard statuses_;
  std::vector<int> silent_;  // of the last status handed out
  wire::ShardTileBoard tiles_;
};

}  // namespace swarmtwin::gateway
