#include "services/common/xml.hpp"
#include "services/experiments/box_plot_svg.hpp"
#include "services/experiments/dds_check.hpp"
#include "services/experiments/report.hpp"

#include "tests/unit/services/experiments/test_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

namespace swarmtwin::experiments {
namespace {

using test_helpers::ThrownMessage;

TrialMetrics Trial(std::uint64_t seed, bool second_found, std::optional<double> threshold_s) {
  TrialMetrics t;
  t.scenario = "unit";
  t.seed = seed;
  t.robots = 1;
  t.ticks = 10;
  t.end_time_s = 30.0;
  t.time_to_threshold_s = threshold_s;
  t.coverage_lower_bound_s = 10.0;
  if (threshold_s) t.threshold_to_bound_ratio = *threshold_s / 10.0;
  t.sources = {SourceMetrics{Uv(1.0, 1.0), true, 0.125, 12.0},
               SourceMetrics{Uv(3.0, 3.0), second_found, 0.25, 24.0}};
  t.robot_seconds = {{1.0, 2.0, 3.0, 4.0, 5.0}};
  return t;
}

CampaignResult Result() {
  CampaignResult result;
  ScenarioCampaign campaign;
  campaign.path = "unit.json";
  campaign.trials = {Trial(1, true, 27.0), Trial(2, false, std::nullopt)};
  campaign.summary = SummarizeScenario(campaign.trials, CoverageBound{0.8, 1.0, 1, 0.1, 0.1});
  result.scenarios.push_back(campaign);
  return result;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(TrialsCsv, HasAHeaderAndOneRowPerTrialWithEmptyCellsForMissingValues) {
  std::ostringstream out;
  WriteTrialsCsv(out, Result());
  const auto lines = Lines(out.str());
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("scenario,seed,robots,ticks,end_time_s,", 0), 0u);
  EXPECT_NE(lines[0].find("source2_found,source2_error_m,source2_time_found_s,source2_own_peak,seconds_CA,"),
            std::string::npos);
  EXPECT_NE(lines[0].find(",unmatched_declarations,refinements,source1_found,"), std::string::npos);
  EXPECT_EQ(lines[1], "unit,1,1,10,30,0,27,10,2.7,0,1,1,0,0,1,0,0,0,1,0.125,12,1,1,0.25,24,1,1,2,3,4,5");
  EXPECT_EQ(lines[2], "unit,2,1,10,30,0,,10,,0,0,0,0,0,1,0,0,0,1,0.125,12,1,0,,,1,1,2,3,4,5");
}

TEST(StrategySummary, CountsTheSourcesWithoutAPeakOfTheirOwnApart) {
  CampaignResult result = Result();
  result.scenarios[0].summary.scenario = "unit/sweep";
  // Trial 2 missed its second source, which has no peak of its own; trial 1 found both.
  result.scenarios[0].trials[1].sources[1].own_peak = false;
  result.scenarios[0].trials[1].unmatched_declarations = 1;
  char buffer[2048] = {};
  std::FILE* out = fmemopen(buffer, sizeof buffer - 1, "w");
  ASSERT_NE(out, nullptr);
  PrintStrategySummary(out, result);
  std::fclose(out);
  const auto lines = Lines(buffer);
  ASSERT_EQ(lines.size(), 4u) << buffer;
  EXPECT_NE(lines[1].find("| missed of those without a peak of their own |"), std::string::npos);
  // 2 trials, 1 with every source found, 1 of 4 sources missed, 1 of 1 merged source missed; the
  // one trial whose sources all have their own peak found both and declared nothing false.
  EXPECT_EQ(lines[3], "| sweep | 1 | 2 | 50.0 % | 1 of 4 | 1 of 1 | 1: 100.0 %, 0.000 | 0.500 | 50.0 % | 0 | 2.70x |");
}

TEST(SummaryCsv, WritesCountZeroForAMetricNoTrialProduced) {
  CampaignResult result = Result();
  result.scenarios[0].trials = {Trial(2, false, std::nullopt)};
  result.scenarios[0].summary = SummarizeScenario(result.scenarios[0].trials, CoverageBound{0.8, 1.0, 1, 0.1, 0.1});
  std::ostringstream out;
  WriteSummaryCsv(out, result);
  EXPECT_NE(out.str().find("\nunit,time_to_threshold_s,0,,,,,,\n"), std::string::npos);
  EXPECT_NE(out.str().find("\nunit,error_m_S1,1,0.125,0.125,0.125,0.125,0.125,0.125\n"), std::string::npos);
}

TEST(CampaignJson, HoldsTheSuccessRatesAndEveryTrial) {
  const nlohmann::json j = ToJson(Result(), CampaignOptions{});
  const nlohmann::json& s = j.at("scenarios").at(0);
  EXPECT_EQ(s.at("success").at("all_sources_found").at("successes"), 1);
  EXPECT_EQ(s.at("success").at("threshold_reached").at("trials"), 2);
  EXPECT_EQ(s.at("trial_results").size(), 2u);
  EXPECT_TRUE(s.at("trial_results").at(1).at("time_to_threshold_s").is_null());
  EXPECT_DOUBLE_EQ(s.at("coverage_lower_bound").at("seconds").get<double>(), 0.8 / 0.01);
}

TEST(Headline, NamesTheSeedsOfTrialsWithAStuckRobotOrAFalseDeclaration) {
  CampaignResult result = Result();
  ScenarioCampaign& campaign = result.scenarios[0];
  campaign.trials[0].stuck_robots = 1;
  campaign.trials[0].longest_still_ticks = 25;
  campaign.trials[1].unmatched_declarations = 1;
  campaign.summary = SummarizeScenario(campaign.trials, CoverageBound{0.8, 1.0, 1, 0.1, 0.1});
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  PrintHeadline(file, result);
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text.push_back(static_cast<char>(c));
  std::fclose(file);
  // Errors 0.125, 0.25 and 0.125 found; CA is 1 of 15 robot seconds; only seed 1 reached the
  // threshold (27 s against a 10 s bound).
  EXPECT_NE(text.find("| unit | 1/2 | 1 (seeds 1), longest still run 25 ticks | 1 (seeds 2) | 2.70x | "
                      "0.167 | 7 % |"),
            std::string::npos)
      << text;
}

TEST(EscapeXml, ReplacesTheFiveSpecialCharactersAndDropsControlCharacters) {
  EXPECT_EQ(swarmtwin::EscapeXml("a<b & \"c\" > 'd'"), "a&lt;b &amp; &quot;c&quot; &gt; &apos;d&apos;");
  EXPECT_EQ(swarmtwin::EscapeXml("a\x01" "b\tc\n"), "ab\tc\n");
}

TEST(BoxPlotSvg, IsOneSvgDocumentWithABoxPerSeriesThatHasData) {
  std::ostringstream out;
  WriteBoxPlotSvg(out, "t <1>", Fig6Rows(Result()));
  const std::string svg = out.str();
  EXPECT_EQ(svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_NE(svg.find("<title>t &lt;1&gt;</title>"), std::string::npos);
  // Boxes (fill-opacity marks a box): S1, S2 errors; S1, S2, Cov. times; 5 states.
  std::size_t boxes = 0;
  for (std::size_t at = svg.find("fill-opacity"); at != std::string::npos; at = svg.find("fill-opacity", at + 1)) ++boxes;
  EXPECT_EQ(boxes, 10u);
  EXPECT_NE(svg.find(">Cov.</text>"), std::string::npos);
}

TEST(BoxPlotSvg, DrawsNotApplicableForASeriesWithoutData) {
  std::ostringstream out;
  WriteBoxPlotSvg(out, "t", {BoxPlotRow{"row", {BoxPanel{"p", "y", {BoxSeries{"none", std::nullopt}}}}}});
  EXPECT_NE(out.str().find(">n/a</text>"), std::string::npos);
  EXPECT_EQ(out.str().find("fill-opacity"), std::string::npos);
}

TEST(BoxPlotSvg, RejectsARowWithoutPanels) {
  std::ostringstream out;
  EXPECT_EQ(ThrownMessage([&] { WriteBoxPlotSvg(out, "t", {BoxPlotRow{"empty", {}}}); }),
            "WriteBoxPlotSvg: row 0 ('empty') has no panels; expected at least one");
}

// A simulator result document (services/sim/result_json.hpp) with the keys every one has.
nlohmann::json SimResult() {
  const auto source = [](double error_m, double time_found_s) {
    return nlohmann::json{{"truth_uv", {1.0, 1.0}}, {"found", true}, {"found_uv", {1.0, 1.0}},
                          {"error_m", error_m}, {"time_found_s", time_found_s}};
  };
  return {{"seed", 1u},
          {"ticks", 100},
          {"end_time_s", 30.0},
          {"final_covered_fraction", 0.8},
          {"time_to_threshold_s", 27.0},
          {"sources", {source(0.125, 12.0), source(0.25, 24.0)}},
          {"robots", nlohmann::json::array()}};
}

TEST(CompareWithSimResult, FindsNoDifferenceForTheSameMission) {
  EXPECT_TRUE(CompareWithSimResult(SimResult(), Trial(1, true, 27.0)).empty());
}

TEST(CompareWithSimResult, NamesADifferentThresholdTimeAndSource) {
  nlohmann::json sim = SimResult();
  sim["time_to_threshold_s"] = 30.0;
  sim["sources"][1]["found"] = false;
  const auto diffs = CompareWithSimResult(sim, Trial(1, true, 27.0));
  ASSERT_EQ(diffs.size(), 2u);
  EXPECT_EQ(diffs[0], "time_to_threshold_s: simulator 30, in process 27");
  EXPECT_EQ(diffs[1], "source 2 found: simulator no, in process yes");
}

TEST(CompareWithSimResult, ReportsADocumentThatIsNoMissionResult) {
  const auto diffs = CompareWithSimResult(nlohmann::json::object(), Trial(1, true, 27.0));
  ASSERT_EQ(diffs.size(), 1u);
  EXPECT_NE(diffs[0].find("simulator result is not a mission result document"), std::string::npos);
}

}  // namespace
}  // namespace swarmtwin::experiments
