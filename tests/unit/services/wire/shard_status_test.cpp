// The one mission view of a twin sharded by region: statuses merged as an unsharded twin's.
#include "services/wire/shard_status.hpp"

#include "services/common/error.hpp"

#include <gtest/gtest.h>

namespace swarmtwin::wire {
namespace {

msg::MissionStatus Shard(std::uint16_t index, std::uint16_t count, double covered_m2, double total_m2) {
  msg::MissionStatus s;
  s.mission_id(3);
  s.shard_index(index);
  s.shard_count(count);
  s.phase(msg::MISSION_PHASE_RUNNING);
  s.covered_area_m2(covered_m2);
  s.total_area_m2(total_m2);
  s.coverage_fraction(covered_m2 / total_m2);
  s.mean_certainty(covered_m2 / total_m2);
  s.covered_cells(static_cast<std::uint32_t>(covered_m2 * 100));
  s.total_cells(static_cast<std::uint32_t>(total_m2 * 100));
  s.coverage_threshold(0.8);
  s.samples_accepted(1000 + index);
  s.states_accepted(50 + index);
  s.robots_alive(4);
  s.dds_samples_lost(2);
  s.elapsed_s(100.0 + index);
  return s;
}

TEST(MergeShardStatuses, AddsTheDisjointCellsAndWeighsTheFractionsByArea) {
  const MergedStatus merged = MergeShardStatuses({Shard(0, 2, 3.0, 4.0), Shard(1, 2, 1.0, 12.0)});
  EXPECT_TRUE(merged.missing_shards.empty());
  const msg::MissionStatus& s = merged.status;
  EXPECT_EQ(s.shard_count(), 2);
  EXPECT_DOUBLE_EQ(s.total_area_m2(), 16.0);
  EXPECT_DOUBLE_EQ(s.covered_area_m2(), 4.0);
  EXPECT_DOUBLE_EQ(s.coverage_fraction(), 0.25);
  EXPECT_DOUBLE_EQ(s.mean_certainty(), 0.25);
  EXPECT_EQ(s.covered_cells(), 400u);
  EXPECT_EQ(s.total_cells(), 1600u);
  // Every shard takes every record: the most advanced, not the sum.
  EXPECT_EQ(s.samples_accepted(), 1001u);
  EXPECT_EQ(s.states_accepted(), 51u);
  EXPECT_EQ(s.robots_alive(), 4u);
  EXPECT_DOUBLE_EQ(s.elapsed_s(), 101.0);
  // Each shard's own middleware: the sum.
  EXPECT_EQ(s.dds_samples_lost(), 4u);
  EXPECT_EQ(s.phase(), msg::MISSION_PHASE_RUNNING);
  EXPECT_DOUBLE_EQ(s.time_complete_s(), -1.0);
}

TEST(MergeShardStatuses, IsCompleteWhenTheUnionReachesTheThresholdEvenIfAShardHasNot) {
  auto a = Shard(0, 2, 4.0, 4.0);
  a.phase(msg::MISSION_PHASE_COMPLETE);
  a.time_complete_s(90.0);
  const MergedStatus merged = MergeShardStatuses({a, Shard(1, 2, 3.0, 4.0)});  // 7 of 8 m²
  EXPECT_EQ(merged.status.phase(), msg::MISSION_PHASE_COMPLETE);
  EXPECT_DOUBLE_EQ(merged.status.time_complete_s(), 101.0) << "the latest elapsed time: an upper bound";
}

TEST(MergeShardStatuses, ListsTheShardsNotHeardAndIsNotCompleteWithoutThem) {
  auto a = Shard(0, 3, 4.0, 4.0);
  const MergedStatus merged = MergeShardStatuses({a});
  EXPECT_EQ(merged.missing_shards, (std::vector<int>{1, 2}));
  EXPECT_EQ(DescribeMissing(merged), "shards 1, 2 of 3 are missing: their cells are not counted");
  EXPECT_NE(merged.status.phase(), msg::MISSION_PHASE_COMPLETE);
}

TEST(MergeShardStatuses, RefusesShardsOfDifferentCountsNamingBoth) {
  try {
    MergeShardStatuses({Shard(0, 2, 1.0, 2.0), Shard(1, 3, 1.0, 2.0)});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "MergeShardStatuses: a status of mission 3, shard 1 of 3 among those of mission 3 with 2 shards; "
              "expected the shards of one sharded twin");
  }
}

TEST(MergeShardStatuses, AnUnshardedTwinPassesThrough) {
  auto s = Shard(0, 0, 1.0, 2.0);  // a writer that predates sharding: count 0
  const MergedStatus merged = MergeShardStatuses({s});
  EXPECT_TRUE(merged.missing_shards.empty());
  EXPECT_EQ(merged.status.shard_count(), 1);
  EXPECT_DOUBLE_EQ(merged.status.coverage_fraction(), 0.5);
}

TEST(ShardStatusBoard, KeepsTheLatestOfEachShardAndStartsAfreshWhenResharded) {
  ShardStatusBoard board;
  EXPECT_EQ(board.Update(Shard(1, 2, 1.0, 4.0)).missing_shards, (std::vector<int>{0}));
  EXPECT_TRUE(board.Update(Shard(0, 2, 1.0, 4.0)).missing_shards.empty());
  const MergedStatus later = board.Update(Shard(1, 2, 3.0, 4.0));
  EXPECT_DOUBLE_EQ(later.status.covered_area_m2(), 4.0);
  EXPECT_EQ(board.Update(Shard(0, 3, 1.0, 4.0)).missing_shards, (std::vector<int>{1, 2}));
}

TEST(ShardStatusBoard, NamesAShardThatStoppedSilentAndKeepsCountingItsLastCells) {
  using namespace std::chrono_literals;
  ShardStatusBoard board(5s);
  const auto t0 = ShardStatusBoard::Clock::time_point{} + 100s;
  board.Update(Shard(0, 2, 1.0, 4.0), t0);
  board.Update(Shard(1, 2, 3.0, 4.0), t0);
  // Shard 1 stops; shard 0 goes on reporting.
  const MergedStatus at_5s = board.Update(Shard(0, 2, 2.0, 4.0), t0 + 5s);
  EXPECT_TRUE(at_5s.silent_shards.empty());
  const MergedStatus after = board.Update(Shard(0, 2, 2.0, 4.0), t0 + 6s);
  EXPECT_EQ(after.silent_shards, (std::vector<int>{1}));
  EXPECT_TRUE(after.missing_shards.empty());
  EXPECT_DOUBLE_EQ(after.status.covered_area_m2(), 5.0);  // shard 1's 3 m² as last reported
  EXPECT_EQ(DescribeSilent(after, 5s),
            "shard 1 of 2 is silent (no status for more than 5 s): its cells are counted as last reported");
  // Both silent, seen without a new status.
  EXPECT_EQ(board.Current(t0 + 12s)->silent_shards, (std::vector<int>{0, 1}));
  // Both heard again: neither is silent.
  EXPECT_EQ(board.Update(Shard(0, 2, 2.0, 4.0), t0 + 13s).silent_shards, (std::vector<int>{1}));
  EXPECT_TRUE(board.Update(Shard(1, 2, 3.5, 4.0), t0 + 13s).silent_shards.empty());
  EXPECT_EQ(DescribeSilent(*board.Current(t0 + 13s), 5s), "");
}

TEST(ShardStatusBoard, LeavesAShardWhoseWriterIsNotAliveOutOfTheTotalsAndMergesItAgainWhenItWrites) {
  using namespace std::chrono_literals;
  ShardStatusBoard board(5s);
  const auto t0 = ShardStatusBoard::Clock::time_point{} + 100s;
  board.Update(Shard(0, 2, 1.0, 4.0), t0);
  board.Update(Shard(1, 2, 3.0, 4.0), t0);
  // Shard 1's writer loses its liveliness: it is missing, its last 3 m² are not counted.
  EXPECT_TRUE(board.SetAlive(Shard(1, 2, 3.0, 4.0), false));
  EXPECT_FALSE(board.SetAlive(Shard(1, 2, 3.0, 4.0), false));  // no change
  const MergedStatus down = *board.Current(t0 + 1s);
  EXPECT_EQ(down.missing_shards, (std::vector<int>{1}));
  EXPECT_TRUE(down.silent_shards.empty());
  EXPECT_DOUBLE_EQ(down.status.covered_area_m2(), 1.0);
  EXPECT_DOUBLE_EQ(down.status.total_area_m2(), 4.0);
  EXPECT_NE(down.status.phase(), msg::MISSION_PHASE_COMPLETE);
  EXPECT_EQ(DescribeMissing(down), "shard 1 of 2 is missing: its cells are not counted");
  // Long gone, it is still missing, never silent.
  EXPECT_EQ(board.Update(Shard(0, 2, 1.5, 4.0), t0 + 60s).missing_shards, (std::vector<int>{1}));
  EXPECT_TRUE(board.Current(t0 + 60s)->silent_shards.empty());
  // Restarted, it writes again: merged again.
  const MergedStatus back = board.Update(Shard(1, 2, 3.5, 4.0), t0 + 61s);
  EXPECT_TRUE(back.missing_shards.empty());
  EXPECT_DOUBLE_EQ(back.status.covered_area_m2(), 5.0);
  EXPECT_FALSE(board.SetAlive(Shard(1, 2, 3.5, 4.0), true));
}

TEST(ShardStatusBoard, WithNoShardAliveKeepsTheLastFiguresAndJudgesSilenceByArrival) {
  using namespace std::chrono_literals;
  ShardStatusBoard board(5s);
  const auto t0 = ShardStatusBoard::Clock::time_point{} + 100s;
  board.Update(Shard(0, 2, 1.0, 4.0), t0);
  board.Update(Shard(1, 2, 3.0, 4.0), t0);
  EXPECT_TRUE(board.SetAlive(Shard(0, 2, 1.0, 4.0), false));
  EXPECT_TRUE(board.SetAlive(Shard(1, 2, 3.0, 4.0), false));
  const MergedStatus none = *board.Current(t0 + 6s);
  EXPECT_TRUE(none.missing_shards.empty());
  EXPECT_DOUBLE_EQ(none.status.covered_area_m2(), 4.0);
  EXPECT_EQ(none.silent_shards, (std::vector<int>{0, 1}));
}

TEST(ShardStatusBoard, SetAliveIgnoresAShardItDoesNotHold) {
  ShardStatusBoard board;
  EXPECT_FALSE(board.SetAlive(Shard(0, 2, 1.0, 4.0), false));  // nothing held
  board.Update(Shard(0, 2, 1.0, 4.0));
  EXPECT_FALSE(board.SetAlive(Shard(1, 2, 1.0, 4.0), false));  // never heard
  auto other = Shard(0, 2, 1.0, 4.0);
  other.mission_id(9);
  EXPECT_FALSE(board.SetAlive(other, false));  // another mission
  EXPECT_TRUE(board.Current()->missing_shards == (std::vector<int>{1}));
}

TEST(ShardStatusBoard, SaysThatAnUnshardedTwinIsSilentAndHasNoViewBeforeAnyStatus) {
  using namespace std::chrono_literals;
  ShardStatusBoard board(2s);
  EXPECT_FALSE(board.Current().has_value());
  const auto t0 = ShardStatusBoard::Clock::time_point{} + 100s;
  board.Update(Shard(0, 1, 1.0, 4.0), t0);
  const auto later = board.Current(t0 + 3s);
  ASSERT_TRUE(later);
  EXPECT_EQ(later->silent_shards, (std::vector<int>{0}));
  EXPECT_EQ(DescribeSilent(*later, 2s),
            "the twin is silent (no status for more than 2 s): its figures are as last reported");
}

msg::CoverageTile Tile(std::uint16_t shard, std::uint64_t version, std::vector<std::uint8_t> levels) {
  msg::CoverageTile t;
  t.tile_id(4);
  t.mission_id(1);
  t.shard_index(shard);
  t.version(version);
  t.certainty(levels);
  return t;
}

TEST(ShardTileBoard, MergesABoundaryTilePixelByPixelAndItsVersionGrowsWithEitherShard) {
  ShardTileBoard board;
  const auto first = board.Update(Tile(0, 5, {10, 20, 255, 255}));
  ASSERT_TRUE(first);
  EXPECT_EQ(first->certainty(), (std::vector<std::uint8_t>{10, 20, 255, 255}));
  const auto both = board.Update(Tile(1, 7, {255, 255, 30, 255}));
  ASSERT_TRUE(both);
  EXPECT_EQ(both->certainty(), (std::vector<std::uint8_t>{10, 20, 30, 255}));
  EXPECT_EQ(both->version(), 12u);
  const auto newer = board.Update(Tile(0, 6, {40, 20, 255, 255}));
  ASSERT_TRUE(newer);
  EXPECT_EQ(newer->certainty(), (std::vector<std::uint8_t>{40, 20, 30, 255}));
  EXPECT_GT(newer->version(), both->version());
}

TEST(ShardTileBoard, DropsAReplayedOlderVersionOfAShardsTile) {
  ShardTileBoard board;
  ASSERT_TRUE(board.Update(Tile(0, 5, {10, 20, 255, 255})));
  EXPECT_FALSE(board.Update(Tile(0, 4, {0, 0, 255, 255})));
}

TEST(MergeRegionCoverage, WeighsThePartsByArea) {
  msg::RegionCoverage a;
  a.covered_fraction(1.0);
  a.mean_certainty(1.0);
  a.cells(10);
  a.area_m2(1.0);
  msg::RegionCoverage b;
  b.covered_fraction(0.0);
  b.mean_certainty(0.5);
  b.cells(30);
  b.area_m2(3.0);
  const msg::RegionCoverage merged = MergeRegionCoverage({a, b});
  EXPECT_EQ(merged.cells(), 40u);
  EXPECT_DOUBLE_EQ(merged.area_m2(), 4.0);
  EXPECT_DOUBLE_EQ(merged.covered_fraction(), 0.25);
  EXPECT_DOUBLE_EQ(merged.mean_certainty(), 0.625);
}

}  // namespace
}  // namespace swarmtwin::wire
