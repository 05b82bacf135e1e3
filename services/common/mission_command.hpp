#pragma once
/// Operator commands, shared by the robots' controller and the twin. Values match the IDL enum
/// swarmtwin::msg::CommandKind.

namespace swarmtwin {

enum class MissionCommandKind : int { kStart = 0, kPause = 1, kResume = 2, kAbort = 3 };

/// False for a value outside the enum (one a foreign writer put on the wire).
constexpr bool IsKnown(MissionCommandKind kind) {
  return static_cast<int>(kind) >= 0 && kind <= MissionCommandKind::kAbort;
}

}  // namespace swarmtwin
