#pragma once
/// The one mission view of a twin sharded by region (swarmtwin-twin --shard K/M, SCALE.md §6):
/// the statuses of its M shards merged into the status an unsharded twin would report. Used by
/// every operator client (the CLI, the gateway) on the statuses of the status topic or of a
/// STATUS query.
///
/// How each field merges, and why:
/// - coverage: the shards own disjoint cells, so cells and areas add up; coverage_fraction =
///   Σ covered area / Σ total area, mean_certainty weighted by area (exactly the single twin's);
/// - every shard ingests every record (it keeps the samples that raise its cells), so the record
///   counters, robots and sources are the same in each up to delivery timing: the largest value
///   is taken (the most advanced shard), not the sum;
/// - what is each shard's own (checkpoint failures, the middleware's losses and refusals) adds up;
///   persistence_error is the first shard's that has one, prefixed "shard K: ";
/// - phase: ABORTED if any shard is; else COMPLETE once the merged fraction reaches the
///   threshold; else PAUSED if any shard is; else RUNNING if any shard is past PENDING.
///   time_complete_s: the latest shard's time_complete_s when all shards are complete; while
///   some are not, the latest elapsed_s (an upper bound: no shard knows the moment the union
///   crossed the threshold); -1 below the threshold.
/// The result has shard_index 0 and shard_count M. Pure function, thread-safe.
///
/// A shard that stops (killed, its host gone) is followed by its status writer's DDS liveliness
/// (StatusTopicReader below: the status topic's writers offer a MANUAL_BY_TOPIC lease of 4 s,
/// renewed by every status, at least one a second; services/dds/qos.cpp): once its writer is not
/// alive, the board leaves it out of the merge and names it missing, as a shard never heard, so
/// that the mission view shows no numbers that nobody keeps any more; when it writes again
/// (restarted from its checkpoints) it is merged again. A shard held without liveliness (its
/// writer offers none, or SetAlive is never called) that sent no status for silent_after is
/// silent instead: its cells stay counted as last reported (coverage is grow-only, so that is a
/// lower bound). With no shard alive at all (an unsharded twin that stopped, or every shard) there
/// is no better view than the last one: the board then merges the last statuses and judges
/// silence by arrival only.

#include "query.h"  // generated from idl/query.idl (and twin.idl)
#include "twin.h"

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarmtwin::dds {
class Participant;
}

namespace swarmtwin::wire {

struct MergedStatus {
  msg::MissionStatus status;
  /// Shards of 0..M-1 with no status among the inputs (never heard, or, on a ShardStatusBoard,
  /// their status writer not alive): their cells are missing from the totals.
  std::vector<int> missing_shards;
  /// Shards held whose last status is older than the board's silent_after (ShardStatusBoard only;
  /// MergeShardStatuses leaves it empty): their cells are counted as they last reported them.
  std::vector<int> silent_shards;
};

/// shard_count 0 (a writer that predates sharding) counts as 1.
/// @throws swarmtwin::Error (kInvalidArgument) for no status, statuses of different missions or
/// shard counts, or a shard_index not below its shard_count, naming the values.
MergedStatus MergeShardStatuses(const std::vector<msg::MissionStatus>& shards);

/// The latest status of every shard of one mission as they arrive on the status topic, merged,
/// with whether each shard's status writer is alive (SetAlive; a shard is alive when its status
/// arrives). A status of another mission, or with another shard_count than the ones held (a twin
/// re-sharded), starts afresh. Thread-compatible.
class ShardStatusBoard {
 public:
  using Clock = std::chrono::steady_clock;
  /// 5 s: a twin re-sends its status at least once a second (TwinServiceOptions::
  /// status_keepalive), so a shard is silent after five keepalives missed in a row.
  static constexpr std::chrono::milliseconds kDefaultSilentAfter{5000};

  explicit ShardStatusBoard(std::chrono::milliseconds silent_after = kDefaultSilentAfter)
      : silent_after_(silent_after) {}

  /// Keeps status as its shard's latest, heard at now, and returns the merged view as of now.
  /// @throws swarmtwin::Error (kInvalidArgument) as MergeShardStatuses for a shard_index not
  /// below its shard_count (the status is not kept).
  MergedStatus Update(const msg::MissionStatus& status, Clock::time_point now = Clock::now());
  /// The merged view as of now (which shards are silent by then); nullopt before any status.
  std::optional<MergedStatus> Current(Clock::time_point now = Clock::now()) const;
  /// Whether the writer of `status`'s shard is alive now (StatusTopicReader::Instance::alive).
  /// Returns true if that changed the liveliness of a shard held; false for a shard not held
  /// (of another mission, or never updated) or no change.
  bool SetAlive(const msg::MissionStatus& status, bool alive);

