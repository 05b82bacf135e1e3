#pragma once
/// Periodic checkpoints of the twin model that survive a failing disk. A write that fails (disk
/// full, folder read-only or gone) is logged, counted and retried with exponential back-off; the
/// previous checkpoints stay intact (CheckpointStore writes atomically) and the twin keeps serving
/// from memory. The snapshot is taken by the caller under its model lock; encoding, writing and
/// fsync run here, outside that lock, so ingest and queries never wait for the disk.
/// Threads: Due/Write from one thread (the twin's periodic thread); health() from any thread.

#include "twin/model/checkpoint.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>

namespace swarmtwin::twin {

/// How the twin's persistence is doing (published with the mission status).
struct PersistenceHealth {
  std::uint64_t checkpoints_written{0};
  std::uint64_t checkpoint_failures{0};
  std::string last_error;  ///< why the latest attempt failed; empty once one succeeds again
};

struct CheckpointerParams {
  std::chrono::milliseconds period{std::chrono::seconds(10)};  ///< between successful checkpoints
  std::chrono::milliseconds first_retry{std::chrono::seconds(1)};  ///< after the first failure
  std::chrono::milliseconds max_retry{std::chrono::seconds(60)};   ///< back-off doubles up to this
};

class Checkpointer {
 public:
  using Clock = std::chrono::steady_clock;

  /// @throws swarmtwin::Error as CheckpointStore's constructor (the folder cannot be created).
  Checkpointer(std::filesystem::path directory, CheckpointerParams params, Clock::time_point now);

  /// True when the model changed since the last checkpoint and the period (or, after a failure,
  /// the back-off) has passed.
  bool Due(Clock::time_point now, std::uint64_t model_version) const;

  /// Writes the snapshot of model version `model_version`. Never throws: a failure is logged to
  /// stderr, counted and scheduled for retry. Returns true if the checkpoint was written.
  bool Write(const TwinModelSnapshot& snapshot, std::uint64_t model_version, Clock::time_point now);

  PersistenceHealth health() const;
  CheckpointStore& store() { return store_; }

 private:
  CheckpointStore store_;
  CheckpointerParams params_;
  std::uint64_t written_version_{0};
  Clock::time_point next_attempt_;
  std::chrono::milliseconds retry_;
  mutable std::mutex health_mutex_;  // guards health_
  PersistenceHealth health_;
};

}  // namespace swarmtwin::twin
