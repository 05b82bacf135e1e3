#pragma once
/// Robot records (services/messages/records.hpp) <-> wire types: what the twin ingests, and the
/// one encoder and decoder per topic that robot_wire.hpp builds on. Conversions never validate:
/// the twin model's ingest checks every record it receives.

#include "services/dds/topic_traits.hpp"
#include "services/wire/wire_geometry.hpp"
#include "services/messages/records.hpp"

#include <vector>

namespace swarmtwin::wire {

msg::ControlState ToMsg(ControlState state);

/// Enumerators outside the domain enums pass through unchanged, so that the twin's ingest gate
/// (control states) and TwinModel::Apply (command kinds) reject and count them.
RobotStateRecord FromMsg(const msg::RobotState& state);
msg::RobotState ToMsg(const RobotStateRecord& state);

/// One record per sample of the batch, in batch order.
std::vector<SampleRecord> FromMsg(const msg::VibrationSampleBatch& batch);
SourceReportRecord FromMsg(const msg::SourceReport& report);
MissionCommandRecord FromMsg(const msg::MissionCommand& command);

}  // namespace swarmtwin::wire
