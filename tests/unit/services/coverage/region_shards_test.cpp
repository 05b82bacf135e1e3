// Region shards: each sample goes to every shard it can raise a cell of, so the shards' owned cells
// together are the single-twin map cell by cell.
#include "services/coverage/region_shards.hpp"

#include "services/common/error.hpp"
#include "services/coverage/coverage_map.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace swarmtwin {
namespace {

TEST(ParseShard, ReadsKOfM) {
  const ShardId id = ParseShard("2/4");
  EXPECT_EQ(id.index, 2);
  EXPECT_EQ(id.count, 4);
}

TEST(ParseShard, RejectsAnIndexOutsideTheCountNamingTheForm) {
  for (const char* bad : {"4/4", "-1/4", "1/0", "1", "a/b", "1/300", "1/4x"}) {
    try {
      ParseShard(bad);
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_EQ(std::string(e.what()),
                std::string("--shard: expected K/M with integers 0 <= K < M <= 256, got \"") + bad + "\"");
    }
  }
}

TEST(RegionShards, RejectsAZeroCountNamingTheRange) {
  try {
    RegionShards(10.0, 0, 0.3, false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "RegionShards: shard count must be in [1, 256], got 0");
  }
}

TEST(RegionShards, ASampleNearABoundaryGoesToBothStripsOwnerFirst) {
  const RegionShards shards(9.0, 3, 0.3, false);
  EXPECT_EQ(shards.ShardsTouching(Uv(1.5, 0.0)), (std::vector<int>{0}));
  EXPECT_EQ(shards.ShardsTouching(Uv(2.8, 0.0)), (std::vector<int>{0, 1}));
  EXPECT_EQ(shards.ShardsTouching(Uv(3.1, 0.0)), (std::vector<int>{1, 0}));
  EXPECT_EQ(shards.ShardsTouching(Uv(8.9, 0.0)), (std::vector<int>{2}));  // no wrap on an open patch
}

TEST(RegionShards, OnAClosedCylinderTheLastStripNeighboursTheFirst) {
  const RegionShards shards(9.0, 3, 0.3, true);
  EXPECT_EQ(shards.ShardsTouching(Uv(8.9, 0.0)), (std::vector<int>{2, 0}));
  EXPECT_EQ(shards.ShardsTouching(Uv(0.1, 0.0)), (std::vector<int>{0, 2}));
  EXPECT_EQ(shards.OwnerOf(Uv(9.5, 0.0)), 0);
}

TEST(RegionShards, StripsNarrowerThanTheMarginReachSeveral) {
  const RegionShards shards(1.0, 10, 0.22, false);
  auto touched = shards.ShardsTouching(Uv(0.55, 0.0));
  std::sort(touched.begin(), touched.end());
  EXPECT_EQ(touched, (std::vector<int>{3, 4, 5, 6, 7}));
}

// Applies seeded samples to one map, and to M shard maps as ShardsTouching says (or, with
// owner_only, to the owner alone); returns the cells whose owner's certainty differs from the
// single map's.
std::size_t OwnedCellsDiffering(const Surface& surface, int m, bool owner_only) {
  const CoverageMapParams params{};
  const RegionShards shards(surface, m, params.sensor.cutoff_m());
  CoverageMap single(surface, params);
  std::vector<CoverageMap> shard_maps;
  for (int k = 0; k < m; ++k) shard_maps.push_back(single.Clone());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, surface.u_length_m());
  std::uniform_real_distribution<double> v(0.0, surface.v_length_m());
  for (int i = 0; i < 400; ++i) {
    const Uv uv(u(rng), v(rng));
    single.Observe(uv);
    const auto touched = shards.ShardsTouching(uv);
    for (const int k : touched) {
      shard_maps[static_cast<std::size_t>(k)].Observe(uv);
      if (owner_only) break;
    }
  }
  std::size_t differing = 0;
  std::vector<ShardCoverage> coverage(static_cast<std::size_t>(m));
  for (std::size_t i = 0; i < single.cell_count(); ++i) {
    const auto owner = static_cast<std::size_t>(shards.OwnerOf(single.cell(i).uv_S));
    const double c = shard_maps[owner].certainty(i);
    differing += c == single.certainty(i) ? 0 : 1;
    coverage[owner].total_area_m2 += single.cell(i).area_m2;
    coverage[owner].covered_area_m2 += c >= params.covered_threshold ? single.cell(i).area_m2 : 0.0;
  }
  if (!owner_only) {
    EXPECT_NEAR(MergedCoveredFraction(coverage), single.covered_fraction(), 1e-12);
  }
  return differing;
}

