#pragma once
/// The twin's own published views (status, confirmed sources, coverage tiles, region answers) as
/// wire types: the one place where twin/model's views meet the generated types. Robot records
/// and geometry are services/wire's.

#include "services/dds/endpoint.hpp"
#include "services/dds/topic_traits.hpp"
#include "twin/model/operations.hpp"
#include "twin/model/twin_model.hpp"
#include "twin/service/checkpointer.hpp"

#include <vector>

namespace swarmtwin::twin {

/// What the service adds to the model's status.
struct ServiceStatus {
  PersistenceHealth persistence;
  /// Samples the identity binding refused (writer_partitions.hpp): counted as rejected on the wire.
  std::uint64_t samples_refused{0};
  /// What the middleware dropped on the twin's robot-facing readers (endpoint.hpp).
  dds::ReaderDrops dds_drops;
};

msg::MissionStatus StatusMsg(const MissionStatus& status, const ServiceStatus& service);
/// Every confirmed source of the model, with its error against the ground truth if given.
std::vector<msg::ConfirmedSource> SourcesMsg(const TwinModel& model);
msg::RegionCoverage RegionMsg(const RegionCoverage& region);
msg::CoverageTile TileMsg(const CoverageTile& tile, const TileLayout& layout, MissionId mission, ShardId shard);
msg::MissionEvent EventMsg(const MissionEvent& event, MissionId mission, ShardId shard);
msg::Alarm AlarmMsg(const Alarm& alarm);
msg::AlarmList AlarmListMsg(const OperationsMonitor& monitor, MissionId mission, ShardId shard);
msg::CommandProgress CommandProgressMsg(const CommandProgress& progress, MissionId mission, ShardId shard);

}  // namespace swarmtwin::twin