 private:
  struct Held {
    msg::MissionStatus status;
    Clock::time_point heard;
    bool alive{true};
  };
  std::chrono::milliseconds silent_after_;
  std::vector<Held> shards_;  // one per shard_index heard
};

/// The status topic read as a sharded twin's readers need it: every instance's (mission, shard)
/// latest status with whether its writer is alive. Fast DDS 2.9.1 marks an instance
/// NOT_ALIVE_NO_WRITERS when its writer's liveliness lease runs out (or the writer is unmatched),
/// but sends no sample for that: the state is seen only on a sample still held. So this reader
/// reads, never takes: with KEEP_LAST 1 per instance it holds each shard's latest status, and
/// every Read returns all of them with their instance state (a few per mission; the topic's
/// 4096-instance limit bounds the rest). It requests the status writers' MANUAL_BY_TOPIC 4 s lease
/// (Fast DDS reports liveliness only to readers asking for the writer's own), so a status writer
/// that offers none or a longer one (another vendor's twin) does not match it. The gateway, `swarmtwin watch` and the twin's shards
/// (which watch each other, twin/service) use it. Thread-safe (a Fast DDS reader is); one thread
/// should call Read, as "fresh" is relative to the previous call.
class StatusTopicReader {
 public:
  struct Instance {
    msg::MissionStatus status;
    bool alive{true};          ///< ALIVE_INSTANCE_STATE: a writer of this instance is alive
    bool fresh{false};         ///< not returned by an earlier Read
    std::uint64_t source_ns{0};  ///< the writer's timestamp, ns since the Unix epoch; 0 if none
  };
  /// A reader of swarmtwin/twin/status with its QoS of idl/README.md on `participant`, which must
  /// outlive it.
  /// @throws swarmtwin::Error (kMiddleware) if the reader cannot be created.
  explicit StatusTopicReader(dds::Participant& participant);
  ~StatusTopicReader();
  StatusTopicReader(const StatusTopicReader&) = delete;
  StatusTopicReader& operator=(const StatusTopicReader&) = delete;

  /// Waits up to `wait` for a new status (not at all for 0), then returns every instance held,
  /// fresh or not. A writer's liveliness running out wakes nothing: a caller that follows it
  /// calls Read at least as often as it wants to notice (e.g. every 100 ms).
  /// @throws swarmtwin::Error (kMiddleware) if the middleware refuses the read.
  std::vector<Instance> Read(std::chrono::milliseconds wait);
  /// Status writers matched now.
  int matched() const;

 private:
  struct Impl;  // the dds::Reader and the signal that wakes Read
  std::unique_ptr<Impl> impl_;
};

/// The latest version of every tile from every shard, merged pixel by pixel: a shard writes the
/// pixels of its cells and TILE_NO_CELL elsewhere, so a pixel is the largest level any shard has
/// for it (TILE_NO_CELL if none). The merged version is the sum of the shards' versions, so it
/// grows whenever one does. A twin that is not sharded passes through. Thread-compatible.
class ShardTileBoard {
 public:
  /// The tile merged over the shards; nullopt for a version of a shard's tile older than the one
  /// held (a replay).
  std::optional<msg::CoverageTile> Update(const msg::CoverageTile& tile);

 private:
  // (mission, tile) -> shard -> its latest version.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::map<std::uint16_t, msg::CoverageTile>> tiles_;
};

/// A region's coverage from the parts of it each shard holds: cells and area add up, the
/// fractions weigh by area. The region is the first part's.
/// @throws swarmtwin::Error (kInvalidArgument) for no part.
msg::RegionCoverage MergeRegionCoverage(const std::vector<msg::RegionCoverage>& parts);

/// "shards 1, 3 of 4 are missing: their cells are not counted" (for a client's warning), "" if none
/// is missing.
std::string DescribeMissing(const MergedStatus& merged);
/// "shard 1 of 2 is silent (no status for more than 5 s): its cells are counted as last
/// reported"; for an unsharded twin "the twin is silent (...)"; "" if none is silent.
std::string DescribeSilent(const MergedStatus& merged, std::chrono::milliseconds silent_after =
                                                           ShardStatusBoard::kDefaultSilentAfter);

}  // namespace swarmtwin::wire
