#pragma once
/// Checks of coverage tiles read off the bus before anything is sized from them: anyone may write
/// on swarmtwin/twin/coverage_tile, and a forged tile_u = 65535 must neither overflow an index nor
/// allocate gigabytes. The largest raster accepted is kMaxTilesPerSide tiles of kMaxTileCells
/// cells a side (4096 cells: 409.6 m at 0.1 m).

#include "services/dds/topic_traits.hpp"

#include <optional>
#include <string>

namespace swarmtwin::cli {

inline constexpr int kMaxTilesPerSide = 256;
inline constexpr int kMaxTileCells = 16;

/// Why tile `t` cannot be drawn — naming the tile, the field, its value and the valid range — or
/// nullopt. `first` is the first tile accepted: it fixes the layout (cells per side, cell edge)
/// that every other tile must share.
std::optional<std::string> TileError(const msg::CoverageTile& t, const std::optional<msg::CoverageTile>& first);

}  // namespace swarmtwin::cli
