#include "clients/cli/tile_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmtwin::cli {
namespace {

msg::CoverageTile GoodTile(std::uint32_t id = 4) {
  msg::CoverageTile t;
  t.tile_id(id);
  t.tile_u(1);
  t.tile_v(1);
  t.cells_u(16);
  t.cells_v(16);
  t.cell_m(0.1);
  t.certainty(std::vector<std::uint8_t>(256, 0));
  return t;
}

TEST(TileCheckTest, AcceptsTheTwinsLayout) { EXPECT_EQ(TileError(GoodTile(), std::nullopt), std::nullopt); }

TEST(TileCheckTest, RejectsAForgedTileIndexBeforeAnythingIsSized) {
  msg::CoverageTile t = GoodTile();
  t.tile_u(65535);
  EXPECT_EQ(TileError(t, std::nullopt), "tile 4: tile (u, v) = (65535, 1) is outside [0, 255]");
}

TEST(TileCheckTest, RejectsCellCountsOverTheWireBound) {
  msg::CoverageTile t = GoodTile();
  t.cells_u(65535);
  t.cells_v(65535);
  EXPECT_EQ(TileError(t, std::nullopt),
            "tile 4: cells_u x cells_v = 65535 x 65535; expected n x n with n in [1, 16]");
}

TEST(TileCheckTest, RejectsLevelsThatDoNotFillTheTile) {
  msg::CoverageTile t = GoodTile();
  t.certainty(std::vector<std::uint8_t>(10, 0));
  EXPECT_EQ(TileError(t, std::nullopt), "tile 4: 10 certainty levels; expected cells_u x cells_v = 256");
}

TEST(TileCheckTest, RejectsANonFiniteCellEdge) {
  msg::CoverageTile t = GoodTile();
  t.cell_m(std::nan(""));
  EXPECT_EQ(TileError(t, std::nullopt), "tile 4: cell_m = nan; expected a finite edge > 0 m");
}

TEST(TileCheckTest, RejectsATileWhoseLayoutDiffersFromTheFirst) {
  msg::CoverageTile t = GoodTile(5);
  t.cells_u(8);
  t.cells_v(8);
  t.certainty(std::vector<std::uint8_t>(64, 0));
  EXPECT_EQ(TileError(t, GoodTile()),
            "tile 5: layout 8 cells of 0.1 m differs from the other tiles' 16 cells of 0.1 m");
}

}  // namespace
}  // namespace swarmtwin::cli
