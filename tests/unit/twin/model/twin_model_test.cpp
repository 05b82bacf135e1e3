#include "twin/model/twin_model.hpp"

#include "services/common/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <vector>

namespace swarmtwin {
namespace {

using std::chrono::seconds;
using ::testing::HasSubstr;

const MissionId kMission{7};
const SteadyTime kT0 = SteadyTime{} + std::chrono::hours(1);

TwinModelParams Params() {
  TwinModelParams params;
  params.mission_id = kMission;
  return params;
}

class TwinModelTest : public ::testing::Test {
 protected:
  TwinModelTest() : surface_(4.0, 4.0, 4.0) {}

  SampleRecord Sample(std::uint32_t robot, std::uint64_t seq, Uv uv_S, double time_s) const {
    SampleRecord s;
    s.robot_id = RobotId(robot);
    s.mission_id = kMission;
    s.seq = seq;
    s.mission_time_s = time_s;
    s.uv_S = uv_S;
    s.p_W = surface_.PointAt(uv_S);
    s.amplitude_mps2 = 1e-4;
    return s;
  }

  RobotStateRecord State(std::uint32_t robot, std::uint64_t seq, double time_s,
                         ControlState control_state = ControlState::kRandomWalk) const {
    RobotStateRecord s;
    s.robot_id = RobotId(robot);
    s.mission_id = kMission;
    s.seq = seq;
    s.mission_time_s = time_s;
    s.uv_S = Uv(0.5 + 0.1 * robot, 0.5);
    s.p_W = surface_.PointAt(s.uv_S);
    s.control_state = control_state;
    s.seconds_in_state[static_cast<std::size_t>(control_state)] = time_s;
    return s;
  }

  SourceReportRecord Report(std::uint32_t robot, std::uint64_t seq, Uv uv_S, double time_s,
                            std::vector<RobotId> niche = {}) const {
    SourceReportRecord r;
    r.robot_id = RobotId(robot);
    r.mission_id = kMission;
    r.seq = seq;
    r.confirmed = !niche.empty();
    r.mission_time_s = time_s;
    r.uv_S = uv_S;
    r.p_W = surface_.PointAt(uv_S);
    r.peak_mps2 = 5e-4;
    r.niche_members = std::move(niche);
    return r;
  }

  // A lawnmower sweep of the whole patch by one robot: rows 0.2 m apart (narrower than the
  // 0.235 m strip a sweep covers at certainty 0.5), 5 cm steps, one second per sample.
  std::vector<SampleRecord> Sweep(std::uint32_t robot) const {
    std::vector<SampleRecord> samples;
    std::uint64_t seq = 0;
    for (int row = 0; row < 20; ++row) {
      const double v = 0.1 + 0.2 * row;
      for (int i = 0; i <= 79; ++i) {
        const int k = (row % 2 == 0) ? i : 79 - i;
        samples.push_back(Sample(robot, seq, Uv(0.025 + 0.05 * k, v), static_cast<double>(seq)));
        ++seq;
      }
    }
    return samples;
  }

  std::vector<SampleRecord> RandomSamples(std::size_t count, std::uint32_t robots,
                                          std::uint64_t seed) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> along(0.0, 4.0);
    std::vector<std::uint64_t> next_seq(robots, 0);
    std::vector<SampleRecord> samples;
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t robot = static_cast<std::uint32_t>(i % robots);
      const std::uint64_t seq = next_seq[robot]++;
      samples.push_back(Sample(robot + 1, seq, Uv(along(rng), along(rng)), static_cast<double>(i)));
    }
    return samples;
  }

  CylinderSurface surface_;
};

TEST_F(TwinModelTest, StartsPendingAndRunsOnTheFirstAcceptedRecord) {
  TwinModel model(surface_, Params());
  EXPECT_EQ(model.phase(), MissionPhase::kPending);
  EXPECT_TRUE(model.IngestState(State(1, 1, 3.0), kT0).accepted());
  EXPECT_EQ(model.phase(), MissionPhase::kRunning);
  EXPECT_DOUBLE_EQ(model.status().elapsed_s, 3.0);
}

