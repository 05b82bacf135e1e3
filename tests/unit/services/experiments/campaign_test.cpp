#include "services/experiments/campaign.hpp"
#include "services/experiments/report.hpp"
#include "services/experiments/scenario_generator.hpp"

#include "tests/unit/services/experiments/test_helpers.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace swarmtwin::experiments {
namespace {

using test_helpers::ThrownMessage;

TrialMetrics Trial(std::uint64_t seed, bool source_found, std::optional<double> threshold_s,
                   int stuck, std::vector<std::array<double, 5>> robot_seconds) {
  TrialMetrics t;
  t.scenario = "unit";
  t.seed = seed;
  t.robots = static_cast<int>(robot_seconds.size());
  t.time_to_threshold_s = threshold_s;
  t.coverage_lower_bound_s = 100.0;
  if (threshold_s) t.threshold_to_bound_ratio = *threshold_s / 100.0;
  t.sources = {SourceMetrics{Uv(1.0, 1.0), true, 0.1 * static_cast<double>(seed), 10.0 * static_cast<double>(seed)},
               SourceMetrics{Uv(3.0, 3.0), source_found, 0.05, 50.0}};
  t.stuck_robots = stuck;
  t.longest_still_ticks = stuck > 0 ? 25 : 3;
  t.robot_seconds = std::move(robot_seconds);
  return t;
}

CoverageBound Bound() { return CoverageBound{0.8, 16.0, 2, 0.2, 0.05}; }

TEST(SummarizeScenario, SummarizesASourceOnlyOverTheTrialsThatFoundIt) {
  const std::vector<TrialMetrics> trials{Trial(1, true, 300.0, 0, {{1, 2, 3, 4, 5}}),
                                         Trial(2, false, 400.0, 0, {{1, 2, 3, 4, 5}}),
                                         Trial(3, true, 500.0, 0, {{1, 2, 3, 4, 5}})};
  const ScenarioSummary s = SummarizeScenario(trials, Bound());
  ASSERT_EQ(s.error_m.size(), 2u);
  ASSERT_TRUE(s.error_m[0].has_value());
  EXPECT_EQ(s.error_m[0]->count, 3u);
  EXPECT_DOUBLE_EQ(s.error_m[0]->mean, 0.2);
  EXPECT_DOUBLE_EQ(s.error_m[0]->max, 0.3);
  EXPECT_EQ(s.time_found_s[1]->count, 2u);
  EXPECT_DOUBLE_EQ(s.time_to_threshold_s->median, 400.0);
  EXPECT_DOUBLE_EQ(s.threshold_to_bound_ratio->max, 5.0);
}

TEST(SummarizeScenario, PoolsSecondsInStateOverTheRobotsOfAllTrials) {
  const std::vector<TrialMetrics> trials{Trial(1, true, 300.0, 0, {{10, 0, 0, 0, 0}, {20, 0, 0, 0, 0}}),
                                         Trial(2, true, 300.0, 0, {{30, 0, 0, 0, 0}, {40, 0, 0, 0, 0}})};
  const ScenarioSummary s = SummarizeScenario(trials, Bound());
  ASSERT_TRUE(s.seconds_in_state[0].has_value());
  EXPECT_EQ(s.seconds_in_state[0]->count, 4u);
  EXPECT_DOUBLE_EQ(s.seconds_in_state[0]->mean, 25.0);
  EXPECT_DOUBLE_EQ(s.seconds_in_state[0]->median, 25.0);
}

TEST(SummarizeScenario, CountsTheThreeSuccessRates) {
  const std::vector<TrialMetrics> trials{Trial(1, true, 300.0, 0, {{1, 2, 3, 4, 5}}),
                                         Trial(2, false, std::nullopt, 1, {{1, 2, 3, 4, 5}}),
                                         Trial(3, true, 500.0, 2, {{1, 2, 3, 4, 5}})};
  const ScenarioSummary s = SummarizeScenario(trials, Bound());
  EXPECT_EQ(s.all_sources_found.successes, 2u);
  EXPECT_EQ(s.threshold_reached.successes, 2u);
  EXPECT_EQ(s.no_robot_stuck.successes, 1u);
  EXPECT_EQ(s.no_robot_stuck.trials, 3u);
  EXPECT_EQ(s.longest_still_ticks, 25);
  EXPECT_EQ(s.time_to_threshold_s->count, 2u);
}

TEST(SummarizeScenario, LeavesAMetricNoTrialProducedAbsent) {
  const std::vector<TrialMetrics> trials{Trial(1, false, std::nullopt, 0, {{1, 2, 3, 4, 5}})};
  const ScenarioSummary s = SummarizeScenario(trials, Bound());
  EXPECT_FALSE(s.error_m[1].has_value());
  EXPECT_FALSE(s.time_to_threshold_s.has_value());
}

TEST(SummarizeScenario, RejectsTrialsWithDifferentSources) {
  std::vector<TrialMetrics> trials{Trial(1, true, 300.0, 0, {{1, 2, 3, 4, 5}}),
                                   Trial(2, true, 300.0, 0, {{1, 2, 3, 4, 5}})};
  trials[1].sources.pop_back();
  EXPECT_EQ(ThrownMessage([&] { SummarizeScenario(trials, Bound()); }),
            "SummarizeScenario: trial seed 2 has 1 sources, the first trial 2; every trial must "
            "have the same sources");
}

TEST(CampaignOptions, RejectsZeroTrials) {
  CampaignOptions options;
  options.trials = 0;
  EXPECT_EQ(ThrownMessage([&] { options.Validate(); }),
            "CampaignOptions::trials: expected an integer in [1, 100000], got 0");
}

TEST(CampaignOptions, RejectsASeedRangeThatOverflows) {
  CampaignOptions options;
  options.seed0 = std::numeric_limits<std::uint64_t>::max() - 3;
  EXPECT_NE(ThrownMessage([&] { options.Validate(); }).find("overflows a 64-bit seed"), std::string::npos);
}

std::string CampaignCsv(int jobs) {
  const std::string path = std::string(SWARMTWIN_SOURCE_DIR) + "/config/scenarios/scenario-1-short.json";
  CampaignOptions options;
  options.trials = 2;
  options.seed0 = 5;
  options.jobs = jobs;
  const CampaignResult result = RunCampaign({{path, LoadScenarioFile(path)}}, options);
  std::ostringstream csv;
  WriteTrialsCsv(csv, result);
  return csv.str();
}

TEST(RunCampaign, GivesTheSameCsvForOneWorkerAndTwo) {
  const std::string one = CampaignCsv(1);
  EXPECT_EQ(one, CampaignCsv(2));
  // A header and one row per trial, in seed order.
  EXPECT_NE(one.find("\nscenario-1-short,5,"), std::string::npos);
  EXPECT_LT(one.find("\nscenario-1-short,5,"), one.find("\nscenario-1-short,6,"));
}

// A generated scenario (EXPERIMENTS.md section 4), its one trial, with the declared sources
// explained away without the joint fit, the split and the refinement (the campaign's
// sweep-explain variant) and `check` ({"joint_fit": true}, {"split_peaks": true},
// {"refine_declarations": true}: the sweep's defaults) on top.
TrialMetrics ExplainedTrial(std::uint64_t generator_seed, int index, const nlohmann::json& check) {
  nlohmann::json document = GenerateScenarioJson(generator_seed, index);
  nlohmann::json sweep = {
      {"explain_declared", true}, {"joint_fit", false}, {"split_peaks", false}, {"refine_declarations", false}};
  sweep.merge_patch(check);
  document.merge_patch({{"controller", {{"strategy", "sweep"}, {"sweep", sweep}}}});
  CampaignOptions options;
  options.trials = 1;
  options.seed0 = 1;
  options.jobs = 1;
  const std::string name = "gen-" + std::to_string(generator_seed) + "-" + std::to_string(index);
  return RunCampaign({{name, ParseScenarioText(document.dump(), "")}}, options).scenarios[0].trials[0];
}

// The same with the sweep's defaults: the joint fit, the split and the refinement on.
TrialMetrics SweepTrial(std::uint64_t generator_seed, int index) {
  return ExplainedTrial(generator_seed, index,
                        {{"joint_fit", true}, {"split_peaks", true}, {"refine_declarations", true}});
}

TEST(JointFit, FindsTheSourceBesideADeclaredOneOnTheFlankOfItsModel) {
  // gen-1-90: source 1 lies 0.87 m from source 2, on the flank of its model once source 2 is
  // declared (at 465 s); the joint fit needs a source there.
  const TrialMetrics joint = ExplainedTrial(1, 90, {{"joint_fit", true}});
  EXPECT_TRUE(joint.all_sources_found());
  EXPECT_EQ(joint.unmatched_declarations, 0);
  EXPECT_LT(joint.sources[0].error_m, 0.05) << "source 1";
}

TEST(JointFit, ConfirmsASourceBesideAWallWhoseRecruitStoodBehindABox) {
  // gen-11-297: source 1 lies 0.26 m from a wall. Its recruit began climbing 1.3 m from the
  // initiator's peak, where PSO's pull and a box's repulsion balanced; it now walks to the
  // niche's best by the planner, and the two bests meet.
  const TrialMetrics joint = ExplainedTrial(11, 297, {{"joint_fit", true}});
  EXPECT_TRUE(joint.all_sources_found());
  EXPECT_EQ(joint.unmatched_declarations, 0);
}

TEST(JointFit, KeepsTheNeighboursPeakWhileANicheClimbsIt) {
  // gen-11-201: source 1 lies 0.84 m from the declared source 3. The niche's readings on source 1
  // used to widen source 3's fitted model until it explained source 1, and the niche lost its
  // peak; the fit now starts its trimming from the prior's shape.
  const TrialMetrics joint = ExplainedTrial(11, 201, {{"joint_fit", true}});
  EXPECT_TRUE(joint.all_sources_found());
  EXPECT_EQ(joint.unmatched_declarations, 0);
}

TEST(JointFit, NoRobotStandsPressedAgainstABoxBesideAPeer) {
  // gen-11-268: right of way used to act after the box's repulsion, and keeping to the right
  // turned the step back into the box: a robot stood 199 ticks.
  const TrialMetrics joint = ExplainedTrial(11, 268, {{"joint_fit", true}});
  EXPECT_EQ(joint.stuck_robots, 0) << "longest still run " << joint.longest_still_ticks << " ticks";
}

TEST(JointFit, DeclaresAtTheNichesPeakWhereTheFittedCentreLiesBehindABox) {
  // gen-1-70: a niche's peak lay 0.26 m from source 1, beside a 1.1 x 0.2 m box. The joint fit,
  // refitted from the limit of its shift, moved the centre round the box to 1.3 m from the peak,
  // and the declaration there matched no source (nor did a later one on the box's other side).
  const TrialMetrics joint = ExplainedTrial(1, 70, {{"joint_fit", true}, {"split_peaks", true}});
  EXPECT_TRUE(joint.all_sources_found());
  EXPECT_EQ(joint.unmatched_declarations, 0);
  ASSERT_EQ(joint.sources.size(), 5u);
  EXPECT_LT(joint.sources[0].error_m, 0.3) << "source 1, declared at the niche's peak";
}

TEST(JointFit, ConfirmsASourceBesideTheShadowEdgeOfADeclaredNeighbour) {
  // gen-1-57: source 3, declared 0.08 m off, lies 1.1 m from source 1 across a box's end. Drawn
  // from where it was declared, its shadow's edge missed readings beside the box's corner that it
  // shadows: the joint fit of source 1's niches left 14 chi2 per reading, and the revisit's
  // adequacy rule refused source 1 until both niches ran out of steps. With the shadow widened
  // where the model is strong the fit explains its readings.
  const TrialMetrics trial = SweepTrial(1, 57);
  ASSERT_EQ(trial.sources.size(), 4u);
  EXPECT_TRUE(trial.all_sources_found());
  EXPECT_EQ(trial.unmatched_declarations, 0);
  EXPECT_LT(trial.sources[0].error_m, 0.05) << "source 1";
}

TEST(Niche, ConfirmsAPeakWhoseRecruitPassedAStrongerReadingOnANeighboursFlank) {
  // gen-11-93: the recruit walking to source 1's niche read 4.65e-4 m/s² on source 2's flank,
  // 0.86 m from the initiator's best (4.56e-4) and within the niche's radius. That reading stayed
  // the niche's best, the two bests never met, and each niche on source 1 ran out its 900 s: the
  // mission ended at 4893 s with sources 1 and 2 unfound.
  const TrialMetrics trial = ExplainedTrial(11, 93, {{"joint_fit", true}, {"split_peaks", true}});
  EXPECT_TRUE(trial.all_sources_found());
  EXPECT_EQ(trial.unmatched_declarations, 0);
}

TEST(Revisit, FindsASourceOnTheFlankOfOneDeclaredAfterTheLanesHadPassedIt) {
  // gen-11-177: source 1 lies 0.12 m from the cylinder's end, on the flank of source 3 (1.04 m
  // away and stronger), with no peak of its own. Source 3 is declared at 546 s, long after the
  // lanes had passed source 1; once its model is taken off, source 1's readings stand above a
  // cue, and a robot whose share is done walks back to them.
  const TrialMetrics without = ExplainedTrial(11, 177, {{"joint_fit", true}, {"revisit", false}});
  ASSERT_EQ(without.sources.size(), 3u);
  EXPECT_FALSE(without.sources[0].found);
  const TrialMetrics with = ExplainedTrial(11, 177, {{"joint_fit", true}});
  EXPECT_TRUE(with.all_sources_found());
  EXPECT_EQ(with.unmatched_declarations, 0);
}

TEST(SplitPeaks, DeclaresEachOfTwoSourcesWhoseFieldsMergeIntoOneMaximum) {
  // gen-11-194: sources 1 and 3 lie 1.1 m apart along the cylinder's axis; their fields have
  // one maximum between them. Declared there, one fitted model explained both and source 1 was
  // missed; split, the declaration is at source 3 and source 1 is a cue of its own.
  const TrialMetrics whole = ExplainedTrial(11, 194, {{"joint_fit", true}});
  ASSERT_EQ(whole.sources.size(), 3u);
  EXPECT_FALSE(whole.sources[0].found);
  const TrialMetrics split = ExplainedTrial(11, 194, {{"joint_fit", true}, {"split_peaks", true}});
  EXPECT_TRUE(split.all_sources_found());
  EXPECT_EQ(split.unmatched_declarations, 0);
}

TEST(Refine, MovesADeclarationPulledByAnUndeclaredNeighbourOntoItsSource) {
  // gen-1-113: source 4 was declared at 273 s 0.52 m from where it is, pulled along v by source
  // 2 (σv 1.05 m, 1.96 m away), undeclared until 930 s. Once it is declared, the robot that
  // declared source 4 refits it jointly with source 2 and declares it again, 0.02 m from it.
  const nlohmann::json defaults = {{"joint_fit", true}, {"split_peaks", true}};
  nlohmann::json without = defaults;
  without["refine_declarations"] = false;
  const TrialMetrics unrefined = ExplainedTrial(1, 113, without);
  ASSERT_EQ(unrefined.sources.size(), 4u);
  EXPECT_FALSE(unrefined.sources[3].found);
  EXPECT_EQ(unrefined.unmatched_declarations, 1);
  EXPECT_EQ(unrefined.refinements, 0);
  nlohmann::json with = defaults;
  with["refine_declarations"] = true;
  const TrialMetrics refined = ExplainedTrial(1, 113, with);
  EXPECT_TRUE(refined.all_sources_found());
  EXPECT_EQ(refined.unmatched_declarations, 0);
  EXPECT_GE(refined.refinements, 1);
  EXPECT_LT(refined.sources[3].error_m, 0.05) << "source 4, refined";
}

TEST(DeclareFitted, DeclaresASourceWithNoPeakOfItsOwnThatTheRefinementFitNeeds) {
  // gen-1-51: source 2 lies 0.87 m from source 1, on its flank, with no peak of its own; their
  // merged peak is declared once, and refined onto source 1. The refinement's fit needs a second
  // source 0.04 m from source 2, sensed by four robots: declared, it is found.
  const nlohmann::json defaults = {{"joint_fit", true}, {"split_peaks", true}, {"refine_declarations", true}};
  nlohmann::json without = defaults;
  without["declare_fitted"] = false;
  const TrialMetrics refined = ExplainedTrial(1, 51, without);
  ASSERT_EQ(refined.sources.size(), 2u);
  EXPECT_TRUE(refined.sources[0].found);
  EXPECT_FALSE(refined.sources[1].found);
  nlohmann::json with = defaults;
  with["declare_fitted"] = true;
  const TrialMetrics fitted = ExplainedTrial(1, 51, with);
  EXPECT_TRUE(fitted.all_sources_found());
  EXPECT_EQ(fitted.unmatched_declarations, 0);
  EXPECT_EQ(fitted.duplicate_declarations, 0);
  EXPECT_LT(fitted.sources[1].error_m, 0.05) << "source 2, fitted";
}

TEST(DeclareFitted, DeclaresTheNeighbourOfASourceThatTheRefinementFitModelledTwice) {
  // gen-5-57: sources 1 and 3, 0.98 m apart, were declared once, between them. The declaring
  // robot's refinement fit added an extra source on source 3 and a second one on source 1, 0.1 m
  // from the declared model there; left out to judge the first, the declared model slid onto
  // source 3 (the second extra kept source 1) and the fit lost only 2 in chi2 without it. With the
  // second model of source 1 dropped, it loses 45 000: source 3 is declared.
  const TrialMetrics trial = SweepTrial(5, 57);
  ASSERT_EQ(trial.sources.size(), 6u);
  EXPECT_TRUE(trial.all_sources_found());
  EXPECT_EQ(trial.unmatched_declarations, 0);
  EXPECT_LT(trial.sources[2].error_m, 0.05) << "source 3, fitted";
}

TEST(Niche, EndsAMissionWhosePeakNoNicheCanConfirm) {
  // gen-11-256: beside a box, source 1's peak (minus the model of source 5, declared between the
  // two) lies where no niche brackets it. Two robots climbed it one niche after the other, each
  // abandoned after max_pso_steps, until the mission's 14 400 s limit; now a robot climbs no peak
  // again whose niche it abandoned, and the mission ends.
  const TrialMetrics trial = SweepTrial(11, 256);
  EXPECT_TRUE(trial.all_robots_done);
  EXPECT_LT(trial.end_time_s, 7200.0);
}

TEST(TrialConfig, UsesTheTrialSeedAndOneTrackPointPerTick) {
  Scenario scenario;
  scenario.config.mission.seed = 1;
  scenario.config.mission.track_every_ticks = 10;
  const MissionConfig config = TrialConfig(scenario, 17);
  EXPECT_EQ(config.mission.seed, 17u);
  EXPECT_EQ(config.mission.track_every_ticks, 1);
}

}  // namespace
}  // namespace swarmtwin::experiments