TEST(RegionShards, OwnedCellsOfAllShardsEqualTheSingleMapCellByCell) {
  const PlaneSurface plane(6.0, 2.0);
  EXPECT_EQ(OwnedCellsDiffering(plane, 4, /*owner_only=*/false), 0u);
  const CylinderSurface closed(1.0, 2.0 * 3.141592653589793, 2.0);
  EXPECT_EQ(OwnedCellsDiffering(closed, 3, /*owner_only=*/false), 0u);
}

TEST(RegionShards, ApplyingSamplesOnlyAtTheirOwnerLosesBoundaryCells) {
  // The margin is what makes the merge exact: without it cells next to a boundary fall short.
  const PlaneSurface plane(6.0, 2.0);
  EXPECT_GT(OwnedCellsDiffering(plane, 4, /*owner_only=*/true), 0u);
}

CoverageMapParams ShardParams(int index, int count) {
  CoverageMapParams params;
  params.shard = ShardId{index, count};
  return params;
}

// Every cell of every shard is the single map's cell of the same voxel, with the same
// representative point and area, and together the shards hold every cell once.
void ExpectShardsPartitionTheCells(const Surface& surface, int count) {
  const CoverageMap single(surface, CoverageMapParams{});
  const RegionShards shards(surface, count, 0.0);
  std::size_t cells = 0;
  for (int k = 0; k < count; ++k) {
    const CoverageMap shard(surface, ShardParams(k, count));
    for (std::size_t i = 0; i < shard.cell_count(); ++i) {
      const CoverageCell& cell = shard.cell(i);
      EXPECT_EQ(shards.OwnerOf(cell.uv_S), k);
      const auto same = single.CellAtUv(cell.uv_S);
      ASSERT_TRUE(same.has_value());
      EXPECT_EQ(single.cell(*same).center_W, cell.center_W);
      EXPECT_EQ(single.cell(*same).uv_S, cell.uv_S);
      EXPECT_NEAR(single.cell(*same).area_m2, cell.area_m2, 1e-12);
    }
    cells += shard.cell_count();
  }
  EXPECT_EQ(cells, single.cell_count());
}

TEST(ShardMap, HoldsExactlyTheCellsItsStripOwns) {
  // Strip boundaries inside voxels (not on the voxel grid): 72° around the cylinder, 6/7 m.
  ExpectShardsPartitionTheCells(CylinderSurface(1.0, 2.0 * 3.141592653589793, 2.0), 5);
  PlaneSurface plane(6.0, 2.0);
  plane.AddObstacle(RectUv{0.43, 1.07, 0.5, 1.2});  // across the boundary at u = 6/7
  ExpectShardsPartitionTheCells(plane, 7);
}

std::string OtOf(const CoverageMap& map) {
  std::ostringstream out;
  map.WriteOt(out);
  return out.str();
}

// Observes `count` seeded uniform samples of the surface in every map.
void ObserveSamples(const Surface& surface, unsigned seed, int count, const std::vector<CoverageMap*>& maps) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, surface.u_length_m());
  std::uniform_real_distribution<double> v(0.0, surface.v_length_m());
  for (int i = 0; i < count; ++i) {
    const Uv uv(u(rng), v(rng));
    for (CoverageMap* map : maps) map->Observe(uv);
  }
}

TEST(ShardMap, ShardsObservingEverySampleMergeToTheSingleMapCellByCell) {
  // As a sharded twin: every shard sees every sample and raises the cells it holds.
  const PlaneSurface plane(6.0, 2.0);
  constexpr int kShards = 4;
  CoverageMap single(plane, CoverageMapParams{});
  std::vector<CoverageMap> shard_maps;
  for (int k = 0; k < kShards; ++k) shard_maps.emplace_back(plane, ShardParams(k, kShards));
  std::vector<CoverageMap*> maps{&single};
  for (auto& shard : shard_maps) maps.push_back(&shard);
  ObserveSamples(plane, 11, 600, maps);
  std::vector<std::string> files;
  std::vector<ShardCoverage> coverage;
  std::size_t covered = 0;
  for (const auto& shard : shard_maps) {
    std::ostringstream out;
    shard.WriteOt(out);
    files.push_back(out.str());
    coverage.push_back({shard.covered_fraction() * shard.area_m2(), shard.area_m2()});
    covered += shard.covered_cells();
  }
  EXPECT_EQ(covered, single.covered_cells());
  EXPECT_NEAR(MergedCoveredFraction(coverage), single.covered_fraction(), 1e-12);
  CoverageMap merged(plane, CoverageMapParams{});
  std::istringstream in(MergeShardOt(files));
  merged.RaiseFromOt(in);
  for (std::size_t i = 0; i < single.cell_count(); ++i) {
    ASSERT_NEAR(merged.certainty(i), single.certainty(i), 2e-6) << "cell " << i;
  }
}