TEST_F(TwinModelTest, RejectedRecordTouchesNeitherMapNorRegistriesNorPhase) {
  TwinModel model(surface_, Params());
  const std::uint64_t version = model.version();
  SampleRecord bad = Sample(1, 0, Uv(1.0, 1.0), 1.0);
  bad.amplitude_mps2 = -1.0;
  EXPECT_EQ(model.IngestSample(bad, kT0).outcome, IngestOutcome::kRejected);
  RobotStateRecord bad_state = State(1, 1, 1.0);
  bad_state.mission_id = MissionId(99);
  EXPECT_EQ(model.IngestState(bad_state, kT0).outcome, IngestOutcome::kRejected);
  SourceReportRecord bad_report = Report(1, 0, Uv(1.0, 1.0), 1.0, {RobotId(1), RobotId(2)});
  bad_report.uv_S = Uv(9.0, 9.0);
  EXPECT_EQ(model.IngestReport(bad_report, kT0).ingest.outcome, IngestOutcome::kRejected);

  EXPECT_EQ(model.phase(), MissionPhase::kPending);
  for (std::size_t i = 0; i < model.map().cell_count(); ++i) ASSERT_EQ(model.map().certainty(i), 0.0);
  EXPECT_TRUE(model.robots().empty());
  EXPECT_TRUE(model.sources().empty());
  const MissionStatus status = model.status();
  EXPECT_EQ(status.ingest.rejected(RejectReason::kAmplitudeOutOfRange), 1U);
  EXPECT_EQ(status.ingest.rejected(RejectReason::kUnknownMission), 1U);
  EXPECT_EQ(status.ingest.rejected(RejectReason::kOffSurface), 1U);
  EXPECT_EQ(status.ingest.rejected_total(), 3U);
  EXPECT_GT(model.version(), version);  // the counters changed
}

TEST_F(TwinModelTest, OperatorCommandsFollowThePhaseRules) {
  TwinModel model(surface_, Params());
  const auto apply = [&](MissionCommandKind kind) {
    return model.Apply(MissionCommandRecord{{kind}, kMission});
  };
  CommandResult r = apply(MissionCommandKind::kResume);
  EXPECT_FALSE(r.applied);
  EXPECT_EQ(r.message, "resume: the mission is PENDING; resume applies to PAUSED");

  r = apply(MissionCommandKind::kStart);
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(r.message, "PENDING -> RUNNING");
  EXPECT_FALSE(apply(MissionCommandKind::kStart).applied);

  r = apply(MissionCommandKind::kPause);
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(r.phase, MissionPhase::kPaused);
  EXPECT_EQ(apply(MissionCommandKind::kPause).message, "pause: the mission is PAUSED; pause applies to RUNNING");

  EXPECT_TRUE(apply(MissionCommandKind::kResume).applied);
  EXPECT_EQ(model.phase(), MissionPhase::kRunning);

  const CommandResult other = model.Apply(MissionCommandRecord{{MissionCommandKind::kAbort}, MissionId(8)});
  EXPECT_FALSE(other.applied);
  EXPECT_THAT(other.message, HasSubstr("mission_id = 8 is not this twin's mission; expected 7"));

  EXPECT_TRUE(apply(MissionCommandKind::kAbort).applied);
  EXPECT_EQ(model.phase(), MissionPhase::kAborted);
  EXPECT_EQ(apply(MissionCommandKind::kAbort).message, "abort: the mission is already ABORTED");
  EXPECT_FALSE(apply(MissionCommandKind::kResume).applied);
  EXPECT_EQ(model.phase(), MissionPhase::kAborted);
}

TEST_F(TwinModelTest, CompletesWhenCoverageReachesTheThresholdAndRecordsItsMissionTime) {
  TwinModel model(surface_, Params());
  std::optional<double> crossing_time_s;
  for (const SampleRecord& sample : Sweep(1)) {
    const double before = model.map().covered_fraction();
    ASSERT_TRUE(model.IngestSample(sample, kT0).accepted());
    const double after = model.map().covered_fraction();
    if (before < 0.8 && after >= 0.8) crossing_time_s = sample.mission_time_s;
    if (!crossing_time_s) {
      ASSERT_EQ(model.phase(), MissionPhase::kRunning);
    }
  }
  ASSERT_TRUE(crossing_time_s.has_value()) << "the sweep never reached 80 %";
  const MissionStatus status = model.status();
  EXPECT_EQ(status.phase, MissionPhase::kComplete);
  ASSERT_TRUE(status.time_complete_s.has_value());
  EXPECT_DOUBLE_EQ(*status.time_complete_s, *crossing_time_s);
  EXPECT_GT(status.elapsed_s, *crossing_time_s);  // the sweep went on; the time stays
  EXPECT_GT(status.coverage_fraction, 0.95);
  EXPECT_FALSE(model.Apply(MissionCommandRecord{{MissionCommandKind::kAbort}, kMission}).applied);
}

