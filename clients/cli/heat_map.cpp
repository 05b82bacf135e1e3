#include "clients/cli/heat_map.hpp"

#include "clients/cli/text_table.hpp"
#include "services/common/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace swarmtwin::cli {

namespace {
constexpr std::string_view kShades = " .:-=+*#%@";
// Dark purple -> teal -> green -> yellow in the xterm 6x6x6 cube, 11 steps for certainty
// 0, 0.1, ..., 1: dark means uncovered, bright means covered, readable on dark and light themes.
constexpr std::array<int, 11> kRamp{53, 54, 60, 24, 30, 36, 35, 71, 113, 149, 226};
// Light grey: obstacles and points of the raster with no cell.
constexpr int kNoCellColour = 250;
// Width of the v-axis labels on the left ("  3.5 |").
constexpr int kLabelWidth = 7;

double Clamp01(double c) { return std::clamp(std::isfinite(c) ? c : 0.0, 0.0, 1.0); }

std::string Background(int colour) { return "\x1b[48;5;" + std::to_string(colour) + "m"; }
const char* kReset = "\x1b[0m";

// Mean of the known pixels of block (bu, bv) of size f x f; -1 if none is known.
double BlockValue(const CoverageMap::Raster& r, int bu, int bv, int f) {
  double sum = 0.0;
  int n = 0;
  for (int iv = bv * f; iv < std::min(r.nv, (bv + 1) * f); ++iv) {
    for (int iu = bu * f; iu < std::min(r.nu, (bu + 1) * f); ++iu) {
      const float value = r.values[static_cast<std::size_t>(iv) * static_cast<std::size_t>(r.nu) +
                                   static_cast<std::size_t>(iu)];
      if (value >= 0.0f) {
        sum += value;
        ++n;
      }
    }
  }
  return n > 0 ? sum / n : -1.0;
}

std::string Pixel(double value, bool ansi) {
  if (ansi) {
    return Background(value < 0.0 ? kNoCellColour : AnsiColour(value)) + "  ";
  }
  if (value < 0.0) return "XX";
  return std::string(2, AsciiShade(value));
}
}  // namespace

char AsciiShade(double certainty) {
  const auto bin = std::min<std::size_t>(kShades.size() - 1,
                                         static_cast<std::size_t>(Clamp01(certainty) * 10.0));
  return kShades[bin];
}

int AnsiColour(double certainty) {
  return kRamp[static_cast<std::size_t>(std::lround(Clamp01(certainty) * 10.0))];
}

std::string RenderHeatMap(const CoverageMap::Raster& r, const HeatMapOptions& options) {
  if (r.nu <= 0 || r.nv <= 0 ||
      r.values.size() != static_cast<std::size_t>(r.nu) * static_cast<std::size_t>(r.nv)) {
    throw Error(ErrorCode::kInvalidArgument,
                Format("RenderHeatMap: raster of %d x %d pixels holds %zu values; expected a "
                       "non-empty raster with nu * nv values", r.nu, r.nv, r.values.size()));
  }
  if (!(r.pixel_m > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                Format("RenderHeatMap: pixel_m = %g; expected > 0", r.pixel_m));
  }
  const int budget = std::max(options.max_columns - kLabelWidth - 1, 2);
  const int factor = std::max(1, (2 * r.nu + budget - 1) / budget);
  const int cols = (r.nu + factor - 1) / factor;
  const int rows = (r.nv + factor - 1) / factor;
  const double block_m = r.pixel_m * factor;

  std::string out;
  // Label the rows that hold a multiple of 0.5 m of v with that value.
  for (int row = rows - 1; row >= 0; --row) {
    const double v0_m = row * block_m;
    const double mark_m = std::max(0.0, std::ceil(v0_m / 0.5 - 1e-9) * 0.5);  // no "-0.00"
    out += mark_m < v0_m + block_m - 1e-9 ? Format("%5.2f |", mark_m) : std::string(kLabelWidth - 1, ' ') + "|";
    for (int col = 0; col < cols; ++col) out += Pixel(BlockValue(r, col, row, factor), options.ansi);
    if (options.ansi) out += kReset;
    out += '\n';
  }
  // u axis: a rule with a tick every metre, labels under the ticks.
  std::string rule(static_cast<std::size_t>(2 * cols), '-');
  std::string labels(static_cast<std::size_t>(2 * cols + 8), ' ');
  const double u_length_m = r.nu * r.pixel_m;
  for (int metre = 0; metre <= static_cast<int>(u_length_m + 1e-9); ++metre) {
    const auto at = static_cast<std::size_t>(std::lround(2.0 * metre / block_m));
    if (metre > 0 && at < rule.size()) rule[at] = '+';  // the corner marks u = 0
    const std::string text = std::to_string(metre);
    if (at + text.size() <= labels.size()) labels.replace(at, text.size(), text);
  }
  out += std::string(kLabelWidth - 1, ' ') + "+" + rule + "\n";
  labels.erase(labels.find_last_not_of(' ') + 1);
  out += std::string(kLabelWidth, ' ') + labels + "  u (m)\n";
  out += Format("v (m) up, u (m) right; %.3g m per %s", block_m, factor > 1 ? "block (downsampled)" : "pixel");
  out += ".\n";
  // Legend.
  if (options.ansi) {
    out += "certainty 0 ";
    for (std::size_t i = 0; i < kRamp.size(); ++i) out += Background(kRamp[i]) + "  ";
    out += std::string(kReset) + " 1    " + Background(kNoCellColour) + "  " + kReset +
           " obstacle / no cell";
  } else {
    out += "certainty:";
    for (std::size_t i = 0; i < kShades.size(); ++i) {
      out += Format(" '%c'%s%.1f", kShades[i], i == 0 ? "<" : ">=", i == 0 ? 0.1 : 0.1 * static_cast<double>(i));
    }
    out += "; XX obstacle / no cell";
  }
  if (options.covered_threshold > 0.0 && options.covered_threshold <= 1.0) {
    out += Format("; a cell is covered at >= %.2f", options.covered_threshold);
  }
  out += '\n';
  return out;
}

}  // namespace swarmtwin::cli
