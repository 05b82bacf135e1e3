#pragma once
/// The unrolled coverage surface as a terminal heat map: u runs left to right, v bottom to top,
/// two characters per raster pixel (a terminal cell is about twice as tall as it is wide, so a
/// pixel comes out roughly square). Two styles:
/// - ANSI: each pixel is two spaces on an xterm 256-colour background, a dark-purple -> green ->
///   yellow ramp of 11 steps (certainty 0, 0.1, ..., 1); for a terminal (isatty).
/// - ASCII: each pixel is a shade character from " .:-=+*#%@" (10 equal bins of certainty),
///   doubled; "XX" where there is no cell. Plain text for pipes, files and logs.
/// Rasters wider than the column budget are shown downsampled by an integer factor (the mean of
/// the known pixels of each block). Pure: no DDS, no JSON.

#include "services/coverage/coverage_map.hpp"

#include <string>

namespace swarmtwin::cli {

struct HeatMapOptions {
  bool ansi{false};
  /// Columns the map may use, axis labels included (80: a classic terminal).
  int max_columns{80};
  /// Drawn into the legend (the covered threshold of a cell), if in (0, 1].
  double covered_threshold{0.0};
};

/// The heat map, its axes (metres) and a legend, as lines ending in '\n'.
/// @throws swarmtwin::Error (kInvalidArgument) for an empty raster, a raster whose values do not
/// match nu × nv, or a non-positive pixel size.
std::string RenderHeatMap(const CoverageMap::Raster& raster, const HeatMapOptions& options);

/// The ASCII shade of a certainty in [0, 1] (values outside are clamped).
char AsciiShade(double certainty);
/// The xterm-256 colour index of a certainty in [0, 1] (values outside are clamped).
int AnsiColour(double certainty);

}  // namespace swarmtwin::cli