TEST_F(TwinModelTest, PausedMissionCompletesWhenLateSamplesCoverIt) {
  TwinModel model(surface_, Params());
  model.Apply(MissionCommandRecord{{MissionCommandKind::kStart}, kMission});
  model.Apply(MissionCommandRecord{{MissionCommandKind::kPause}, kMission});
  for (const SampleRecord& sample : Sweep(1)) model.IngestSample(sample, kT0);
  EXPECT_EQ(model.phase(), MissionPhase::kComplete);
}

TEST_F(TwinModelTest, AbortedMissionNeverCompletes) {
  TwinModel model(surface_, Params());
  model.Apply(MissionCommandRecord{{MissionCommandKind::kAbort}, kMission});
  for (const SampleRecord& sample : Sweep(1)) model.IngestSample(sample, kT0);
  EXPECT_EQ(model.phase(), MissionPhase::kAborted);
  EXPECT_FALSE(model.status().time_complete_s.has_value());
  EXPECT_GT(model.status().coverage_fraction, 0.8);  // the samples still count
}

TEST_F(TwinModelTest, ShuffledInputsWithDuplicatesGiveTheSameModelState) {
  const std::vector<SampleRecord> samples = RandomSamples(600, 3, 11);
  std::vector<RobotStateRecord> states;
  for (std::uint32_t robot = 1; robot <= 3; ++robot) {
    for (std::uint64_t seq = 1; seq <= 5; ++seq) states.push_back(State(robot, seq, 10.0 * seq));
  }
  TwinModel ordered(surface_, Params());
  for (const SampleRecord& s : samples) ordered.IngestSample(s, kT0);
  for (const RobotStateRecord& s : states) ordered.IngestState(s, kT0);

  std::mt19937_64 rng(5);
  std::vector<SampleRecord> replay = samples;
  std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
  for (int i = 0; i < 150; ++i) replay.push_back(samples[pick(rng)]);
  std::shuffle(replay.begin(), replay.end(), rng);
  TwinModel shuffled(surface_, Params());
  for (const SampleRecord& s : replay) shuffled.IngestSample(s, kT0);
  for (auto it = states.rbegin(); it != states.rend(); ++it) shuffled.IngestState(*it, kT0);

  ASSERT_EQ(ordered.map().cell_count(), shuffled.map().cell_count());
  for (std::size_t i = 0; i < ordered.map().cell_count(); ++i) {
    ASSERT_EQ(ordered.map().certainty(i), shuffled.map().certainty(i)) << "cell " << i;
  }
  const MissionStatus a = ordered.status();
  const MissionStatus b = shuffled.status();
  EXPECT_EQ(a.covered_cells, b.covered_cells);
  EXPECT_NEAR(a.mean_certainty, b.mean_certainty, 1e-12);
  EXPECT_EQ(a.ingest.samples_accepted, 600U);
  EXPECT_EQ(b.ingest.samples_accepted, 600U);
  EXPECT_EQ(b.ingest.samples_duplicate, 150U);
  EXPECT_GT(b.ingest.samples_late, 0U);
  EXPECT_EQ(b.ingest.samples_missing, 0U);
  EXPECT_DOUBLE_EQ(a.elapsed_s, b.elapsed_s);
  const std::vector<RobotView> ra = ordered.robots();
  const std::vector<RobotView> rb = shuffled.robots();
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i].state.seq, rb[i].state.seq);
  const std::vector<CoverageTile> ta = ordered.TilesChangedSince(0);
  const std::vector<CoverageTile> tb = shuffled.TilesChangedSince(0);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) EXPECT_EQ(ta[i].levels, tb[i].levels);
}

