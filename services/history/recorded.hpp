#pragma once
/// What replay and time travel need to know of a recorded message without ingesting it: the
/// mission time it carries. A recording's mission clock is the latest mission time of the
/// robot-side messages read so far; a message that carries none (commands, tiles, the twin's
/// status and sources) stands at the clock of the messages before it.

#include "services/dds/qos.hpp"

#include <cstdint>
#include <optional>
#include <span>

namespace swarmtwin::history {

/// The mission time (s) of a robot state, a sample batch (its last sample), a source report or a
/// niche message given as CDR bytes (encapsulation header included); nullopt for other topics,
/// an empty batch, or bytes that do not decode as the topic's type.
std::optional<double> MissionTimeOf(dds::TopicId topic, std::span<const std::uint8_t> cdr);

/// True for the topics robots write: states, sample batches, source reports, niche messages.
bool IsRobotSide(dds::TopicId topic);

}  // namespace swarmtwin::history
