#pragma once
/// Operator commands, shared by the robots' controller and the twin. Values match the IDL enum
/// swarmtwin::msg::CommandKind.

namespace swarmtwin {

enum class MissionCommandKind : int { kStart = 0, kPause = 1, kResume = 2, kAbort = 3 };

}  // namespace swarmtwin