TEST_F(TwinModelTest, CoveredFractionEqualsABruteForceRecountByArea) {
  TwinModel model(surface_, Params());
  for (const SampleRecord& s : RandomSamples(300, 2, 3)) model.IngestSample(s, kT0);
  const CoverageMap& map = model.map();
  std::size_t covered = 0;
  double covered_m2 = 0.0;
  double certainty_m2 = 0.0;
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    const bool is_covered = map.certainty(i) >= model.params().coverage.covered_threshold;
    covered += is_covered ? 1 : 0;
    covered_m2 += is_covered ? map.cell(i).area_m2 : 0.0;
    certainty_m2 += map.certainty(i) * map.cell(i).area_m2;
  }
  const MissionStatus status = model.status();
  ASSERT_GT(covered, 0U);
  EXPECT_EQ(status.covered_cells, covered);
  EXPECT_EQ(status.total_cells, map.cell_count());
  // Fractions are by area (coverage_map.hpp); the cell counts stay counts.
  EXPECT_NEAR(status.coverage_fraction, covered_m2 / map.area_m2(), 1e-12);
  EXPECT_NEAR(status.mean_certainty, certainty_m2 / map.area_m2(), 1e-9);
}

TEST_F(TwinModelTest, StatusReportsRobotsSourcesAndTimes) {
  TwinModel model(surface_, Params());
  model.IngestState(State(1, 1, 20.0, ControlState::kPso), kT0);
  model.IngestState(State(2, 1, 21.0, ControlState::kRandomWalk), kT0);
  model.IngestSample(Sample(1, 0, Uv(1.0, 1.0), 22.5), kT0);
  const ReportIngestResult report =
      model.IngestReport(Report(1, 0, Uv(2.0, 3.0), 23.0, {RobotId(1), RobotId(2)}), kT0);
  ASSERT_TRUE(report.fusion.has_value());
  EXPECT_EQ(report.fusion->outcome, FusionOutcome::kConfirmedNew);
  const MissionStatus status = model.status();
  EXPECT_EQ(status.mission_id, kMission);
  EXPECT_EQ(status.phase, MissionPhase::kRunning);
  EXPECT_EQ(status.sources_confirmed, 1U);
  EXPECT_EQ(status.robots_total, 2U);
  EXPECT_EQ(status.robots_alive, 2U);
  EXPECT_EQ(status.robots_by_state[static_cast<std::size_t>(ControlState::kPso)], 1U);
  EXPECT_EQ(status.robots_by_state[static_cast<std::size_t>(ControlState::kRandomWalk)], 1U);
  EXPECT_DOUBLE_EQ(status.seconds_by_state[static_cast<std::size_t>(ControlState::kPso)], 20.0);
  EXPECT_DOUBLE_EQ(status.elapsed_s, 23.0);
  EXPECT_DOUBLE_EQ(status.completion_coverage, 0.8);
  EXPECT_EQ(status.ingest.samples_accepted, 1U);
  EXPECT_EQ(status.ingest.states_accepted, 2U);
  EXPECT_EQ(status.ingest.reports_accepted, 1U);
  EXPECT_EQ(status.version, model.version());
  EXPECT_DOUBLE_EQ(model.sources().at(0).time_found_s, 23.0);
}

TEST_F(TwinModelTest, VersionsTellWhatChanged) {
  TwinModel model(surface_, Params());
  const std::uint64_t v0 = model.version();
  const std::uint64_t s0 = model.sources_version();
  model.IngestSample(Sample(1, 0, Uv(1.0, 1.0), 1.0), kT0);
  EXPECT_GT(model.version(), v0);
  EXPECT_EQ(model.sources_version(), s0);
  model.IngestReport(Report(1, 0, Uv(2.0, 3.0), 2.0), kT0);  // a lone candidate
  EXPECT_EQ(model.sources_version(), s0);
  model.IngestReport(Report(2, 0, Uv(2.1, 3.0), 3.0), kT0);  // confirms
  EXPECT_GT(model.sources_version(), s0);
  const std::uint64_t v1 = model.version();
  EXPECT_FALSE(model.Tick(kT0 + seconds(1)));
  EXPECT_EQ(model.version(), v1);
}

