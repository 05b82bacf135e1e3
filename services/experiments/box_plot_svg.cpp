#include "services/experiments/box_plot_svg.hpp"

#include "services/common/error.hpp"
#include "services/common/xml.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>

namespace swarmtwin::experiments {
namespace {

// Layout in SVG user units (pixels): panels of 400 x 300 with room for the axis labels.
constexpr double kPanelWidth = 400.0;
constexpr double kPanelHeight = 300.0;
constexpr double kRowTitleHeight = 28.0;
constexpr double kDocTitleHeight = 36.0;
constexpr double kPlotLeft = 64.0;    // room for tick labels and the y label
constexpr double kPlotRight = 12.0;
constexpr double kPlotTop = 30.0;     // room for the panel title
constexpr double kPlotBottom = 44.0;  // room for category labels and n
// A colour-blind-safe qualitative palette (Okabe & Ito).
constexpr std::array<const char*, 7> kColors{"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                             "#56B4E9", "#D55E00", "#F0E442"};

std::string F(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", value);
  return buffer;
}

std::string TickLabel(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

void Text(std::ostream& out, double x, double y, const std::string& text, const char* anchor,
          double size, const std::string& extra = "") {
  out << "<text x=\"" << F(x) << "\" y=\"" << F(y) << "\" text-anchor=\"" << anchor
      << "\" font-size=\"" << F(size) << "\"" << extra << ">" << EscapeXml(text) << "</text>\n";
}

void Line(std::ostream& out, double x1, double y1, double x2, double y2, const char* stroke,
          double width) {
  out << "<line x1=\"" << F(x1) << "\" y1=\"" << F(y1) << "\" x2=\"" << F(x2) << "\" y2=\"" << F(y2)
      << "\" stroke=\"" << stroke << "\" stroke-width=\"" << F(width) << "\"/>\n";
}

void Panel(std::ostream& out, const BoxPanel& panel, double x0, double y0) {
  const double left = x0 + kPlotLeft;
  const double right = x0 + kPanelWidth - kPlotRight;
  const double top = y0 + kPlotTop;
  const double bottom = y0 + kPanelHeight - kPlotBottom;
  Text(out, (left + right) / 2.0, y0 + 18.0, panel.title, "middle", 14.0, " font-weight=\"bold\"");

  double low = 0.0;
  double high = -std::numeric_limits<double>::infinity();
  for (const BoxSeries& s : panel.series) {
    if (!s.summary) continue;
    low = std::min(low, s.summary->min);
    high = std::max(high, s.summary->max);
  }
  if (!(high > low)) high = low + 1.0;
  const std::vector<double> ticks = NiceTicks(low, high, 6);
  const double axis_low = ticks.front();
  const double axis_high = ticks.back();
  const auto y_of = [&](double v) { return bottom - (v - axis_low) / (axis_high - axis_low) * (bottom - top); };

  out << "<rect x=\"" << F(left) << "\" y=\"" << F(top) << "\" width=\"" << F(right - left)
      << "\" height=\"" << F(bottom - top) << "\" fill=\"#ffffff\" stroke=\"#333333\"/>\n";
  for (double t : ticks) {
    const double y = y_of(t);
    Line(out, left, y, right, y, "#e5e5e5", 1.0);
    Line(out, left - 4.0, y, left, y, "#333333", 1.0);
    Text(out, left - 6.0, y + 4.0, TickLabel(t), "end", 11.0);
  }
  const double label_x = x0 + 14.0;
  const double label_y = (top + bottom) / 2.0;
  out << "<text x=\"" << F(label_x) << "\" y=\"" << F(label_y)
      << "\" text-anchor=\"middle\" font-size=\"12.00\" transform=\"rotate(-90 " << F(label_x) << " "
      << F(label_y) << ")\">" << EscapeXml(panel.y_label) << "</text>\n";

  const double slot = (right - left) / static_cast<double>(std::max<std::size_t>(1, panel.series.size()));
  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    const BoxSeries& series = panel.series[i];
    const double cx = left + slot * (static_cast<double>(i) + 0.5);
    const double half = std::min(slot * 0.3, 28.0);
    Text(out, cx, bottom + 16.0, series.label, "middle", 11.0);
    const std::size_t n = series.summary ? series.summary->count : 0;
    Text(out, cx, bottom + 31.0, "n=" + std::to_string(n), "middle", 10.0, " fill=\"#666666\"");
    if (!series.summary) {
      Text(out, cx, (top + bottom) / 2.0, "n/a", "middle", 11.0, " fill=\"#999999\"");
      continue;
    }
    const Summary& s = *series.summary;
    const char* color = kColors[i % kColors.size()];
    Line(out, cx, y_of(s.whisker_high), cx, y_of(s.q3), "#333333", 1.2);
    Line(out, cx, y_of(s.q1), cx, y_of(s.whisker_low), "#333333", 1.2);
    Line(out, cx - half / 2.0, y_of(s.whisker_high), cx + half / 2.0, y_of(s.whisker_high), "#333333", 1.2);
    Line(out, cx - half / 2.0, y_of(s.whisker_low), cx + half / 2.0, y_of(s.whisker_low), "#333333", 1.2);
    const double box_top = y_of(s.q3);
    const double box_height = std::max(1.0, y_of(s.q1) - box_top);
    out << "<rect x=\"" << F(cx - half) << "\" y=\"" << F(box_top) << "\" width=\"" << F(2.0 * half)
        << "\" height=\"" << F(box_height) << "\" fill=\"" << color
        << "\" fill-opacity=\"0.55\" stroke=\"#333333\" stroke-width=\"1.2\"/>\n";
    Line(out, cx - half, y_of(s.median), cx + half, y_of(s.median), "#000000", 2.4);
    for (double v : s.outliers) {
      out << "<circle cx=\"" << F(cx) << "\" cy=\"" << F(y_of(v))
          << "\" r=\"3.00\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1.2\"/>\n";
    }
  }
}

}  // namespace

void WriteBoxPlotSvg(std::ostream& out, const std::string& title, const std::vector<BoxPlotRow>& rows) {
  if (rows.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "WriteBoxPlotSvg: no rows; expected at least one");
  }
  std::size_t columns = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].panels.empty()) {
      throw Error(ErrorCode::kInvalidArgument,
                  "WriteBoxPlotSvg: row " + std::to_string(r) + " ('" + rows[r].title +
                      "') has no panels; expected at least one");
    }
    columns = std::max(columns, rows[r].panels.size());
  }
  const double width = kPanelWidth * static_cast<double>(columns);
  const double row_height = kRowTitleHeight + kPanelHeight;
  const double height = kDocTitleHeight + row_height * static_cast<double>(rows.size());
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << F(width)
      << "\" height=\"" << F(height) << "\" viewBox=\"0 0 " << F(width) << " " << F(height)
      << "\" font-family=\"Helvetica, Arial, sans-serif\">\n";
  out << "<title>" << EscapeXml(title) << "</title>\n";
  out << "<rect x=\"0\" y=\"0\" width=\"" << F(width) << "\" height=\"" << F(height) << "\" fill=\"#fafafa\"/>\n";
  Text(out, width / 2.0, 24.0, title, "middle", 16.0, " font-weight=\"bold\"");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = kDocTitleHeight + row_height * static_cast<double>(r);
    Text(out, 12.0, y + 20.0, rows[r].title, "start", 14.0, " font-weight=\"bold\"");
    for (std::size_t c = 0; c < rows[r].panels.size(); ++c) {
      Panel(out, rows[r].panels[c], kPanelWidth * static_cast<double>(c), y + kRowTitleHeight);
    }
  }
  out << "</svg>\n";
}

std::vector<BoxPlotRow> Fig6Rows(const CampaignResult& result) {
  std::vector<BoxPlotRow> rows;
  for (const ScenarioCampaign& campaign : result.scenarios) {
    const ScenarioSummary& s = campaign.summary;
    BoxPlotRow row;
    row.title = s.scenario + " (" + std::to_string(s.trials) + " trials, " + std::to_string(s.robots) +
                " robots)";
    BoxPanel error{"Localization error", "error [m]", {}};
    BoxPanel time{"Time to find source / coverage", "mission time [s]", {}};
    for (std::size_t k = 0; k < s.truth_uv_S.size(); ++k) {
      error.series.push_back({"S" + std::to_string(k + 1), s.error_m[k]});
      time.series.push_back({"S" + std::to_string(k + 1), s.time_found_s[k]});
    }
    time.series.push_back({"Cov.", s.time_to_threshold_s});
    BoxPanel states{"Time in control state", "seconds per robot [s]", {}};
    for (std::size_t k = 0; k < kReportedStates.size(); ++k) {
      states.series.push_back({std::string(ToString(kReportedStates[k])), s.seconds_in_state[k]});
    }
    row.panels = {error, time, states};
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace swarmtwin::experiments
