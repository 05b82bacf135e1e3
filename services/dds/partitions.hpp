#pragma once
/// The partitions that bind a writer to an identity (no DDS types here, so that DDS-free code can
/// use the names). DDS Security grants publish and subscribe rights per topic and partition, not
/// per key value, so "robot N writes only as robot N" is: robot N's permissions let it publish
/// its topics in partition robot/N only, and the twin rejects a record whose robot_id is not the
/// N of its writer's partition. Query requests are written in the partition of the writer's role
/// (operator, monitor), so that the twin can refuse commands from monitors. Everyone reads the
/// robot topics with the pattern robot/* (and, without security, also the default partition, so
/// that a robot of any vendor writing in no partition is still accepted). See idl/README.md.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace swarmtwin::dds {

inline constexpr std::string_view kRobotPartitionPrefix = "robot/";
inline constexpr std::string_view kRobotPartitionPattern = "robot/*";
inline constexpr std::string_view kOperatorPartition = "operator";
inline constexpr std::string_view kMonitorPartition = "monitor";

/// "robot/7" for robot 7.
std::string RobotPartition(std::uint32_t robot_id);
/// The robot id N of "robot/N" (N a decimal integer in [1, 2^32)); nullopt for any other name.
std::optional<std::uint32_t> RobotOfPartition(std::string_view partition);
/// The partition an identity of a mission PKI writes its identity-bound topics in: "robot-7" ->
/// "robot/7", "operator-2" -> "operator", "monitor-1" -> "monitor"; "" for any other (the twin).
std::string IdentityPartition(std::string_view identity);

}  // namespace swarmtwin::dds
