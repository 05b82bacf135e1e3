#pragma once
/// A mission's recording (clients/recorder), indexed for the gateway's timeline: what the page
/// and Foxglove show at any past moment. It keeps the twin's side of the recording — the merged
/// status, the confirmed sources, the merged coverage tiles — and the robots' states, each with
/// its log time (the recorder's receive time, ns since the Unix epoch) and the recording's mission
/// clock (services/history/recorded.hpp); the sample batches, niche messages and queries are
/// skipped. A picture at a time is the latest of each (status; robot, source and tile by id) at or
/// before it.
///
/// A recording still being written grows chunk by chunk: Refresh() indexes what was added since
/// the last call (the file is reopened; its complete chunks are read from where the index
/// stopped). Both clocks are made non-decreasing in file order (a running maximum), so that a
/// time names one place in the file.
///
/// Memory: the kept messages' JSON and tiles stay in memory (about 1 KB per robot state and
/// status, 0.3 KB per tile version); past max_bytes Refresh throws instead of growing.
///
/// Threads: thread-safe (one mutex; Refresh may run while pictures are read).

#include "clients/gateway/channels.hpp"
#include "clients/gateway/shard_view.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::gateway {

/// One kept message.
struct IndexedMessage {
  enum class Kind : std::uint8_t { kStatus, kRobot, kSource, kTile };
  Kind kind{Kind::kStatus};
  std::uint32_t key{0};   ///< robot, source or tile id (0 for the status)
  std::uint64_t log_ns{0};
  double mission_s{0};
  nlohmann::json json;    ///< status, robot ("lost" false: the flag is the twin's, not recorded) or source
  TileData tile;          ///< tiles
};

/// The recording's extent.
struct RecordingRange {
  std::uint64_t start_ns{0}, end_ns{0};  ///< log times of the first and last kept message
  double start_s{0}, end_s{0};           ///< the mission clock there
  std::uint32_t mission_id{0};
  std::string scenario;                  ///< the recorder's "scenario" header
  bool complete{false};                  ///< the file was closed (it has its summary)
  std::size_t messages{0};               ///< kept messages
};

class RecordingIndex {
 public:
  /// An empty index of the file (Refresh reads it).
  RecordingIndex(std::filesystem::path file, std::size_t max_bytes) : file_(std::move(file)), max_bytes_(max_bytes) {}

  /// Indexes the chunks the file gained since the last call. Returns true if messages were added.
  /// @throws swarmtwin::Error as history::RecordingFile (kNotFound, kInvalidArgument naming the
  /// file, the offset and what was expected), and (kInvalidArgument) past max_bytes, naming the
  /// bound; the index keeps what it had.
  bool Refresh();

  RecordingRange range() const;
  const std::filesystem::path& file() const { return file_; }

  /// Which of the kept messages form the picture at a time: the index of the last message at or
  /// before it (-1: none) in file order.
  std::ptrdiff_t PlaceAtMissionTime(double t_s) const;
  std::ptrdiff_t PlaceAtLogTime(std::uint64_t t_ns) const;

  /// The picture at `place` (PlaceAt*): {"status": ... or null, "robots": [...], "sources":
  /// [...], "tiles": [...]} in the channels' JSON shapes. With `since` (a place before it), only
  /// what changed after `since`: the robots, sources and tiles whose latest message lies in
  /// (since, place]; the status always.
  nlohmann::json Picture(std::ptrdiff_t place, std::optional<std::ptrdiff_t> since = std::nullopt) const;
  /// {"columns": [...], "points": [[mission_s, coverage_fraction, sources_confirmed], ...]}: the
  /// statuses up to `place`, thinned to at most max_points (the chart's data).
  nlohmann::json Chart(std::ptrdiff_t place, std::size_t max_points = 4096) const;

  /// Visits the kept messages (from, to] in file order, under the index's lock: the visitor must
  /// not call back into the index.
  void ForEach(std::ptrdiff_t from, std::ptrdiff_t to, const std::function<void(const IndexedMessage&)>& visit) const;
  /// The latest message of each (status; robot, source, tile by id) at or before `place`.
  void ForEachLatest(std::ptrdiff_t place, const std::function<void(const IndexedMessage&)>& visit) const;

  /// Historical telemetry: the kept messages of one kind and key (the statuses: kStatus, 0; a
  /// robot's states: kRobot, its id) whose log time lies in [start_ns, end_ns], in file order,
  /// at most `max` of them (the visitor is not called for the rest). Returns how many lie in the
  /// range (which may exceed max), found by binary search on the key's log times without visiting
  /// them. Under the index's lock: the visitor must not call back into the index.
  std::size_t ForEachOfKeyInLogRange(IndexedMessage::Kind kind, std::uint32_t key, std::uint64_t start_ns,
                                     std::uint64_t end_ns, std::size_t max,
                                     const std::function<void(const IndexedMessage&)>& visit) const;
  /// The last message of that kind and key with log time at or before end_ns, if any (Open MCT's
  /// "latest" request: a LAD table's value at the end of the time conductor's range).
  bool LatestOfKeyAtLogTime(IndexedMessage::Kind kind, std::uint32_t key, std::uint64_t end_ns,
                            const std::function<void(const IndexedMessage&)>& visit) const;

 private:
  void RefreshLocked();
  /// The latest message of each key at or before place, optionally only those after since.
  std::vector<std::size_t> LatestLocked(std::ptrdiff_t place, std::ptrdiff_t since) const;

  const std::filesystem::path file_;
  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::vector<IndexedMessage> messages_;  // file order; guarded by mutex_
  // (kind, key) -> indices into messages_, ascending.
  std::map<std::pair<IndexedMessage::Kind, std::uint32_t>, std::vector<std::size_t>> by_key_;
  std::vector<std::size_t> statuses_;
  std::size_t chunks_read_{0};
  double clock_s_{0};  // the recording's mission clock after the last chunk read
  std::uint64_t last_log_ns_{0};
  double last_mission_s_{0};
  std::size_t bytes_{0};
  std::uint32_t mission_id_{0};
  std::string scenario_;
  bool complete_{false};
  ShardView view_;  // statuses and tiles merged over a sharded twin's shards, as the live gateway does
};

}  // namespace swarmtwin::gateway
