#include "clients/cli/surface_svg.hpp"

#include "clients/cli/text_table.hpp"
#include "services/common/error.hpp"
#include "services/common/xml.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace swarmtwin::cli {

namespace {
// Plot scale: the longer side of the patch is 600 px, so a 4 m patch is 150 px per metre.
constexpr double kPlotPx = 600.0;
// Margins: room for the title (top), tick labels and axis names (left, bottom), the legend (right).
constexpr double kLeftPx = 80.0;
constexpr double kTopPx = 60.0;
constexpr double kLegendPx = 250.0;
constexpr double kBottomPx = 70.0;
// Tracks with more points are thinned to about this many (a 4 h mission at one point per 3 s
// gait cycle is 4800 points per robot; more adds file size, not detail, at 150 px per metre).
constexpr std::size_t kMaxTrackPoints = 2500;

// Viridis, 5 stops (0, 0.25, 0.5, 0.75, 1).
constexpr std::array<std::array<double, 3>, 5> kViridis{{
    {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
// Tableau 10: distinct colours for robot tracks.
constexpr std::array<const char*, 10> kTrackColours{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                    "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                    "#bcbd22", "#17becf"};

class Plot {
 public:
  Plot(double u_length_m, double v_length_m)
      : scale_(kPlotPx / std::max(u_length_m, v_length_m)), v_length_m_(v_length_m) {}
  double X(double u_m) const { return kLeftPx + u_m * scale_; }
  double Y(double v_m) const { return kTopPx + (v_length_m_ - v_m) * scale_; }
  double Px(double m) const { return m * scale_; }

 private:
  double scale_;
  double v_length_m_;
};

std::string Num(double x) { return Format("%.2f", x); }
}  // namespace

std::string CertaintyColour(double c) {
  c = std::clamp(std::isfinite(c) ? c : 0.0, 0.0, 1.0);
  const double x = c * static_cast<double>(kViridis.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(x), kViridis.size() - 2);
  const double t = x - static_cast<double>(i);
  std::array<int, 3> rgb{};
  for (std::size_t k = 0; k < 3; ++k) {
    rgb[k] = static_cast<int>(std::lround(kViridis[i][k] * (1.0 - t) + kViridis[i + 1][k] * t));
  }
  return Format("#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
}

std::string SurfaceSvg(const SvgInputs& in) {
  if (!(in.u_length_m > 0.0) || !(in.v_length_m > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                Format("SurfaceSvg: surface of %g m x %g m; expected positive lengths", in.u_length_m,
                       in.v_length_m));
  }
  const Plot plot(in.u_length_m, in.v_length_m);
  const double plot_w = plot.Px(in.u_length_m);
  const double plot_h = plot.Px(in.v_length_m);
  const double width = kLeftPx + plot_w + 30.0 + kLegendPx;
  const double height = kTopPx + plot_h + kBottomPx;
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += Format("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.0f\" height=\"%.0f\" "
              "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n",
              width, height, width, height);
  s += "<title>" + EscapeXml(in.title) + "</title>\n";
  s += "<defs>\n<linearGradient id=\"certainty\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">\n";
  for (int i = 0; i <= 10; ++i) {
    s += Format("<stop offset=\"%.1f\" stop-color=\"%s\"/>\n", i / 10.0, CertaintyColour(i / 10.0).c_str());
  }
  s += "</linearGradient>\n";
  s += "<pattern id=\"hatch\" width=\"8\" height=\"8\" patternUnits=\"userSpaceOnUse\" "
       "patternTransform=\"rotate(45)\"><rect width=\"8\" height=\"8\" fill=\"#9a9a9a\"/>"
       "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"8\" stroke=\"#4d4d4d\" stroke-width=\"3\"/></pattern>\n";
  s += "</defs>\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + Num(kLeftPx) + "\" y=\"28\" font-size=\"16\" font-weight=\"bold\">" +
       EscapeXml(in.title) + "</text>\n";

  // Heat map (never-observed cells are certainty 0; pixels with no cell stay blank).
  s += "<g id=\"coverage\" shape-rendering=\"crispEdges\">\n";
  s += "<rect x=\"" + Num(plot.X(0)) + "\" y=\"" + Num(plot.Y(in.v_length_m)) + "\" width=\"" +
       Num(plot_w) + "\" height=\"" + Num(plot_h) + "\" fill=\"#f4f4f4\"/>\n";
  if (in.raster != nullptr && in.raster->nu > 0 && in.raster->nv > 0) {
    const CoverageMap::Raster& r = *in.raster;
    const double p = plot.Px(r.pixel_m);
    for (int iv = 0; iv < r.nv; ++iv) {
      for (int iu = 0; iu < r.nu; ++iu) {
        const float value = r.values[static_cast<std::size_t>(iv) * static_cast<std::size_t>(r.nu) +
                                     static_cast<std::size_t>(iu)];
        if (value < 0.0f) continue;
        const double u0 = iu * r.pixel_m;
        const double v1 = std::min((iv + 1) * r.pixel_m, in.v_length_m);
        const double w = std::min(p, plot.X(in.u_length_m) - plot.X(u0));
        const double h = std::min(p, plot.Y(iv * r.pixel_m) - plot.Y(v1));
        s += "<rect x=\"" + Num(plot.X(u0)) + "\" y=\"" + Num(plot.Y(v1)) + "\" width=\"" + Num(w) +
             "\" height=\"" + Num(h) + "\" fill=\"" + CertaintyColour(value) + "\"/>\n";
      }
    }
  }
  s += "</g>\n";

  s += "<g id=\"obstacles\">\n";
  for (const RectUv& o : in.obstacles) {
    s += "<rect x=\"" + Num(plot.X(o.u_min_m)) + "\" y=\"" + Num(plot.Y(o.v_max_m)) + "\" width=\"" +
         Num(plot.Px(o.u_max_m - o.u_min_m)) + "\" height=\"" + Num(plot.Px(o.v_max_m - o.v_min_m)) +
         "\" fill=\"url(#hatch)\" stroke=\"black\" stroke-width=\"1\"/>\n";
  }
  s += "</g>\n";

  // Tracks, split where a closed cylinder's seam is crossed.
  s += "<g id=\"tracks\" fill=\"none\" stroke-width=\"1.2\" stroke-opacity=\"0.85\" "
       "stroke-linejoin=\"round\">\n";
  if (in.robots != nullptr) {
    for (std::size_t r = 0; r < in.robots->size(); ++r) {
      const SimRobot& robot = (*in.robots)[r];
      if (robot.track.empty()) continue;
      const char* colour = kTrackColours[r % kTrackColours.size()];
      const std::size_t every = std::max<std::size_t>(1, robot.track.size() / kMaxTrackPoints);
      std::string points;
      std::optional<Uv> last;
      auto flush = [&] {
        if (!points.empty()) {
          s += Format("<polyline stroke=\"%s\" points=\"%s\"/>\n", colour, points.c_str());
        }
        points.clear();
      };
      for (std::size_t i = 0; i < robot.track.size(); ++i) {
        if (i % every != 0 && i + 1 != robot.track.size()) continue;
        const Uv& uv = robot.track[i].uv_S;
        if (last && in.wraps_u && std::abs(uv.x() - last->x()) > in.u_length_m / 2.0) flush();
        points += (points.empty() ? "" : " ") + Num(plot.X(uv.x())) + "," + Num(plot.Y(uv.y()));
        last = uv;
      }
      flush();
      const Uv& start = robot.track.front().uv_S;
      s += Format("<circle cx=\"%s\" cy=\"%s\" r=\"3\" fill=\"%s\" stroke=\"white\" stroke-width=\"0.8\"/>\n",
                  Num(plot.X(start.x())).c_str(), Num(plot.Y(start.y())).c_str(), colour);
    }
  }
  s += "</g>\n";

  // Sources: true = black ring with a cross; found = red diamond, joined to its true source.
  s += "<g id=\"sources\">\n";
  for (const SvgFoundSource& f : in.found) {
    if (f.truth_index && *f.truth_index < in.truth_uv_S.size()) {
      const Uv& t = in.truth_uv_S[*f.truth_index];
      s += "<line x1=\"" + Num(plot.X(t.x())) + "\" y1=\"" + Num(plot.Y(t.y())) + "\" x2=\"" +
           Num(plot.X(f.uv_S.x())) + "\" y2=\"" + Num(plot.Y(f.uv_S.y())) +
           "\" stroke=\"#d00000\" stroke-width=\"1\" stroke-dasharray=\"3,2\"/>\n";
    }
  }
  for (std::size_t i = 0; i < in.truth_uv_S.size(); ++i) {
    const double x = plot.X(in.truth_uv_S[i].x());
    const double y = plot.Y(in.truth_uv_S[i].y());
    s += "<circle cx=\"" + Num(x) + "\" cy=\"" + Num(y) +
         "\" r=\"8\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n";
    s += "<path d=\"M " + Num(x - 5) + " " + Num(y) + " H " + Num(x + 5) + " M " + Num(x) + " " +
         Num(y - 5) + " V " + Num(y + 5) + "\" stroke=\"black\" stroke-width=\"1.5\"/>\n";
    s += "<text x=\"" + Num(x + 10) + "\" y=\"" + Num(y - 10) +
         "\" font-weight=\"bold\" stroke=\"white\" stroke-width=\"3\" paint-order=\"stroke\">S" +
         std::to_string(i + 1) + "</text>\n";
  }
  for (const SvgFoundSource& f : in.found) {
    const double x = plot.X(f.uv_S.x());
    const double y = plot.Y(f.uv_S.y());
    s += "<path d=\"M " + Num(x) + " " + Num(y - 6) + " L " + Num(x + 6) + " " + Num(y) + " L " +
         Num(x) + " " + Num(y + 6) + " L " + Num(x - 6) + " " + Num(y) + " Z\" fill=\"" +
         (f.truth_index ? "#d00000" : "white") + "\" stroke=\"#d00000\" stroke-width=\"1.5\">" +
         "<title>source " + std::to_string(f.source_id) + Format(" at (%.2f, %.2f)", f.uv_S.x(), f.uv_S.y()) +
         "</title></path>\n";
  }
  s += "</g>\n";

  // Frame and axes in metres, ticks every 0.5 m.
  s += "<g id=\"axes\" stroke=\"black\">\n";
  s += "<rect x=\"" + Num(plot.X(0)) + "\" y=\"" + Num(plot.Y(in.v_length_m)) + "\" width=\"" +
       Num(plot_w) + "\" height=\"" + Num(plot_h) + "\" fill=\"none\" stroke-width=\"1\"/>\n";
  const double tick_m = std::max(in.u_length_m, in.v_length_m) > 10.0 ? 2.0 : 0.5;
  for (double u = 0.0; u <= in.u_length_m + 1e-9; u += tick_m) {
    s += "<line x1=\"" + Num(plot.X(u)) + "\" y1=\"" + Num(plot.Y(0)) + "\" x2=\"" + Num(plot.X(u)) +
         "\" y2=\"" + Num(plot.Y(0) + 6) + "\"/>\n";
    s += "<text x=\"" + Num(plot.X(u)) + "\" y=\"" + Num(plot.Y(0) + 20) +
         "\" text-anchor=\"middle\" stroke=\"none\">" + Format("%g", u) + "</text>\n";
  }
  for (double v = 0.0; v <= in.v_length_m + 1e-9; v += tick_m) {
    s += "<line x1=\"" + Num(plot.X(0) - 6) + "\" y1=\"" + Num(plot.Y(v)) + "\" x2=\"" + Num(plot.X(0)) +
         "\" y2=\"" + Num(plot.Y(v)) + "\"/>\n";
    s += "<text x=\"" + Num(plot.X(0) - 10) + "\" y=\"" + Num(plot.Y(v) + 4) +
         "\" text-anchor=\"end\" stroke=\"none\">" + Format("%g", v) + "</text>\n";
  }
  s += "<text x=\"" + Num(plot.X(in.u_length_m / 2)) + "\" y=\"" + Num(plot.Y(0) + 45) +
       "\" text-anchor=\"middle\" stroke=\"none\">u (m): arc length around the cylinder</text>\n";
  s += "<text transform=\"translate(" + Num(kLeftPx - 50) + "," + Num(plot.Y(in.v_length_m / 2)) +
       ") rotate(-90)\" text-anchor=\"middle\" stroke=\"none\">v (m): axial position</text>\n";
  s += "</g>\n";

  // Legend: colour bar, symbols, robots.
  const double lx = kLeftPx + plot_w + 40.0;
  double ly = kTopPx;
  s += "<g id=\"legend\">\n";
  s += "<text x=\"" + Num(lx) + "\" y=\"" + Num(ly + 4) + "\" font-weight=\"bold\">coverage certainty</text>\n";
  const double bar_h = 160.0;
  const double bar_top = ly + 16.0;
  s += "<rect x=\"" + Num(lx) + "\" y=\"" + Num(bar_top) + "\" width=\"20\" height=\"" + Num(bar_h) +
       "\" fill=\"url(#certainty)\" stroke=\"black\"/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double y = bar_top + bar_h * (1.0 - i / 4.0);
    s += "<text x=\"" + Num(lx + 26) + "\" y=\"" + Num(y + 4) + "\">" + Format("%.2f", i / 4.0) + "</text>\n";
  }
  if (in.covered_threshold > 0.0 && in.covered_threshold <= 1.0) {
    const double y = bar_top + bar_h * (1.0 - in.covered_threshold);
    s += "<line x1=\"" + Num(lx - 4) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(lx + 24) + "\" y2=\"" + Num(y) +
         "\" stroke=\"white\" stroke-width=\"2\"/>\n";
    s += "<text x=\"" + Num(lx + 66) + "\" y=\"" + Num(y + 4) + "\">covered</text>\n";
  }
  ly = bar_top + bar_h + 30.0;
  s += "<circle cx=\"" + Num(lx + 10) + "\" cy=\"" + Num(ly) + "\" r=\"8\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n";
  s += "<text x=\"" + Num(lx + 26) + "\" y=\"" + Num(ly + 4) + "\">true source (scenario)</text>\n";
  ly += 24.0;
  s += "<path d=\"M " + Num(lx + 10) + " " + Num(ly - 6) + " L " + Num(lx + 16) + " " + Num(ly) + " L " +
       Num(lx + 10) + " " + Num(ly + 6) + " L " + Num(lx + 4) + " " + Num(ly) +
       " Z\" fill=\"#d00000\" stroke=\"#d00000\"/>\n";
  s += "<text x=\"" + Num(lx + 26) + "\" y=\"" + Num(ly + 4) + "\">found source (twin)</text>\n";
  ly += 24.0;
  s += "<path d=\"M " + Num(lx + 10) + " " + Num(ly - 6) + " L " + Num(lx + 16) + " " + Num(ly) + " L " +
       Num(lx + 10) + " " + Num(ly + 6) + " L " + Num(lx + 4) + " " + Num(ly) +
       " Z\" fill=\"white\" stroke=\"#d00000\" stroke-width=\"1.5\"/>\n";
  s += "<text x=\"" + Num(lx + 26) + "\" y=\"" + Num(ly + 4) + "\">found, near no true source</text>\n";
  ly += 24.0;
  s += "<rect x=\"" + Num(lx) + "\" y=\"" + Num(ly - 8) + "\" width=\"20\" height=\"16\" fill=\"url(#hatch)\" stroke=\"black\"/>\n";
  s += "<text x=\"" + Num(lx + 26) + "\" y=\"" + Num(ly + 4) + "\">obstacle</text>\n";
  if (in.robots != nullptr && !in.robots->empty()) {
    ly += 30.0;
    s += "<text x=\"" + Num(lx) + "\" y=\"" + Num(ly) + "\" font-weight=\"bold\">robot tracks (dot = start)</text>\n";
    constexpr std::size_t kListed = 12;
    for (std::size_t r = 0; r < std::min(kListed, in.robots->size()); ++r) {
      ly += 18.0;
      s += Format("<line x1=\"%s\" y1=\"%s\" x2=\"%s\" y2=\"%s\" stroke=\"%s\" stroke-width=\"2\"/>\n",
                  Num(lx).c_str(), Num(ly - 4).c_str(), Num(lx + 20).c_str(), Num(ly - 4).c_str(),
                  kTrackColours[r % kTrackColours.size()]);
      s += "<text x=\"" + Num(lx + 26) + "\" y=\"" + Num(ly) + "\">robot " +
           std::to_string((*in.robots)[r].robot_id) + "</text>\n";
    }
    if (in.robots->size() > kListed) {
      ly += 18.0;
      s += "<text x=\"" + Num(lx + 26) + "\" y=\"" + Num(ly) + "\">and " +
           std::to_string(in.robots->size() - kListed) + " more</text>\n";
    }
  }
  s += "</g>\n</svg>\n";
  return s;
}

}  // namespace swarmtwin::cli
