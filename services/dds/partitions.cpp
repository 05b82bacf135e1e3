#include "services/dds/partitions.hpp"

#include <charconv>

namespace swarmtwin::dds {

namespace {
bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

std::optional<std::uint32_t> ParseId(std::string_view digits) {
  if (digits.empty() || digits.front() == '0') return std::nullopt;
  std::uint32_t value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return value;
}
}  // namespace

std::string RobotPartition(std::uint32_t robot_id) {
  return std::string(kRobotPartitionPrefix) + std::to_string(robot_id);
}

std::optional<std::uint32_t> RobotOfPartition(std::string_view partition) {
  if (!StartsWith(partition, kRobotPartitionPrefix)) return std::nullopt;
  return ParseId(partition.substr(kRobotPartitionPrefix.size()));
}

std::string IdentityPartition(std::string_view identity) {
  if (StartsWith(identity, "robot-")) {
    if (const auto id = ParseId(identity.substr(6))) return RobotPartition(*id);
    return {};
  }
  if (StartsWith(identity, "operator-")) return std::string(kOperatorPartition);
  if (StartsWith(identity, "monitor-")) return std::string(kMonitorPartition);
  return {};
}

}  // namespace swarmtwin::dds
