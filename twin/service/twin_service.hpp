#pragma once
/// The twin service: the DDS adapter around TwinModel. It ingests robot states, sample batches and
/// source reports of any vendor's robots; publishes mission status (soon after a change and at
/// least once per keepalive), confirmed sources and changed coverage tiles (at a bounded rate);
/// answers queries; forwards operator commands to the robots; and checkpoints the model
/// (periodically and on shutdown), resuming from the newest checkpoint at start.
///
/// Threads. Fast DDS's listener threads only wake ours (dds::DataSignal); they never run the model
/// or wait on our locks. One ingest thread takes robot states, sample batches and reports from
/// their readers — the readers' bounded histories are the ingest queue, and reliable flow control
/// holds the robots back when it is full. One query thread takes queries and commands, so queries
/// are answered while the ingest is saturated. The thread that calls RunUntilShutdown publishes
/// and checkpoints. The model is guarded by one mutex, held per batch, per record or per query;
/// checkpoints are encoded and written outside it.

#include "services/dds/endpoint.hpp"
#include "twin/model/operations.hpp"
#include "twin/model/twin_model.hpp"
#include "twin/service/checkpointer.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

namespace swarmtwin::twin {

struct TwinServiceOptions {
  /// Folder of checkpoints; none: the service keeps no checkpoints.
  std::optional<std::filesystem::path> state_dir;
  bool restore{true};  ///< resume from the newest checkpoint in state_dir
  std::chrono::milliseconds checkpoint_period{std::chrono::seconds(10)};
  /// Status is published soon after anything changed (the ingest wakes the publisher), at most
  /// once per status_min_interval; with nothing new, the periodic work (leases, tiles,
  /// checkpoints, keepalive) runs every status_check_period, and status at least once per keepalive.
  std::chrono::milliseconds status_min_interval{std::chrono::milliseconds(2)};
  std::chrono::milliseconds status_check_period{std::chrono::milliseconds(50)};
  std::chrono::milliseconds status_keepalive{std::chrono::seconds(1)};
  /// Changed tiles are published at most this often (dashboards need no more than a few Hz).
  std::chrono::milliseconds tile_period{std::chrono::milliseconds(250)};
  /// The mission's recording (clients/recorder): read queries with at_time answer from it, for
  /// that mission time (twin/history). It may still be growing: a live recording is re-read when
  /// its size changed, a closed one keeps its seek points beside it (<file>.seek). None: such
  /// queries are refused.
  std::optional<std::filesystem::path> history_file;
  double history_seek_interval_s{30.0};  ///< mission seconds between seek points
  /// Events and alarms (twin/model/operations.hpp): evaluated at most every operations_period,
  /// published on swarmtwin/twin/event and swarmtwin/twin/alarms.
  OperationsParams operations;
  std::chrono::milliseconds operations_period{std::chrono::milliseconds(100)};
};

/// Counts of what the adapter did (the model keeps the ingest counters).
struct TwinServiceCounters {
  std::atomic<std::uint64_t> batches{0};
  std::atomic<std::uint64_t> queries{0};
  std::atomic<std::uint64_t> query_errors{0};
  std::atomic<std::uint64_t> commands{0};
  std::atomic<std::uint64_t> commands_refused{0};  ///< not applicable, or not a command kind
  std::atomic<std::uint64_t> status_published{0};
  std::atomic<std::uint64_t> tiles_published{0};
  std::atomic<std::uint64_t> writes_refused{0};  ///< status, tiles, sources the middleware refused
};

class TwinService {
 public:
  /// Restores from the newest checkpoint (if asked), then starts reading. `participant` and
  /// `surface` must outlive the service.
  /// @throws swarmtwin::Error if the state folder cannot be created or a DDS entity cannot be.
  TwinService(dds::Participant& participant, const Surface& surface, TwinModelParams params,
              TwinServiceOptions options);
  ~TwinService();

  /// Publishes status, sources and tiles, expires leases and checkpoints, until ShutdownSignal;
  /// then stops reading, applies what was taken, publishes a last status, writes a last
  /// checkpoint and returns.
  void RunUntilShutdown();

  MissionStatus status() const;
  PersistenceHealth persistence() const;
  const TwinServiceCounters& counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarmtwin::twin
