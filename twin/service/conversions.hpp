#pragma once
/// The one place where the twin's wire types (generated from idl/) meet its domain types.
/// Conversions never validate: the twin model's ingest checks every record it receives.

#include "services/dds/topic_traits.hpp"
#include "services/dds/wire_geometry.hpp"
#include "twin/model/records.hpp"

#include <vector>

namespace swarmtwin::twin {

using dds::FromMsg;  // geometry: services/dds/wire_geometry.hpp
using dds::ToMsg;

/// nullopt for a value outside the enum (a foreign writer's bug, rejected by the caller).
std::optional<ControlState> ControlStateFromMsg(msg::ControlState state);
msg::ControlState ToMsg(ControlState state);

/// nullopt if the wire enum holds a value outside ControlState (a foreign writer's bug).
std::optional<RobotStateRecord> FromMsg(const msg::RobotState& state);
msg::RobotState ToMsg(const RobotStateRecord& state);

/// One record per sample of the batch, in batch order.
std::vector<SampleRecord> FromMsg(const msg::VibrationSampleBatch& batch);
SourceReportRecord FromMsg(const msg::SourceReport& report);
std::optional<MissionCommandRecord> FromMsg(const msg::MissionCommand& command);

}  // namespace swarmtwin::twin
