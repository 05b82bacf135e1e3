#include "clients/cli/tile_check.hpp"

#include "services/common/format.hpp"

#include <cmath>

namespace swarmtwin::cli {

std::optional<std::string> TileError(const msg::CoverageTile& t, const std::optional<msg::CoverageTile>& first) {
  const std::string name = "tile " + std::to_string(t.tile_id()) + ": ";
  if (t.cells_u() < 1 || t.cells_u() > kMaxTileCells || t.cells_v() != t.cells_u()) {
    return name + "cells_u x cells_v = " + std::to_string(t.cells_u()) + " x " + std::to_string(t.cells_v()) +
           "; expected n x n with n in [1, " + std::to_string(kMaxTileCells) + "]";
  }
  if (t.tile_u() >= kMaxTilesPerSide || t.tile_v() >= kMaxTilesPerSide) {
    return name + "tile (u, v) = (" + std::to_string(t.tile_u()) + ", " + std::to_string(t.tile_v()) +
           ") is outside [0, " + std::to_string(kMaxTilesPerSide - 1) + "]";
  }
  const std::size_t cells = static_cast<std::size_t>(t.cells_u()) * t.cells_v();
  if (t.certainty().size() != cells) {
    return name + std::to_string(t.certainty().size()) + " certainty levels; expected cells_u x cells_v = " +
           std::to_string(cells);
  }
  if (!std::isfinite(t.cell_m()) || t.cell_m() <= 0.0) {
    return name + "cell_m = " + FormatNumber(t.cell_m()) + "; expected a finite edge > 0 m";
  }
  if (first && (t.cells_u() != first->cells_u() || t.cell_m() != first->cell_m())) {
    return name + "layout " + std::to_string(t.cells_u()) + " cells of " + FormatNumber(t.cell_m()) +
           " m differs from the other tiles' " + std::to_string(first->cells_u()) + " cells of " +
           FormatNumber(first->cell_m()) + " m";
  }
  return std::nullopt;
}

}  // namespace swarmtwin::cli