TEST_F(TwinModelTest, ARefinementMovesTheSourceItsReportConfirmed) {
  TwinModel model(surface_, Params());
  model.IngestReport(Report(1, 0, Uv(2.0, 3.0), 2.0, {RobotId(1), RobotId(2)}), kT0);
  const std::uint64_t s0 = model.sources_version();
  SourceReportRecord refinement = Report(1, 1, Uv(2.0, 3.4), 9.0, {RobotId(1), RobotId(2)});
  refinement.refines_seq = 0;
  const ReportIngestResult result = model.IngestReport(refinement, kT0);
  ASSERT_TRUE(result.fusion.has_value());
  EXPECT_EQ(result.fusion->outcome, FusionOutcome::kRefined);
  EXPECT_GT(model.sources_version(), s0);
  ASSERT_EQ(model.sources().size(), 1U);
  EXPECT_NEAR(model.sources()[0].uv_S.y(), 3.4, 1e-12);
  EXPECT_DOUBLE_EQ(model.sources()[0].time_found_s, 2.0);  // found when first confirmed
  EXPECT_EQ(model.status().ingest.reports_accepted, 2U);
}

TEST_F(TwinModelTest, TickMarksSilentRobotsLost) {
  TwinModel model(surface_, Params());
  model.IngestState(State(1, 1, 1.0), kT0);
  model.IngestState(State(2, 1, 1.0), kT0);
  model.IngestSample(Sample(2, 0, Uv(1.0, 1.0), 2.0), kT0 + seconds(4));  // renews robot 2
  EXPECT_TRUE(model.Tick(kT0 + seconds(6)));
  MissionStatus status = model.status();
  EXPECT_EQ(status.robots_lost, 1U);
  EXPECT_EQ(status.robots_alive, 1U);
  model.IngestState(State(1, 2, 5.0), kT0 + seconds(7));
  status = model.status();
  EXPECT_EQ(status.robots_lost, 0U);
  EXPECT_EQ(status.robots_alive, 2U);
}

TEST(CoverageTilerTest, CoarsensThePixelsOfALargeSurfaceToStayWithinTheTileLimit) {
  // The tile topic allows a bounded number of instances: a large patch gets coarser pixels.
  const PlaneSurface plane(10.0, 10.0);
  const CoverageMap map(plane, CoverageMapParams{});
  const CoverageTiler fine(map, TileParams{}, 0);
  EXPECT_DOUBLE_EQ(fine.layout().pixel_m, 0.1);
  EXPECT_EQ(fine.layout().tile_count(), 49);  // 100 pixels: 7 tiles of 16 each way
  const CoverageTiler coarse(map, TileParams{.tile_pixels = 16, .pixel_m = 0.0, .max_tiles = 16}, 0);
  EXPECT_LE(coarse.layout().tile_count(), 16);
  EXPECT_GT(coarse.layout().pixel_m, 0.1);
  EXPECT_LT(coarse.layout().pixel_m, 0.2);
  const CoverageTiler asked(map, TileParams{.tile_pixels = 16, .pixel_m = 0.1, .max_tiles = 16}, 0);
  EXPECT_DOUBLE_EQ(asked.layout().pixel_m, 0.1) << "a pixel size asked for is kept";
}

TEST_F(TwinModelTest, TilesChangedSinceHoldOnlyTilesNearNewSamples) {
  TwinModel model(surface_, Params());
  const TileLayout& layout = model.tile_layout();
  EXPECT_EQ(layout.pixels_u, 40);
  EXPECT_EQ(layout.pixels_v, 40);
  EXPECT_EQ(layout.tiles_u, 3);
  EXPECT_EQ(layout.tiles_v, 3);
  EXPECT_EQ(model.TilesChangedSince(0).size(), 9U);
  const std::uint64_t before = model.version();
  EXPECT_TRUE(model.TilesChangedSince(before).empty());

  model.IngestSample(Sample(1, 0, Uv(0.5, 0.5), 1.0), kT0);
  std::vector<CoverageTile> changed = model.TilesChangedSince(before);
  ASSERT_EQ(changed.size(), 1U);
  EXPECT_EQ(changed[0].tile_id, 0U);
  const std::uint8_t under = changed[0].levels[5 * 16 + 5];  // pixel centre (0.55, 0.55)
  EXPECT_GT(under, 0U);
  EXPECT_EQ(under, CoverageTiler::Quantize(*model.CertaintyAtUv(Uv(0.55, 0.55))));

  const std::uint64_t middle = model.version();
  model.IngestSample(Sample(1, 1, Uv(3.8, 3.8), 2.0), kT0);
  changed = model.TilesChangedSince(middle);
  ASSERT_EQ(changed.size(), 1U);
  EXPECT_EQ(changed[0].tile_id, 8U);
  EXPECT_EQ(model.TilesChangedSince(before).size(), 2U);

  const std::uint64_t after = model.version();
  model.IngestSample(Sample(1, 1, Uv(3.8, 3.8), 2.0), kT0);  // a duplicate changes no tile
  model.IngestSample(Sample(1, 2, Uv(3.8, 3.8), 3.0), kT0);  // nor does a repeat position
  EXPECT_TRUE(model.TilesChangedSince(after).empty());
}

