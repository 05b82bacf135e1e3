#pragma once
/// The twin's own published views (status, confirmed sources, coverage tiles, region answers) as
/// wire types: the one place where twin/model's views meet the generated types. Robot records
/// and geometry are services/wire's.

#include "services/dds/topic_traits.hpp"
#include "twin/model/twin_model.hpp"
#include "twin/service/checkpointer.hpp"

#include <vector>

namespace swarmtwin::twin {

msg::MissionStatus StatusMsg(const MissionStatus& status, const PersistenceHealth& persistence);
/// Every confirmed source of the model, with its error against the ground truth if given.
std::vector<msg::ConfirmedSource> SourcesMsg(const TwinModel& model);
msg::RegionCoverage RegionMsg(const RegionCoverage& region);
msg::CoverageTile TileMsg(const CoverageTile& tile, const TileLayout& layout, MissionId mission);

}  // namespace swarmtwin::twin