TEST(ShardMap, AShardOutsideItsCountIsRefusedNamingTheValidForm) {
  const PlaneSurface plane(1.0, 1.0);
  try {
    CoverageMap(plane, ShardParams(2, 2));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "CoverageMap: params.shard = 2/2 is not valid; expected K/M with integers 0 <= K < M <= 256");
  }
}

TEST(MergeShardOt, DisjointStripsMergeToTheSingleMapsOtByteForByte) {
  // Every node, inner values included, as the single map writes it: the strips' subtrees are
  // grafted whole, and the nodes above them take the largest value of their children.
  const PlaneSurface plane(6.0, 2.0);
  const CylinderSurface closed(1.0, 2.0 * 3.141592653589793, 2.0);  // strip 4 wraps onto strip 0
  for (const auto& [surface, count] : {std::pair<const Surface*, int>{&plane, 4}, {&closed, 5}}) {
    CoverageMap single(*surface, CoverageMapParams{});
    std::vector<CoverageMap> shard_maps;
    for (int k = 0; k < count; ++k) shard_maps.emplace_back(*surface, ShardParams(k, count));
    std::vector<CoverageMap*> maps{&single};
    for (auto& shard : shard_maps) maps.push_back(&shard);
    ObserveSamples(*surface, 5, 300, maps);
    std::vector<std::string> files;
    for (const auto& shard : shard_maps) files.push_back(OtOf(shard));
    EXPECT_EQ(MergeShardOt(files), OtOf(single)) << count << " strips";
    std::reverse(files.begin(), files.end());
    EXPECT_EQ(MergeShardOt(files), OtOf(single)) << count << " strips, last first";
  }
}

TEST(MergeShardOt, FilesSharingEveryCellMergeToTheMapThatSawAllTheirSamples) {
  // Coverage is a max register: the cell-wise larger certainty is what one map that saw both
  // sample sets holds.
  const PlaneSurface plane(3.0, 2.0);
  CoverageMap first(plane, CoverageMapParams{});
  CoverageMap second(plane, CoverageMapParams{});
  CoverageMap both(plane, CoverageMapParams{});
  ObserveSamples(plane, 1, 150, {&first, &both});
  ObserveSamples(plane, 2, 150, {&second, &both});
  EXPECT_EQ(MergeShardOt({OtOf(first), OtOf(second)}), OtOf(both));
  EXPECT_EQ(MergeShardOt({OtOf(second), OtOf(first), OtOf(second)}), OtOf(both));
}

TEST(MergeShardOt, AStripSharingCellsWithAWholeMapRaisesThemToTheLargerCertainty) {
  const PlaneSurface plane(6.0, 2.0);
  CoverageMap whole(plane, CoverageMapParams{});
  CoverageMap strip(plane, ShardParams(1, 2));
  ObserveSamples(plane, 3, 200, {&whole});
  ObserveSamples(plane, 4, 200, {&strip});
  std::vector<double> expected(whole.cell_count());
  for (std::size_t i = 0; i < whole.cell_count(); ++i) expected[i] = whole.certainty(i);
  std::size_t raised = 0;
  for (std::size_t j = 0; j < strip.cell_count(); ++j) {
    const std::size_t i = whole.CellAtUv(strip.cell(j).uv_S).value();
    raised += strip.certainty(j) > expected[i] ? 1 : 0;
    expected[i] = std::max(expected[i], strip.certainty(j));
  }
  ASSERT_GT(raised, 0u);  // the case is shown: some cells are larger in the strip's file
  ASSERT_LT(raised, strip.cell_count());
  for (const auto& files : {std::vector<std::string>{OtOf(whole), OtOf(strip)},
                            std::vector<std::string>{OtOf(strip), OtOf(whole)}}) {
    CoverageMap merged(plane, CoverageMapParams{});
    std::istringstream in(MergeShardOt(files));
    merged.RaiseFromOt(in);
    for (std::size_t i = 0; i < merged.cell_count(); ++i) {
      ASSERT_NEAR(merged.certainty(i), expected[i], 2e-6) << "cell " << i;
    }
  }
}