TEST_F(TwinModelTest, TilesOnBothSidesOfAClosedCylindersSeamChange) {
  const CylinderSurface closed(4.0 / (2.0 * std::numbers::pi), 4.0, 4.0);  // circumference 4 m
  ASSERT_TRUE(closed.wraps_u());
  TwinModel model(closed, Params());
  ASSERT_EQ(model.tile_layout().tiles_u, 3);
  const std::uint64_t before = model.version();
  SampleRecord s = Sample(1, 0, Uv(0.05, 1.0), 1.0);
  s.p_W = closed.PointAt(s.uv_S);
  ASSERT_TRUE(model.IngestSample(s, kT0).accepted());
  std::set<std::uint32_t> changed;
  for (const CoverageTile& tile : model.TilesChangedSince(before)) changed.insert(tile.tile_id);
  EXPECT_EQ(changed, (std::set<std::uint32_t>{0, 2}));
  const CoverageTile last = model.TilesChangedSince(before).back();
  const std::uint8_t across = last.levels[10 * 16 + 7];  // pixel 39 (u = 3.95), v = 1.05
  EXPECT_GT(across, 0U);
  EXPECT_EQ(across, CoverageTiler::Quantize(*model.CertaintyAtUv(Uv(3.95, 1.05))));
}

TEST_F(TwinModelTest, TileLevelsMatchTheUnrolledRaster) {
  surface_.AddObstacle(RectUv{1.0, 1.6, 2.0, 2.5});
  TwinModel model(surface_, Params());
  for (const SampleRecord& s : RandomSamples(200, 2, 8)) model.IngestSample(s, kT0);
  const CoverageMap::Raster raster = model.map().Unrolled(0.1);
  const TileLayout& layout = model.tile_layout();
  ASSERT_EQ(layout.pixels_u, raster.nu);
  ASSERT_EQ(layout.pixels_v, raster.nv);
  std::size_t no_cell = 0;
  for (const CoverageTile& tile : model.TilesChangedSince(0)) {
    for (int y = 0; y < layout.tile_pixels; ++y) {
      for (int x = 0; x < layout.tile_pixels; ++x) {
        const int iu = tile.tile_u * layout.tile_pixels + x;
        const int iv = tile.tile_v * layout.tile_pixels + y;
        const std::uint8_t level = tile.levels[static_cast<std::size_t>(y) * layout.tile_pixels + x];
        if (iu >= raster.nu || iv >= raster.nv) {
          ASSERT_EQ(level, kTileNoCell);
          continue;
        }
        const float value = raster.values[static_cast<std::size_t>(iv) * raster.nu + iu];
        ASSERT_EQ(level, CoverageTiler::Quantize(value)) << "pixel " << iu << ", " << iv;
        no_cell += level == kTileNoCell ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(no_cell, 6U * 5U);  // the 0.6 m x 0.5 m obstacle
}

TEST_F(TwinModelTest, CertaintyAtAWorldPointEqualsCertaintyAtItsSurfacePoint) {
  TwinModel model(surface_, Params());
  model.IngestSample(Sample(1, 0, Uv(2.0, 2.0), 1.0), kT0);
  const Uv uv(2.03, 2.02);
  const std::optional<double> at_uv = model.CertaintyAtUv(uv);
  const std::optional<double> at_p = model.CertaintyAt(surface_.PointAt(uv));
  ASSERT_TRUE(at_uv.has_value());
  ASSERT_TRUE(at_p.has_value());
  EXPECT_GT(*at_uv, 0.0);  // the cell's representative point is within a voxel of the sample
  EXPECT_EQ(*at_uv, *at_p);
  EXPECT_FALSE(model.CertaintyAt(Eigen::Vector3d(0.0, 0.0, 0.0)).has_value());
}

TEST_F(TwinModelTest, RegionQueriesDelegateToTheMapAndValidateArguments) {
  TwinModel model(surface_, Params());
  for (const SampleRecord& s : Sweep(1)) {
    if (s.uv_S.y() < 2.0) model.IngestSample(s, kT0);
  }
  const RegionCoverage lower = model.CoverageOf(RectUv{0.0, 4.0, 0.0, 1.9});
  const RegionCoverage upper = model.CoverageOf(RectUv{0.0, 4.0, 2.1, 4.0});
  EXPECT_GT(lower.covered_fraction, 0.95);
  EXPECT_LT(upper.covered_fraction, 0.05);
  const std::vector<RegionCoverage> least = model.LeastCovered(1.0, 0.5, 2);
  ASSERT_EQ(least.size(), 2U);
  EXPECT_GE(least[0].region.v_min_m, 2.0);
  try {
    model.CoverageOf(RectUv{1.0, 0.5, 0.0, 1.0});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("TwinModel::CoverageOf: region [1, 0.5] x [0, 1] is not valid"));
  }
  try {
    model.LeastCovered(1.0, 0.5, 0);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("k = 0 is not valid; expected k >= 1"));
  }
  try {
    model.CertaintyAtUv(Uv(std::numeric_limits<double>::quiet_NaN(), 1.0));
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("uv_S = (nan, 1) is not finite"));
  }
}

