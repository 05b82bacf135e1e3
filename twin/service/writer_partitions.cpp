#include "twin/service/writer_partitions.hpp"

#include "services/dds/partitions.hpp"

namespace swarmtwin::twin {

namespace {
std::string Describe(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return "the default partition";
  std::string out = partitions.size() == 1 ? "partition " : "partitions ";
  for (std::size_t i = 0; i < partitions.size(); ++i) {
    out += (i == 0 ? "" : ", ") + (partitions[i].empty() ? std::string("\"\"") : partitions[i]);
  }
  return out;
}

bool Contains(const std::vector<std::string>& partitions, std::string_view name) {
  for (const auto& p : partitions) {
    if (p == name) return true;
  }
  return false;
}
}  // namespace

std::string_view ToString(WriterRefusal reason) {
  switch (reason) {
    case WriterRefusal::kOtherRobot: return "other_robot";
    case WriterRefusal::kNoRobotPartition: return "no_robot_partition";
    case WriterRefusal::kUnknownWriter: return "unknown_writer";
    case WriterRefusal::kNotOperator: return "not_operator";
  }
  return "unknown";
}

std::optional<Refusal> WriterPartitions::Refuse(WriterRefusal reason, std::string message) {
  ++refused_[static_cast<std::size_t>(reason)];
  return Refusal{reason, std::move(message)};
}

std::optional<Refusal> WriterPartitions::CheckRobot(const WriterPartitionList& writer,
                                                    std::uint32_t robot_id, const std::string& what) {
  const std::string own = dds::RobotPartition(robot_id);
  if (!writer) {
    if (!required_) return std::nullopt;
    return Refuse(WriterRefusal::kUnknownWriter,
                  what + ": its writer was never discovered, so its partition is unknown; with DDS "
                         "Security robot " + std::to_string(robot_id) + " must write in partition " + own);
  }
  bool in_robot_partition = false;
  bool only_own = true;
  for (const auto& p : *writer) {
    if (p.substr(0, dds::kRobotPartitionPrefix.size()) != dds::kRobotPartitionPrefix) continue;
    in_robot_partition = true;
    if (p != own) only_own = false;
  }
  if (!in_robot_partition) {
    if (!required_) return std::nullopt;
    return Refuse(WriterRefusal::kNoRobotPartition,
                  what + ": its writer is in " + Describe(*writer) + "; with DDS Security robot " +
                      std::to_string(robot_id) + " must write in partition " + own);
  }
  if (!only_own) {
    return Refuse(WriterRefusal::kOtherRobot,
                  what + ": its writer is in " + Describe(*writer) +
                      "; a writer in robot/N may write only robot N's records (expected " + own + ")");
  }
  return std::nullopt;
}

std::optional<Refusal> WriterPartitions::CheckState(const WriterPartitionList& writer,
                                                    std::uint32_t robot_id) {
  return CheckRobot(writer, robot_id, "state of robot " + std::to_string(robot_id));
}

std::optional<Refusal> WriterPartitions::CheckSamples(const WriterPartitionList& writer,
                                                      std::uint32_t robot_id, std::size_t samples) {
  auto refusal = CheckRobot(writer, robot_id,
                            "samples batch of robot " + std::to_string(robot_id) + " (" +
                                std::to_string(samples) + " samples)");
  if (refusal) samples_refused_ += samples;
  return refusal;
}

std::optional<Refusal> WriterPartitions::CheckReport(const WriterPartitionList& writer,
                                                     std::uint32_t robot_id) {
  return CheckRobot(writer, robot_id, "source report of robot " + std::to_string(robot_id));
}

std::optional<Refusal> WriterPartitions::CheckCommand(const WriterPartitionList& writer) {
  if (writer && Contains(*writer, dds::kOperatorPartition)) return std::nullopt;
  const bool in_role = writer && Contains(*writer, dds::kMonitorPartition);
  if (!required_ && !in_role) return std::nullopt;
  const std::string from = writer ? "a writer in " + Describe(*writer) : "a writer never discovered";
  return Refuse(WriterRefusal::kNotOperator,
                "command from " + from + ": only operators (partition " +
                    std::string(dds::kOperatorPartition) + ") may command");
}

}  // namespace swarmtwin::twin
