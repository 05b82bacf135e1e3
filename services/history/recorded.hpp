#pragma once
/// What replay and time travel know of a recorded message before anything ingests it: the
/// message decoded (once, for the clock and for whoever reads it next) and the mission time it
/// carries. A recording's mission clock is the latest mission time of the robot-side messages read
/// so far; a message that carries none (commands, tiles, the twin's status and sources) stands at
/// the clock of the messages before it.

#include "services/dds/qos.hpp"
#include "services/dds/topic_traits.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <variant>

namespace swarmtwin::history {

/// A recorded message of the robot side or a mission command, decoded; monostate for the twin's
/// own topics and the queries, which nothing decodes here, and for bytes that do not decode.
using DecodedMessage = std::variant<std::monostate, msg::RobotState, msg::VibrationSampleBatch, msg::SourceReport,
                                    msg::NicheMessage, msg::MissionCommand>;

/// True for the topics Decode decodes: the robot side and mission commands.
bool Decodes(dds::TopicId topic);
/// The CDR bytes (encapsulation header included) of a message of `topic`, decoded.
DecodedMessage Decode(dds::TopicId topic, std::span<const std::uint8_t> cdr);

/// The mission time (s) of a robot state, a sample batch (its last sample), a source report or a
/// niche message; nullopt for anything else and an empty batch.
std::optional<double> MissionTimeOf(const DecodedMessage& message);

}  // namespace swarmtwin::history
