#pragma once
/// Box plots as a hand-written SVG 1.1 document (no plotting library): a grid of panels, one row
/// per scenario, laid out like the paper's Fig. 6 — (a) localization error per source, (b) time
/// to find each source and to reach the coverage threshold, (c) time per robot in each control
/// state. Boxes are Tukey's (statistics.hpp): quartile box, median line, whiskers at the most
/// extreme data within 1.5 IQR, outliers as circles; n is written under each box.

#include "services/experiments/campaign.hpp"
#include "services/experiments/statistics.hpp"

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace swarmtwin::experiments {

struct BoxSeries {
  std::string label;
  std::optional<Summary> summary;  ///< none: the box is drawn as "n/a"
};

struct BoxPanel {
  std::string title;
  std::string y_label;
  std::vector<BoxSeries> series;
};

struct BoxPlotRow {
  std::string title;
  std::vector<BoxPanel> panels;
};

/// Writes the document. Text is XML-escaped. The y axis of each panel starts at 0 unless a value
/// is negative, and ends at a nice tick above the largest value shown.
/// @throws swarmtwin::Error (kInvalidArgument) if there are no rows or a row has no panels.
void WriteBoxPlotSvg(std::ostream& out, const std::string& title, const std::vector<BoxPlotRow>& rows);

/// The Fig. 6 panels of a campaign, one row per scenario.
std::vector<BoxPlotRow> Fig6Rows(const CampaignResult& result);

}  // namespace swarmtwin::experiments
