#pragma once
/// Coverage tiles: the unrolled coverage raster (CoverageMap::Unrolled) cut into square tiles of
/// quantized certainty, with a version stamp per tile so that a publisher sends only the tiles
/// that changed. Pixel (iu, iv) of the raster covers u in [iu·pixel_m, (iu+1)·pixel_m) and the same
/// in v; its value is the certainty of the map cell at the pixel centre.
/// Tile t = tile_v · tiles_u + tile_u holds pixels [tile_u·P, tile_u·P + P) × [tile_v·P, ...) with
/// P = tile_pixels, row-major with u fastest; pixels beyond the raster's edge read kTileNoCell.
/// Thread-compatible, not thread-safe.

#include "services/coverage/coverage_map.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace swarmtwin {

/// Quantized certainty: 0..kTileMaxLevel for certainty 0..1 (round(c · 250)), kTileNoCell where
/// there is no cell (obstacle, off the patch). 250 levels keep a step of 0.004, finer than any
/// colour map shows, and leave 251..254 free.
inline constexpr std::uint8_t kTileMaxLevel = 250;
inline constexpr std::uint8_t kTileNoCell = 255;

struct TileParams {
  /// Pixels per tile side. 16 × 16 = 256 bytes per tile (1.6 m × 1.6 m at 0.1 m pixels): a
  /// handful of samples touch one or two tiles, and a 4 m × 4 m patch is 3 × 3 tiles.
  int tile_pixels{16};
  /// Pixel size in metres; 0 means the map's resolution (one pixel per 10 cm cell by default),
  /// coarsened where the raster would need more than max_tiles tiles.
  double pixel_m{0.0};
  /// The most tiles a layout of pixel_m 0 may have: the tile topic's instance limit (4096,
  /// idl/README.md). A 100 m × 100 m patch fits at 0.1 m pixels (3 907 tiles of 1.6 m); a
  /// 316 m × 316 m one gets 0.31 m pixels, a 1 km² one 0.98 m (a pixel shows the cell at its centre).
  int max_tiles{4096};
};

struct TileLayout {
  double pixel_m{0.0};
  int pixels_u{0};   ///< raster size
  int pixels_v{0};
  int tile_pixels{0};
  int tiles_u{0};
  int tiles_v{0};
  int tile_count() const { return tiles_u * tiles_v; }
};

struct CoverageTile {
  std::uint32_t tile_id{0};
  int tile_u{0};
  int tile_v{0};
  std::uint64_t version{0};           ///< version at which its bytes last changed
  std::vector<std::uint8_t> levels;   ///< tile_pixels², row-major, u fastest
};

class CoverageTiler {
 public:
  /// Lays out the raster of `map` and quantizes it; every tile gets `version`.
  /// @throws swarmtwin::Error (kInvalidArgument) for tile_pixels outside [1, 256], a pixel_m
  /// that is negative or not finite, or max_tiles < 1.
  CoverageTiler(const CoverageMap& map, TileParams params, std::uint64_t version);

  /// Re-quantizes the pixels within radius_m (in u and in v) of uv_S; a tile whose bytes changed
  /// gets `version`. Returns the number of tiles that changed.
  std::size_t RefreshAround(const CoverageMap& map, const Uv& uv_S, double radius_m,
                            std::uint64_t version);
  /// Re-quantizes every pixel; stamps every tile with `version` (after a restore).
  void RefreshAll(const CoverageMap& map, std::uint64_t version);

  const TileLayout& layout() const { return layout_; }
  /// Tiles whose version is > `version`, in tile id order.
  std::vector<CoverageTile> ChangedSince(std::uint64_t version) const;
  /// @throws swarmtwin::Error (kNotFound) for an id >= tile_count.
  CoverageTile Tile(std::uint32_t tile_id) const;

  static std::uint8_t Quantize(double certainty);

 private:
  std::size_t TileOfPixel(int iu, int iv) const;
  bool RefreshPixel(const CoverageMap& map, int iu, int iv);

  TileLayout layout_;
  bool wraps_u_{false};
  std::vector<std::int64_t> pixel_cell_;   // per raster pixel: cell index, or -1
  std::vector<std::uint8_t> levels_;       // per raster pixel
  std::vector<std::uint64_t> tile_version_;
};

}  // namespace swarmtwin
