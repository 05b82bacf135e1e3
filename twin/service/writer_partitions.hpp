#pragma once
/// The twin's identity binding: which writer may write which records, judged by the partitions
/// the writer was discovered with (services/dds/partitions.hpp). DDS Security permissions grant
/// publishing per topic and partition, not per key value: robot N may publish only in partition
/// robot/N, and this class refuses a record whose robot_id is not that N. Likewise a query of
/// kind COMMAND is refused unless its writer is in partition operator (monitors query in
/// partition monitor).
///   - A writer whose robot partition names another robot: always refused (kOtherRobot).
///   - A writer in no robot partition, or never discovered: refused only when `required` (DDS
///     Security on, kNoRobotPartition / kUnknownWriter); without security it is accepted, so that
///     a simple robot of any vendor writing in the default partition still works.
/// DDS-free: the adapter passes each record's writer partitions (nullopt: writer not discovered).
/// Thread-safe: the counters are atomic, nothing else changes after construction.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin::twin {

/// Why a record's writer may not write it.
enum class WriterRefusal : int {
  kOtherRobot = 0,        ///< the writer's robot partition names another robot
  kNoRobotPartition = 1,  ///< security on, and the writer is in no robot/N partition
  kUnknownWriter = 2,     ///< security on, and the writer was never discovered
  kNotOperator = 3,       ///< a command from a writer that is not in partition operator
};
inline constexpr std::size_t kWriterRefusalCount = 4;

/// "other_robot", "no_robot_partition", "unknown_writer", "not_operator".
std::string_view ToString(WriterRefusal reason);

struct Refusal {
  WriterRefusal reason{WriterRefusal::kOtherRobot};
  /// Names the record, the writer's partitions and what would be valid, e.g. "samples batch of
  /// robot 5 (12 samples): its writer is in partition robot/3; a writer in robot/N may write only
  /// robot N's records".
  std::string message;
};

/// The writer's partitions as the adapter learnt them; nullopt: the writer was never discovered.
using WriterPartitionList = std::optional<std::vector<std::string>>;

class WriterPartitions {
 public:
  /// `required`: DDS Security is on, so every writer must be in the partition of its identity.
  explicit WriterPartitions(bool required) : required_(required) {}

  /// nullopt if the writer may write robot `robot_id`'s state; else the refusal (counted).
  std::optional<Refusal> CheckState(const WriterPartitionList& writer, std::uint32_t robot_id);
  /// The same for a batch of `samples` samples; refused samples are counted in samples_refused().
  std::optional<Refusal> CheckSamples(const WriterPartitionList& writer, std::uint32_t robot_id,
                                      std::size_t samples);
  /// The same for a source report.
  std::optional<Refusal> CheckReport(const WriterPartitionList& writer, std::uint32_t robot_id);
  /// nullopt if the writer may command (a query of kind COMMAND); else the refusal (counted).
  std::optional<Refusal> CheckCommand(const WriterPartitionList& writer);

  bool required() const { return required_; }
  /// Records refused for `reason` (a batch counts once).
  std::uint64_t refused(WriterRefusal reason) const {
    return refused_[static_cast<std::size_t>(reason)].load();
  }
  std::uint64_t samples_refused() const { return samples_refused_.load(); }
  /// Whether the n-th refusal of its reason should be logged: the first 5, then every 1000th, so
  /// that a forging writer cannot flood the log.
  static bool ShouldLog(std::uint64_t n) { return n <= 5 || n % 1000 == 0; }

 private:
  std::optional<Refusal> CheckRobot(const WriterPartitionList& writer, std::uint32_t robot_id,
                                    const std::string& what);
  std::optional<Refusal> Refuse(WriterRefusal reason, std::string message);

  bool required_;
  std::array<std::atomic<std::uint64_t>, kWriterRefusalCount> refused_{};
  std::atomic<std::uint64_t> samples_refused_{0};
};

}  // namespace swarmtwin::twin
