#pragma once
/// The unrolled surface as an SVG picture: the coverage certainty heat map, obstacles, the robots'
/// tracks, true sources against found sources, a legend and axes in metres. u runs right, v up.
/// Written by hand as plain SVG 1.1 (valid XML: every text is escaped). Pure: no DDS, no JSON.

#include "services/coverage/coverage_map.hpp"
#include "services/sim/sim_result.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin::cli {

struct SvgFoundSource {
  std::uint32_t source_id{0};
  Uv uv_S{Uv::Zero()};
  std::optional<std::size_t> truth_index;  ///< the true source it localizes, if any
};

struct SvgInputs {
  std::string title;
  double u_length_m{0.0};
  double v_length_m{0.0};
  bool wraps_u{false};  ///< tracks crossing the seam are split there
  std::vector<RectUv> obstacles;
  const CoverageMap::Raster* raster{nullptr};  ///< optional heat map
  const std::vector<SimRobot>* robots{nullptr};  ///< optional tracks
  std::vector<Uv> truth_uv_S;
  std::vector<SvgFoundSource> found;
  /// Certainty at which a cell counts as covered: marked on the colour bar if in (0, 1].
  double covered_threshold{0.0};
};

/// The SVG document. @throws swarmtwin::Error (kInvalidArgument) for non-positive lengths.
std::string SurfaceSvg(const SvgInputs& inputs);

/// "#rrggbb" of the certainty colour map (a viridis-like ramp) at c in [0, 1], clamped.
std::string CertaintyColour(double c);

}  // namespace swarmtwin::cli
