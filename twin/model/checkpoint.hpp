#pragma once
/// Checkpoints of the twin model: the whole state (cell certainties, registries, ingest sequence
/// state, counters, phase and times) in a versioned binary file, written atomically, the newest
/// K kept, the newest valid one loaded at start.
///
/// File format (all integers little-endian, doubles as their IEEE-754 bits in a u64):
///   magic    8 bytes  "SWTWINCK"
///   version  u32      kCheckpointFormatVersion
///   length   u64      payload bytes
///   payload  length bytes (field by field, see checkpoint.cpp)
///   crc32    u32      CRC-32 (IEEE 802.3, as zlib) of magic..payload
/// A file that is truncated, has a wrong magic, version, length or checksum, or decodes to an
/// inconsistent state is rejected with a message naming the file and the defect; nothing crashes.
///
/// Restoring a checkpoint and replaying the same samples gives the same map (each cell is a
/// max-register), and the restored sequence state recognizes the replayed samples as duplicates.

#include "twin/model/twin_model.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace swarmtwin {

/// 2: robot incarnations, the mission clock, samples_sent and 11 reject reasons. 3: a source's
/// fused reports (robot, seq, position) in place of its running sums, so that a refinement can
/// move one. A twin finding an older version refuses the file with a message and rebuilds from
/// the robots' history.
inline constexpr std::uint32_t kCheckpointFormatVersion = 3;

/// CRC-32 (IEEE 802.3 polynomial, reflected, init and final xor 0xFFFFFFFF: the zlib CRC).
std::uint32_t Crc32(std::span<const std::uint8_t> bytes);

/// The snapshot as a checkpoint file's bytes.
std::vector<std::uint8_t> EncodeCheckpoint(const TwinModelSnapshot& snapshot);
/// Parses checkpoint bytes. `name` (e.g. the file path) starts every error message.
/// @throws swarmtwin::Error (kInvalidArgument) if the bytes are not a valid checkpoint.
TwinModelSnapshot DecodeCheckpoint(std::span<const std::uint8_t> bytes, const std::string& name);

struct CheckpointStoreParams {
  /// Checkpoints kept; older ones are deleted after each successful save. 3: one corrupt newest
  /// file (a disk fault) still leaves two good ones to fall back on.
  std::size_t keep{3};
  /// File names are <prefix>-<12-digit sequence>.ckpt.
  std::string prefix{"twin"};
};

/// What LoadNewest did.
struct CheckpointLoadReport {
  std::optional<std::filesystem::path> loaded;  ///< the checkpoint restored, if any
  std::vector<std::string> skipped;             ///< one message per file skipped, newest first
};

/// A folder of checkpoints. Not thread-safe; one twin process per folder.
class CheckpointStore {
 public:
  /// Creates the folder if needed.
  /// @throws swarmtwin::Error (kInvalidArgument) for keep == 0 or a prefix that is empty or
  /// contains '/', (kInternal) if the folder cannot be created.
  CheckpointStore(std::filesystem::path directory, CheckpointStoreParams params = {});

  /// Writes a new checkpoint of `model` atomically (services/common/atomic_file.hpp: temporary
  /// file in the same folder, fsync, rename, fsync of the folder), then deletes checkpoints beyond the newest `keep` and stale
  /// temporary files. Returns the new file's path.
  /// @throws swarmtwin::Error (kInternal) naming the system call and path on an I/O failure; the
  /// previous checkpoints are intact then.
  std::filesystem::path Save(const TwinModel& model);
  /// As Save(model), for a snapshot taken earlier (e.g. under a lock that the write must not hold).
  std::filesystem::path Save(const TwinModelSnapshot& snapshot);

  /// The checkpoint files of this store, newest first.
  std::vector<std::filesystem::path> List() const;

  /// Restores `model` from the newest checkpoint that reads, decodes and fits the model; every
  /// file skipped on the way is reported with the reason. If none fits, the model is unchanged.
  CheckpointLoadReport LoadNewest(TwinModel& model) const;

  const std::filesystem::path& directory() const { return directory_; }

 private:
  std::optional<std::uint64_t> SequenceOf(const std::filesystem::path& path) const;

  std::filesystem::path directory_;
  CheckpointStoreParams params_;
};

}  // namespace swarmtwin