TEST(MergeShardOt, AnEmptyTreeAddsNoCells) {
  const PlaneSurface plane(1.0, 1.0);
  CoverageMap map(plane, CoverageMapParams{});
  ObserveSamples(plane, 6, 20, {&map});
  std::ostringstream empty;
  octomap::OcTree(CoverageMapParams{}.resolution_m).write(empty);
  EXPECT_EQ(MergeShardOt({empty.str(), OtOf(map), empty.str()}), OtOf(map));
  EXPECT_EQ(MergeShardOt({empty.str()}), empty.str());
}

TEST(MergeShardOt, InnerNodesTakeTheLargestChildEvenWhereAFileLeftThemStale) {
  // Lazily set cells leave the inner nodes at octomap's initial 0 log-odds until
  // updateInnerOccupancy; the merge sets them as that would.
  octomap::OcTree tree(CoverageMapParams{}.resolution_m);
  for (int i = 0; i < 5; ++i) {
    tree.setNodeValue(octomap::OcTreeKey(static_cast<octomap::key_type>(32700 + 9 * i), 32768, 32768),
                      -3.0f + 0.5f * static_cast<float>(i), /*lazy_eval=*/true);
  }
  std::ostringstream stale;
  tree.write(stale);
  tree.updateInnerOccupancy();
  std::ostringstream updated;
  tree.write(updated);
  ASSERT_NE(stale.str(), updated.str());
  EXPECT_EQ(MergeShardOt({stale.str()}), updated.str());
  EXPECT_EQ(MergeShardOt({stale.str(), stale.str()}), updated.str());
}

// An .ot of eight sibling cells of equal value pruned into one 0.2 m leaf (at depth 15).
std::string PrunedOt(double resolution_m) {
  octomap::OcTree tree(resolution_m);
  for (unsigned i = 0; i < 8; ++i) {
    const octomap::OcTreeKey key(static_cast<octomap::key_type>(32768 + (i & 1u)),
                                 static_cast<octomap::key_type>(32768 + (i >> 1 & 1u)),
                                 static_cast<octomap::key_type>(32768 + (i >> 2 & 1u)));
    tree.setNodeValue(key, 0.5f, /*lazy_eval=*/true);
  }
  tree.prune();
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

TEST(MergeShardOt, RefusesALeafAboveFullDepthNamingTheFile) {
  const PlaneSurface plane(1.0, 1.0);
  const std::string good = OtOf(CoverageMap(plane, CoverageMapParams{}));
  const std::string pruned = PrunedOt(CoverageMapParams{}.resolution_m);
  const std::string rule =
      "a voxel of size 0.2 m is not a cell (cells are 0.1 m voxels at full depth); expected a file "
      "written by CoverageMap::WriteOt";
  for (const auto& [files, index] : {std::pair{std::vector<std::string>{good, pruned}, 1},
                                     std::pair{std::vector<std::string>{pruned, good}, 0}}) {
    try {
      MergeShardOt(files);
      FAIL() << "file " << index;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_EQ(std::string(e.what()), "MergeShardOt: file " + std::to_string(index) + ": " + rule);
    }
  }
}

TEST(MergeShardOt, RefusesAFileOfAnotherResolutionNamingBoth) {
  const PlaneSurface plane(1.0, 1.0);
  CoverageMapParams coarse;
  coarse.resolution_m = 0.2;
  try {
    MergeShardOt({OtOf(CoverageMap(plane, CoverageMapParams{})), OtOf(CoverageMap(plane, coarse))});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "MergeShardOt: file 1: its resolution 0.2 m differs from file 0's 0.1 m");
  }
}

TEST(MergeShardOt, NamesTheFileThatIsNotAnOt) {
  const PlaneSurface plane(1.0, 1.0);
  std::ostringstream out;
  CoverageMap(plane, CoverageMapParams{}).WriteOt(out);
  try {
    MergeShardOt({out.str(), "not an octree"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("MergeShardOt: file 1: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarmtwin
