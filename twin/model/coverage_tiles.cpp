#include "twin/model/coverage_tiles.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace swarmtwin {

std::uint8_t CoverageTiler::Quantize(double certainty) {
  if (!(certainty >= 0.0)) return kTileNoCell;  // negative (no cell) or NaN
  const double level = std::round(std::min(certainty, 1.0) * kTileMaxLevel);
  return static_cast<std::uint8_t>(level);
}

CoverageTiler::CoverageTiler(const CoverageMap& map, TileParams params, std::uint64_t version)
    : wraps_u_(map.surface().wraps_u()) {
  if (params.tile_pixels < 1 || params.tile_pixels > 256) {
    throw Error(ErrorCode::kInvalidArgument,
                "CoverageTiler: TileParams.tile_pixels = " + std::to_string(params.tile_pixels) +
                    " is not valid; expected 1..256");
  }
  if (!std::isfinite(params.pixel_m) || params.pixel_m < 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                "CoverageTiler: TileParams.pixel_m = " + FormatNumber(params.pixel_m) +
                    " is not valid; expected a finite value >= 0 (0 = the map's resolution)");
  }
  if (params.max_tiles < 1) {
    throw Error(ErrorCode::kInvalidArgument, "CoverageTiler: TileParams.max_tiles = " +
                                                 std::to_string(params.max_tiles) + " is not valid; expected >= 1");
  }
  double pixel_m = params.pixel_m > 0.0 ? params.pixel_m : map.params().resolution_m;
  const auto tiles_at = [&](double px) {
    const auto tiles_along = [&](double length_m) {
      return std::ceil(std::ceil(length_m / px - 1e-9) / params.tile_pixels);  // pixels as Unrolled
    };
    return tiles_along(map.surface().u_length_m()) * tiles_along(map.surface().v_length_m());
  };
  while (params.pixel_m == 0.0 && tiles_at(pixel_m) > params.max_tiles) pixel_m *= 1.05;
  const CoverageMap::Raster raster = map.Unrolled(pixel_m);
  layout_.pixel_m = pixel_m;
  layout_.pixels_u = raster.nu;
  layout_.pixels_v = raster.nv;
  layout_.tile_pixels = params.tile_pixels;
  layout_.tiles_u = (raster.nu + params.tile_pixels - 1) / params.tile_pixels;
  layout_.tiles_v = (raster.nv + params.tile_pixels - 1) / params.tile_pixels;

  const std::size_t pixels = static_cast<std::size_t>(raster.nu) * raster.nv;
  SWARMTWIN_DEMAND(raster.values.size() == pixels);
  pixel_cell_.assign(pixels, -1);
  for (int iv = 0; iv < raster.nv; ++iv) {
    for (int iu = 0; iu < raster.nu; ++iu) {
      const std::size_t p = static_cast<std::size_t>(iv) * raster.nu + iu;
      if (raster.values[p] < 0.0F) continue;
      const Uv center((iu + 0.5) * pixel_m, (iv + 0.5) * pixel_m);
      if (const std::optional<std::size_t> cell = map.CellAtUv(center)) {
        pixel_cell_[p] = static_cast<std::int64_t>(*cell);
      }
    }
  }
  levels_.assign(pixels, kTileNoCell);
  tile_version_.assign(static_cast<std::size_t>(layout_.tile_count()), version);
  RefreshAll(map, version);
}

std::size_t CoverageTiler::TileOfPixel(int iu, int iv) const {
  return static_cast<std::size_t>(iv / layout_.tile_pixels) * layout_.tiles_u +
         static_cast<std::size_t>(iu / layout_.tile_pixels);
}

bool CoverageTiler::RefreshPixel(const CoverageMap& map, int iu, int iv) {
  const std::size_t p = static_cast<std::size_t>(iv) * layout_.pixels_u + iu;
  const std::int64_t cell = pixel_cell_[p];
  const std::uint8_t level =
      cell < 0 ? kTileNoCell : Quantize(map.certainty(static_cast<std::size_t>(cell)));
  if (level == levels_[p]) return false;
  levels_[p] = level;
  return true;
}