TEST_F(TwinModelTest, EvaluateUsesTheGroundTruth) {
  TwinModelParams params = Params();
  params.ground_truth_uv_S = {Uv(2.0, 3.0), Uv(1.0, 1.0), Uv(3.5, 0.5)};
  TwinModel model(surface_, params);
  model.IngestReport(Report(1, 0, Uv(2.0, 3.1), 40.0, {RobotId(1), RobotId(2)}), kT0);
  const TruthEvaluation e = model.Evaluate();
  ASSERT_EQ(e.per_source.size(), 1U);
  EXPECT_NEAR(e.per_source[0].error_m, 0.1, 1e-9);
  ASSERT_EQ(e.per_truth.size(), 3U);
  EXPECT_DOUBLE_EQ(e.per_truth[0].time_found_s, 40.0);
}

TEST_F(TwinModelTest, ExportOtWritesAnOctomapFile) {
  TwinModel model(surface_, Params());
  model.IngestSample(Sample(1, 0, Uv(2.0, 2.0), 1.0), kT0);
  const std::string bytes = model.ExportOt();
  EXPECT_EQ(bytes.rfind("# Octomap OcTree file", 0), 0U);
  EXPECT_GT(bytes.size(), 1000U);
}

TEST_F(TwinModelTest, InvalidParamsThrowNamingTheField) {
  TwinModelParams params = Params();
  params.completion_coverage = 1.5;
  try {
    TwinModel model(surface_, params);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("TwinModelParams.completion_coverage = 1.5 is not valid"));
  }
  params = Params();
  params.ground_truth_uv_S = {Uv(5.0, 1.0)};
  try {
    TwinModel model(surface_, params);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ground_truth_uv_S[0] = (5, 1) is not valid"));
  }
}

TEST_F(TwinModelTest, RestoreRefusesASnapshotOfAnotherMission) {
  TwinModel model(surface_, Params());
  model.IngestSample(Sample(1, 0, Uv(2.0, 2.0), 1.0), kT0);
  TwinModelSnapshot snapshot = model.Snapshot();
  snapshot.mission_id = MissionId(3);
  TwinModel fresh(surface_, Params());
  try {
    fresh.Restore(snapshot);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the snapshot is for mission 3; this twin runs mission 7"));
  }
  EXPECT_EQ(fresh.map().covered_cells(), 0U);
  EXPECT_EQ(fresh.counters().samples_accepted, 0U);
}

}  // namespace
}  // namespace swarmtwin