std::size_t CoverageTiler::RefreshAround(const CoverageMap& map, const Uv& uv_S, double radius_m,
                                         std::uint64_t version) {
  if (layout_.pixels_u == 0 || layout_.pixels_v == 0) return 0;
  const double px = layout_.pixel_m;
  const long u_begin = static_cast<long>(std::floor((uv_S.x() - radius_m) / px));
  long u_end = static_cast<long>(std::floor((uv_S.x() + radius_m) / px));
  if (wraps_u_) u_end = std::min(u_end, u_begin + layout_.pixels_u - 1);  // each column once
  const long v_begin = std::max(0L, static_cast<long>(std::floor((uv_S.y() - radius_m) / px)));
  const long v_end = std::min<long>(layout_.pixels_v - 1,
                                    static_cast<long>(std::floor((uv_S.y() + radius_m) / px)));
  std::size_t changed = 0;
  for (long v = v_begin; v <= v_end; ++v) {
    for (long u = u_begin; u <= u_end; ++u) {
      long iu = u;
      if (wraps_u_) {
        iu = ((u % layout_.pixels_u) + layout_.pixels_u) % layout_.pixels_u;
      } else if (u < 0 || u >= layout_.pixels_u) {
        continue;
      }
      const int iu_int = static_cast<int>(iu);
      const int iv_int = static_cast<int>(v);
      if (RefreshPixel(map, iu_int, iv_int)) {
        std::uint64_t& tile_version = tile_version_[TileOfPixel(iu_int, iv_int)];
        if (tile_version != version) {
          tile_version = version;
          ++changed;
        }
      }
    }
  }
  return changed;
}

void CoverageTiler::RefreshAll(const CoverageMap& map, std::uint64_t version) {
  for (int iv = 0; iv < layout_.pixels_v; ++iv) {
    for (int iu = 0; iu < layout_.pixels_u; ++iu) RefreshPixel(map, iu, iv);
  }
  std::fill(tile_version_.begin(), tile_version_.end(), version);
}

CoverageTile CoverageTiler::Tile(std::uint32_t tile_id) const {
  if (tile_id >= static_cast<std::uint32_t>(layout_.tile_count())) {
    throw Error(ErrorCode::kNotFound, "CoverageTiler::Tile: tile_id = " + std::to_string(tile_id) +
                                          " does not exist; expected 0.." +
                                          std::to_string(layout_.tile_count() - 1));
  }
  const int p = layout_.tile_pixels;
  CoverageTile tile;
  tile.tile_id = tile_id;
  tile.tile_u = static_cast<int>(tile_id) % layout_.tiles_u;
  tile.tile_v = static_cast<int>(tile_id) / layout_.tiles_u;
  tile.version = tile_version_[tile_id];
  tile.levels.assign(static_cast<std::size_t>(p) * p, kTileNoCell);
  for (int y = 0; y < p; ++y) {
    const int iv = tile.tile_v * p + y;
    if (iv >= layout_.pixels_v) break;
    for (int x = 0; x < p; ++x) {
      const int iu = tile.tile_u * p + x;
      if (iu >= layout_.pixels_u) break;
      tile.levels[static_cast<std::size_t>(y) * p + x] =
          levels_[static_cast<std::size_t>(iv) * layout_.pixels_u + iu];
    }
  }
  return tile;
}

std::vector<CoverageTile> CoverageTiler::ChangedSince(std::uint64_t version) const {
  std::vector<CoverageTile> tiles;
  for (std::size_t t = 0; t < tile_version_.size(); ++t) {
    if (tile_version_[t] > version) tiles.push_back(Tile(static_cast<std::uint32_t>(t)));
  }
  return tiles;
}

}  // namespace swarmtwin
