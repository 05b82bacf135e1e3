#include "services/coverage/coverage_map.hpp"

#include "services/common/atomic_file.hpp"
#include "services/common/error.hpp"

#include "tests/support/error_message.hpp"

#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

namespace swarmtwin {
namespace {

constexpr double kPi = std::numbers::pi;

using test::ErrorMessage;

std::vector<Uv> RandomInspectable(const Surface& s, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, s.u_length_m());
  std::uniform_real_distribution<double> v(0.0, s.v_length_m());
  std::vector<Uv> result;
  while (static_cast<int>(result.size()) < n) {
    const Uv uv(u(rng), v(rng));
    if (s.IsInspectable(uv)) result.push_back(uv);
  }
  return result;
}

std::vector<double> Certainties(const CoverageMap& map) {
  std::vector<double> result(map.cell_count());
  for (std::size_t i = 0; i < map.cell_count(); ++i) result[i] = map.certainty(i);
  return result;
}

// Scenario II-like surface: the paper's 4 m x 4 m patch of a radius-4 m cylinder with ridges.
std::unique_ptr<CylinderSurface> PaperCylinderWithObstacles() {
  auto s = std::make_unique<CylinderSurface>(4.0, 4.0, 4.0);
  s->AddObstacle(RectUv{1.5, 2.5, 1.8, 2.2});
  s->AddObstacle(RectUv{0.3, 0.5, 2.5, 3.5});
  return s;
}

TEST(SensorModelTest, GaussianWithCutoff) {
  const SensorModelParams sensor;  // sigma 0.1, peak 1, cutoff 3 sigma
  EXPECT_DOUBLE_EQ(sensor.CertaintyAt(0.0), 1.0);
  EXPECT_NEAR(sensor.CertaintyAt(0.1), std::exp(-0.5), 1e-15);
  EXPECT_NEAR(sensor.CertaintyAt(-0.1), std::exp(-0.5), 1e-15);
  EXPECT_NEAR(sensor.cutoff_m(), 0.3, 1e-15);
  EXPECT_EQ(sensor.CertaintyAt(0.31), 0.0);
  EXPECT_NEAR(sensor.SweepWidth(0.5), 2 * 0.1 * std::sqrt(2 * std::log(2.0)), 1e-15);
  EXPECT_EQ(sensor.SweepWidth(1.5), 0.0);
  EXPECT_NEAR(sensor.SweepWidth(1e-9), 0.6, 1e-15);  // never wider than twice the cutoff
}

TEST(CoverageMapTest, PlaneCellsAreTheVoxelGrid) {
  const PlaneSurface s(4.0, 4.0);
  const CoverageMap map(s, CoverageMapParams{});
  ASSERT_EQ(map.cell_count(), 1600u);  // 40 x 40 cells of 10 cm, as in the paper
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    const CoverageCell& c = map.cell(i);
    // The representative point is the surface point nearest the voxel centre: straight below.
    EXPECT_NEAR(c.uv_S.x(), c.center_W.x(), 1e-9);
    EXPECT_NEAR(c.uv_S.y(), c.center_W.y(), 1e-9);
    EXPECT_NEAR(c.center_W.z(), 0.05, 1e-9);
    EXPECT_NEAR(std::fmod(c.uv_S.x() + 1e-9, 0.1), 0.05, 1e-6);
    EXPECT_EQ(map.CellAtUv(c.uv_S), std::optional<std::size_t>(i));
  }
  EXPECT_EQ(map.covered_fraction(), 0.0);
  EXPECT_EQ(map.mean_certainty(), 0.0);
}

TEST(CoverageMapTest, CylinderCellsContainTheirSurfacePoints) {
  const auto s = PaperCylinderWithObstacles();
  const CoverageMap map(*s, CoverageMapParams{});
  EXPECT_GT(map.cell_count(), 1400u);
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    const CoverageCell& c = map.cell(i);
    EXPECT_TRUE(s->IsInspectable(c.uv_S)) << i;
    const Eigen::Vector3d offset = s->PointAt(c.uv_S) - c.center_W;
    EXPECT_LE(offset.cwiseAbs().maxCoeff(), 0.05 + 1e-9) << i;
  }
  // Every inspectable point falls in a cell whose voxel holds it.
  for (const Uv& uv : RandomInspectable(*s, 2000, 11)) {
    const std::optional<std::size_t> i = map.CellAtUv(uv);
    ASSERT_TRUE(i.has_value()) << uv.transpose();
    const Eigen::Vector3d offset = s->PointAt(uv) - map.cell(*i).center_W;
    EXPECT_LE(offset.cwiseAbs().maxCoeff(), 0.05 + 1e-9);
  }
}

TEST(CoverageMapTest, EveryVoxelTheInspectableSurfaceCrossesIsACell) {
  // Closed cylinders with an obstacle whose edges are off the voxel grid: a millimetre scan
  // finds no inspectable point outside the cell set (thin slivers at voxel corners included).
  for (const double radius : {1.37, 4.0}) {
    CylinderSurface s(radius, 2 * kPi * radius, 0.25);
    s.AddObstacle(RectUv{1.013, 1.478, 0.0, 0.117});
    const CoverageMap map(s, CoverageMapParams{});
    std::size_t missing = 0;
    for (double v = 0.0005; v < 0.25; v += 0.01) {
      for (double u = 0.0005; u < s.u_length_m(); u += 0.001) {
        if (s.IsInspectable(Uv(u, v)) && !map.CellAtUv(Uv(u, v)).has_value()) ++missing;
      }
    }
    EXPECT_EQ(missing, 0u) << "radius " << radius;
  }
}

TEST(CoverageMapTest, ObstacleCellsAreExcluded) {
  const auto s = PaperCylinderWithObstacles();
  const CylinderSurface bare(4.0, 4.0, 4.0);
  const CoverageMap with(*s, CoverageMapParams{});
  const CoverageMap without(bare, CoverageMapParams{});
  EXPECT_LT(with.cell_count(), without.cell_count());
  for (std::size_t i = 0; i < with.cell_count(); ++i) {
    for (const RectUv& obstacle : s->obstacles()) {
      EXPECT_FALSE(obstacle.Contains(with.cell(i).uv_S)) << i;
    }
  }
  // The middle of the 1 m x 0.4 m ridge has no cell.
  EXPECT_FALSE(with.CellAtUv(Uv(2.0, 2.0)).has_value());
  EXPECT_TRUE(without.CellAtUv(Uv(2.0, 2.0)).has_value());
}

TEST(CoverageMapTest, StampedValuesEqualTheSensorModelAtTheCellDistance) {
  const double circumference = 2 * kPi * 4.0;
  const CylinderSurface closed(4.0, circumference, 4.0);
  const PlaneSurface plane(4.0, 4.0);
  for (const Surface* s : {static_cast<const Surface*>(&closed),
                           static_cast<const Surface*>(&plane)}) {
    CoverageMap map(*s, CoverageMapParams{});
    // Near the seam of the closed cylinder (and near a corner of the plane).
    const Uv sample(0.05, 1.23);
    const std::size_t raised = map.Observe(sample);
    std::size_t positive = 0;
    for (std::size_t i = 0; i < map.cell_count(); ++i) {
      const double expected =
          map.params().sensor.CertaintyAt(s->Distance(sample, map.cell(i).uv_S));
      EXPECT_NEAR(map.certainty(i), expected, 1e-12) << s->kind() << " cell " << i;
      if (map.certainty(i) > 0.0) ++positive;
    }
    EXPECT_EQ(raised, positive);
    EXPECT_GT(positive, 10u);
  }
}

// A robot's track: 5 cm steps with random turns, staying on the inspectable surface.
std::vector<Uv> Walk(const Surface& s, int steps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> turn(-0.8, 0.8);
  Uv uv = RandomInspectable(s, 1, seed).front();
  double heading = 0.0;
  std::vector<Uv> track;
  while (static_cast<int>(track.size()) < steps) {
    track.push_back(uv);
    heading += turn(rng);
    const Uv next = s.Normalize(uv + 0.05 * Uv(std::cos(heading), std::sin(heading)));
    if (s.IsInspectable(next)) {
      uv = next;
    } else {
      heading += kPi / 2;
    }
  }
  return track;
}

// Long walks over well-covered ground exercise Observe's shortcuts (the per-cell raise bounds,
// the skipped buckets); the map must still equal the brute-force maximum over every sample, also
// after a round trip through .ot halfway (which rebuilds the bounds).
TEST(CoverageMapTest, WalkedMapEqualsTheBruteForceMaximumOverItsSamples) {
  const CylinderSurface closed(4.0, 2 * kPi * 4.0, 2.0);
  const auto ridged = PaperCylinderWithObstacles();
  const PlaneSurface plane(3.0, 2.0);
  for (const Surface* s : {static_cast<const Surface*>(&closed),
                           static_cast<const Surface*>(ridged.get()),
                           static_cast<const Surface*>(&plane)}) {
    std::vector<Uv> samples;
    for (std::uint64_t robot = 1; robot <= 4; ++robot) {
      const std::vector<Uv> track = Walk(*s, 300, robot);
      samples.insert(samples.end(), track.begin(), track.end());
    }
    CoverageMap map(*s, CoverageMapParams{});
    const std::size_t half = samples.size() / 2;
    for (std::size_t k = 0; k < half; ++k) map.Observe(samples[k]);
    std::stringstream ot;
    map.WriteOt(ot);
    CoverageMap restored(*s, CoverageMapParams{});
    restored.RaiseFromOt(ot);
    for (std::size_t k = half; k < samples.size(); ++k) {
      map.Observe(samples[k]);
      restored.Observe(samples[k]);
    }

    std::size_t covered = 0;
    for (std::size_t i = 0; i < map.cell_count(); ++i) {
      double expected = 0.0;
      for (const Uv& uv : samples) {
        expected = std::max(expected, map.params().sensor.CertaintyAt(s->Distance(uv, map.cell(i).uv_S)));
      }
      ASSERT_NEAR(map.certainty(i), expected, 1e-12) << s->kind() << " cell " << i;
      // .ot stores log-odds as floats.
      ASSERT_NEAR(restored.certainty(i), expected, 1e-6) << s->kind() << " cell " << i;
      if (expected >= map.params().covered_threshold) ++covered;
    }
    EXPECT_EQ(map.covered_cells(), covered) << s->kind();
    EXPECT_GT(covered, map.cell_count() / 10) << s->kind();
  }
}

TEST(CoverageMapTest, StampingCrossesTheSeamOfAClosedCylinder) {
  const double circumference = 2 * kPi * 4.0;
  const CylinderSurface s(4.0, circumference, 2.0);
  CoverageMap map(s, CoverageMapParams{});
  map.Observe(Uv(0.02, 1.0));
  const std::optional<double> across = map.CertaintyAtUv(Uv(circumference - 0.05, 1.0));
  ASSERT_TRUE(across.has_value());
  EXPECT_GT(*across, 0.5);
}

TEST(CoverageMapTest, ObserveIsIdempotent) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  EXPECT_GT(map.Observe(Uv(1.0, 1.0)), 0u);
  const std::vector<double> once = Certainties(map);
  const std::size_t covered = map.covered_cells();
  EXPECT_EQ(map.Observe(Uv(1.0, 1.0)), 0u);
  EXPECT_EQ(Certainties(map), once);
  EXPECT_EQ(map.covered_cells(), covered);
}

TEST(CoverageMapTest, ObservingInAnyOrderGivesTheSameMap) {
  const auto s = PaperCylinderWithObstacles();
  std::vector<Uv> samples = RandomInspectable(*s, 500, 21);
  CoverageMap forward(*s, CoverageMapParams{});
  for (const Uv& uv : samples) forward.Observe(uv);
  std::shuffle(samples.begin(), samples.end(), std::mt19937_64(99));
  samples.insert(samples.end(), samples.begin(), samples.begin() + 100);  // duplicates too
  CoverageMap shuffled(*s, CoverageMapParams{});
  for (const Uv& uv : samples) shuffled.Observe(uv);
  EXPECT_EQ(Certainties(forward), Certainties(shuffled));
  EXPECT_EQ(forward.covered_cells(), shuffled.covered_cells());
  EXPECT_NEAR(forward.mean_certainty(), shuffled.mean_certainty(), 1e-12);
}

TEST(CoverageMapTest, CoveredFractionAndMeanMatchABruteForceRecountByArea) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  for (const Uv& uv : RandomInspectable(*s, 300, 31)) map.Observe(uv);
  std::size_t covered = 0;
  double covered_m2 = 0.0;
  double certainty_m2 = 0.0;
  double area_m2 = 0.0;
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    const double area = map.cell(i).area_m2;
    area_m2 += area;
    certainty_m2 += map.certainty(i) * area;
    if (map.certainty(i) >= map.params().covered_threshold) ++covered, covered_m2 += area;
  }
  EXPECT_EQ(map.covered_cells(), covered);
  EXPECT_NEAR(map.area_m2(), area_m2, 1e-9);
  EXPECT_NEAR(map.covered_fraction(), covered_m2 / area_m2, 1e-12);
  EXPECT_NEAR(map.mean_certainty(), certainty_m2 / area_m2, 1e-12);
  EXPECT_GT(covered, 0u);
  EXPECT_LT(covered, map.cell_count());
}

TEST(CoverageMapTest, TheCellsHoldTheInspectableAreaAndSliversWeighLess) {
  // Scenario I's patch: a 4 x 4 m window of a 4 m radius cylinder, no obstacles: 16 m².
  const CylinderSurface cylinder(4.0, 4.0, 4.0);
  const CoverageMap map(cylinder, CoverageMapParams{});
  EXPECT_NEAR(map.area_m2(), 16.0, 1e-9);
  double smallest = 1.0;
  double largest = 0.0;
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    EXPECT_GT(map.cell(i).area_m2, 0.0);
    smallest = std::min(smallest, map.cell(i).area_m2);
    largest = std::max(largest, map.cell(i).area_m2);
  }
  // More voxels than 10 cm squares (the surface crosses some obliquely), and the slivers are a
  // small part of a square.
  EXPECT_GT(map.cell_count(), 1600u);
  EXPECT_LT(smallest, 0.25 * 0.1 * 0.1);
  // A plane cuts a cube in at most √2 a²; a 4 m radius barely bends within a 10 cm voxel.
  EXPECT_LE(largest, std::sqrt(2.0) * 0.1 * 0.1 * 1.01);
}

TEST(CoverageMapTest, ObstaclesHoldNoArea) {
  const auto s = PaperCylinderWithObstacles();
  const CoverageMap map(*s, CoverageMapParams{});
  double obstacles_m2 = 0.0;
  for (const RectUv& o : s->obstacles()) obstacles_m2 += (o.u_max_m - o.u_min_m) * (o.v_max_m - o.v_min_m);
  // Within the sampling step: the samples on an obstacle's edge count as inside it.
  EXPECT_NEAR(map.area_m2(), s->u_length_m() * s->v_length_m() - obstacles_m2, 1e-3);
}

TEST(CoverageMapTest, MergeIsElementWiseMaxAndCommutative) {
  const auto s = PaperCylinderWithObstacles();
  const std::vector<Uv> first = RandomInspectable(*s, 150, 41);
  const std::vector<Uv> second = RandomInspectable(*s, 150, 42);
  CoverageMap a(*s, CoverageMapParams{});
  CoverageMap b(*s, CoverageMapParams{});
  CoverageMap both(*s, CoverageMapParams{});
  for (const Uv& uv : first) a.Observe(uv), both.Observe(uv);
  for (const Uv& uv : second) b.Observe(uv), both.Observe(uv);

  CoverageMap ab = a.Clone();
  ab.MergeFrom(b);
  CoverageMap ba = b.Clone();
  ba.MergeFrom(a);
  EXPECT_EQ(Certainties(ab), Certainties(ba));
  EXPECT_EQ(Certainties(ab), Certainties(both));
  EXPECT_EQ(ab.covered_cells(), both.covered_cells());
  for (std::size_t i = 0; i < ab.cell_count(); ++i) {
    EXPECT_EQ(ab.certainty(i), std::max(a.certainty(i), b.certainty(i)));
  }
  const std::vector<double> before = Certainties(ab);
  ab.MergeFrom(b);  // idempotent
  ab.MergeFrom(ab);
  EXPECT_EQ(Certainties(ab), before);
}

TEST(CoverageMapTest, MergeRejectsAMapOfAnotherSurface) {
  const auto s = PaperCylinderWithObstacles();
  const PlaneSurface plane(4.0, 4.0);
  CoverageMap a(*s, CoverageMapParams{});
  const CoverageMap other(plane, CoverageMapParams{});
  const std::string message = ErrorMessage([&] { a.MergeFrom(other); });
  EXPECT_NE(message.find("CoverageMap::MergeFrom: the other map has 1600 cells"),
            std::string::npos)
      << message;
}

TEST(CoverageMapTest, CloneIsADeepCopyWithItsOwnTree) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap original(*s, CoverageMapParams{});
  original.Observe(Uv(1.0, 1.0));
  CoverageMap copy = original.Clone();
  EXPECT_EQ(Certainties(copy), Certainties(original));
  copy.Observe(Uv(3.0, 3.0));
  EXPECT_EQ(original.CertaintyAtUv(Uv(3.0, 3.0)), std::optional<double>(0.0));
  EXPECT_GT(*copy.CertaintyAtUv(Uv(3.0, 3.0)), 0.5);
  // The copy's node cache points into the copy's tree: its file carries its own values.
  std::stringstream original_ot;
  std::stringstream copy_ot;
  original.WriteOt(original_ot);
  copy.WriteOt(copy_ot);
  CoverageMap from_original(*s, CoverageMapParams{});
  CoverageMap from_copy(*s, CoverageMapParams{});
  from_original.RaiseFromOt(original_ot);
  from_copy.RaiseFromOt(copy_ot);
  EXPECT_EQ(from_original.CertaintyAtUv(Uv(3.0, 3.0)), std::optional<double>(0.0));
  EXPECT_NEAR(*from_copy.CertaintyAtUv(Uv(3.0, 3.0)), *copy.CertaintyAtUv(Uv(3.0, 3.0)), 1e-6);
  EXPECT_EQ(copy.covered_cells(), from_copy.covered_cells());
}

TEST(CoverageMapTest, OtFileHoldsEveryCellWithItsCertaintyAndAppearsWhole) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  for (const Uv& uv : RandomInspectable(*s, 200, 51)) map.Observe(uv);
  ASSERT_TRUE(map.Raise(0, 0.123456));

  const std::string path = (std::filesystem::temp_directory_path() /
                            ("swarmtwin_coverage_" + std::to_string(::getpid()) + ".ot"))
                               .string();
  map.WriteOtFile(path);
  // Written beside and renamed: nothing is left of the temporary file.
  EXPECT_FALSE(std::filesystem::exists(AtomicTempPath(path)));
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(path));
  std::remove(path.c_str());
  ASSERT_NE(read, nullptr);
  auto* tree = dynamic_cast<octomap::OcTree*>(read.get());
  ASSERT_NE(tree, nullptr);
  EXPECT_DOUBLE_EQ(tree->getResolution(), 0.1);
  EXPECT_EQ(tree->getNumLeafNodes(), map.cell_count());  // every cell, none pruned
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    const Eigen::Vector3d& c = map.cell(i).center_W;
    const octomap::OcTreeNode* node = tree->search(c.x(), c.y(), c.z());
    ASSERT_NE(node, nullptr) << i;
    const double stored = std::clamp(map.certainty(i), 1e-6, 1.0 - 1e-6);
    EXPECT_NEAR(node->getOccupancy(), stored, 1e-6 * std::max(stored, 1e-3)) << i;
    // The default occupancy threshold 0.5 equals covered_threshold: "occupied" = covered.
    if (std::abs(map.certainty(i) - 0.5) > 1e-5) {
      EXPECT_EQ(tree->isNodeOccupied(node), map.certainty(i) >= 0.5) << i;
    }
  }
}

TEST(CoverageMapTest, OtRoundTripKeepsCertainties) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  for (const Uv& uv : RandomInspectable(*s, 200, 61)) map.Observe(uv);
  std::stringstream ot;
  map.WriteOt(ot);
  CoverageMap restored(*s, CoverageMapParams{});
  restored.RaiseFromOt(ot);
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    EXPECT_NEAR(restored.certainty(i), map.certainty(i), 1e-6) << i;
    if (map.certainty(i) == 0.0) {
      EXPECT_EQ(restored.certainty(i), 0.0);
    }
  }
  EXPECT_NEAR(restored.mean_certainty(), map.mean_certainty(), 1e-6);
}

TEST(CoverageMapTest, RaiseFromOtRejectsForeignOrBrokenStreamsAndLeavesTheMapUnchanged) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  map.Observe(Uv(1.0, 1.0));
  const std::vector<double> before = Certainties(map);
  std::stringstream good;
  map.WriteOt(good);
  const std::string bytes = good.str();

  std::istringstream garbage("hello\n");
  EXPECT_NE(ErrorMessage([&] { map.RaiseFromOt(garbage); }).find("not an .ot file"),
            std::string::npos);
  std::istringstream truncated(bytes.substr(0, bytes.size() - 7));
  EXPECT_NE(ErrorMessage([&] { map.RaiseFromOt(truncated); }).find("truncated"),
            std::string::npos);
  std::istringstream trailing(bytes + "xyz");
  EXPECT_NE(ErrorMessage([&] { map.RaiseFromOt(trailing); }).find("3 bytes follow"),
            std::string::npos);

  const PlaneSurface plane(4.0, 4.0);
  const CoverageMap other(plane, CoverageMapParams{});
  std::stringstream foreign;
  other.WriteOt(foreign);
  EXPECT_NE(ErrorMessage([&] { map.RaiseFromOt(foreign); }).find("is not a cell of this map"),
            std::string::npos);

  CoverageMapParams coarse;
  coarse.resolution_m = 0.2;
  const CoverageMap coarse_map(*s, coarse);
  std::stringstream coarse_ot;
  coarse_map.WriteOt(coarse_ot);
  EXPECT_NE(ErrorMessage([&] { map.RaiseFromOt(coarse_ot); }).find("resolution 0.2 m differs"),
            std::string::npos);
  EXPECT_EQ(Certainties(map), before);
}

TEST(CoverageMapTest, MapWithoutCellsRoundTripsThroughOt) {
  PlaneSurface s(1.0, 1.0);
  s.AddObstacle(RectUv{0.0, 1.0, 0.0, 1.0});
  CoverageMap map(s, CoverageMapParams{});
  EXPECT_EQ(map.cell_count(), 0u);
  EXPECT_EQ(map.covered_fraction(), 0.0);
  std::stringstream ot;
  map.WriteOt(ot);
  map.RaiseFromOt(ot);
  EXPECT_EQ(map.cell_count(), 0u);
}

TEST(CoverageMapTest, CertaintyAtIsNulloptOffTheSurface) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  map.Observe(Uv(1.0, 1.0));
  const SurfaceFrame f = s->FrameAt(Uv(1.0, 1.0));
  const std::optional<double> on = map.CertaintyAt(f.p_W);
  ASSERT_TRUE(on.has_value());
  EXPECT_EQ(*on, *map.CertaintyAtUv(Uv(1.0, 1.0)));
  EXPECT_GT(*on, 0.5);
  EXPECT_FALSE(map.CertaintyAt(f.p_W + 1.0 * f.normal_W).has_value());
  EXPECT_FALSE(map.CertaintyAt(Eigen::Vector3d::Zero()).has_value());  // on the axis
  EXPECT_FALSE(map.CertaintyAt(Eigen::Vector3d(NAN, 0, 0)).has_value());
  EXPECT_FALSE(map.CertaintyAt(Eigen::Vector3d(1e6, 0, 0)).has_value());  // beyond the octree
  EXPECT_FALSE(map.CellAtUv(Uv(4.5, 1.0)).has_value());
}

TEST(CoverageMapTest, ObserveRejectsNaNAndObstaclePointsWithMessages) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  const std::string nan = ErrorMessage([&] { map.Observe(Uv(NAN, 1.0)); });
  EXPECT_NE(nan.find("CoverageMap::Observe: uv_S = (nan, 1) is not finite"), std::string::npos)
      << nan;
  const std::string obstacle = ErrorMessage([&] { map.Observe(Uv(2.0, 2.0)); });
  EXPECT_NE(obstacle.find("uv_S = (2, 2) is not inspectable (inside an obstacle)"),
            std::string::npos)
      << obstacle;
  const std::string outside = ErrorMessage([&] { map.Observe(Uv(5.0, 2.0)); });
  EXPECT_NE(outside.find("outside the patch [0, 4] x [0, 4]"), std::string::npos) << outside;
  EXPECT_EQ(map.mean_certainty(), 0.0);
}

TEST(CoverageMapTest, RaiseValidatesAndKeepsTheMaximum) {
  const PlaneSurface s(2.0, 2.0);
  CoverageMap map(s, CoverageMapParams{});
  EXPECT_TRUE(map.Raise(3, 0.7));
  EXPECT_FALSE(map.Raise(3, 0.4));
  EXPECT_EQ(map.certainty(3), 0.7);
  EXPECT_EQ(map.covered_cells(), 1u);
  EXPECT_NE(ErrorMessage([&] { map.Raise(400, 0.5); })
                .find("cell 400 does not exist; expected an index below 400"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] { map.Raise(0, 1.5); }).find("certainty 1.5 for cell 0"),
            std::string::npos);
  EXPECT_NE(ErrorMessage([&] { map.Raise(0, NAN); }).find("certainty nan"), std::string::npos);
}

TEST(CoverageMapTest, RejectsInvalidParamsWithMessages) {
  const PlaneSurface s(2.0, 2.0);
  CoverageMapParams p;
  p.resolution_m = 0.0;
  EXPECT_NE(ErrorMessage([&] { CoverageMap(s, p); }).find("resolution_m = 0"), std::string::npos);
  p = CoverageMapParams{};
  p.covered_threshold = 0.0;
  EXPECT_NE(ErrorMessage([&] { CoverageMap(s, p); }).find("covered_threshold = 0"),
            std::string::npos);
  p = CoverageMapParams{};
  p.sensor.sigma_m = -0.1;
  EXPECT_NE(ErrorMessage([&] { CoverageMap(s, p); }).find("sensor.sigma_m = -0.1"),
            std::string::npos);
}

TEST(CoverageMapTest, CoverageOfCountsCellsWhoseRepresentativeIsInTheRegion) {
  const PlaneSurface s(4.0, 4.0);
  CoverageMap map(s, CoverageMapParams{});
  for (double u = 0.05; u < 2.0; u += 0.05) {
    for (double v = 0.05; v < 4.0; v += 0.05) map.Observe(Uv(u, v));
  }
  const RegionCoverage left = map.CoverageOf(RectUv{0.0, 1.0, 0.0, 4.0});
  EXPECT_EQ(left.cells, 400u);
  EXPECT_EQ(left.covered_fraction, 1.0);
  const RegionCoverage right = map.CoverageOf(RectUv{3.0, 4.0, 0.0, 4.0});
  EXPECT_EQ(right.cells, 400u);
  EXPECT_EQ(right.covered_fraction, 0.0);
  EXPECT_EQ(right.mean_certainty, 0.0);
  EXPECT_EQ(map.CoverageOf(RectUv{5.0, 6.0, 0.0, 1.0}).cells, 0u);
  EXPECT_NE(ErrorMessage([&] { map.CoverageOf(RectUv{1.0, 0.0, 0.0, 1.0}); })
                .find("region [1, 0] x [0, 1] is not valid"),
            std::string::npos);
}

TEST(CoverageMapTest, CoverageOfRunsAcrossTheSeamOfAClosedCylinder) {
  const double circumference = 2 * kPi * 1.0;
  const CylinderSurface s(1.0, circumference, 1.0);
  const CoverageMap map(s, CoverageMapParams{});
  const RegionCoverage seam = map.CoverageOf(RectUv{circumference - 0.5, circumference + 0.5,
                                                    0.0, 1.0});
  std::size_t brute = 0;
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    const double u = map.cell(i).uv_S.x();
    if (u <= 0.5 || u >= circumference - 0.5) ++brute;
  }
  EXPECT_EQ(seam.cells, brute);
  EXPECT_GT(brute, 0u);
  EXPECT_EQ(map.CoverageOf(RectUv{0.0, 100.0, 0.0, 1.0}).cells, map.cell_count());
}

TEST(CoverageMapTest, LeastCoveredFindsTheUnobservedWindowsFirst) {
  const PlaneSurface s(4.0, 4.0);
  CoverageMap map(s, CoverageMapParams{});
  for (double u = 0.05; u < 4.0; u += 0.05) {
    for (double v = 0.05; v < 4.0; v += 0.05) {
      if (u > 3.0 && v > 3.0) continue;  // leave the top-right square metre unobserved
      map.Observe(Uv(u, v));
    }
  }
  const std::vector<RegionCoverage> least = map.LeastCovered(1.0, 0.5, 3);
  ASSERT_EQ(least.size(), 3u);
  EXPECT_EQ(least[0].region.u_min_m, 3.0);
  EXPECT_EQ(least[0].region.v_min_m, 3.0);
  EXPECT_EQ(least[0].cells, 100u);
  EXPECT_LT(least[0].mean_certainty, least[1].mean_certainty);
  for (std::size_t i = 1; i < least.size(); ++i) {
    EXPECT_LE(least[i - 1].covered_fraction, least[i].covered_fraction);
  }
  // 7 x 7 windows in all; asking for more returns them all, sorted.
  const std::vector<RegionCoverage> all = map.LeastCovered(1.0, 0.5, 1000);
  EXPECT_EQ(all.size(), 49u);
  EXPECT_NE(ErrorMessage([&] { map.LeastCovered(0.0, 0.5, 1); }).find("window_m = 0"),
            std::string::npos);
}

TEST(CoverageMapTest, LeastCoveredRefusesAStrideOfTooManyWindowsBeforeListingThem) {
  // Found by fuzzing: a 1e-300 m stride listed window origins without end.
  const PlaneSurface s(4.0, 4.0);
  const CoverageMap map(s, CoverageMapParams{});
  EXPECT_NE(ErrorMessage([&] { map.LeastCovered(1e-300, 1e-300, 1); }).find("gives more than 1e7 windows"),
            std::string::npos);
}

TEST(CoverageMapTest, CoverageOfAFarOffFiniteRegionCountsTheCellsInside) {
  // Found by fuzzing: a bound of 1e234 m overflowed the bucket index (undefined behaviour).
  const PlaneSurface s(2.0, 1.0);
  const CoverageMap map(s, CoverageMapParams{});
  EXPECT_EQ(map.CoverageOf(RectUv{-1e234, 1e234, -1e300, 1e300}).cells, map.cell_count());
  EXPECT_EQ(map.CoverageOf(RectUv{1e234, 2e234, 0.0, 1.0}).cells, 0u);
}

TEST(CoverageMapTest, LeastCoveredAddsAWindowFlushWithTheFarEdge) {
  const PlaneSurface s(2.5, 1.0);
  const CoverageMap map(s, CoverageMapParams{});
  const std::vector<RegionCoverage> all = map.LeastCovered(1.0, 1.0, 100);
  ASSERT_EQ(all.size(), 3u);  // u origins 0, 1 and 1.5; one row
  std::vector<double> origins;
  for (const RegionCoverage& w : all) origins.push_back(w.region.u_min_m);
  std::sort(origins.begin(), origins.end());
  EXPECT_EQ(origins, (std::vector<double>{0.0, 1.0, 1.5}));
}

TEST(CoverageMapTest, UnrolledRasterShowsCertaintiesAndObstacles) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  map.Observe(Uv(1.0, 1.0));
  const CoverageMap::Raster raster = map.Unrolled(0.1);
  ASSERT_EQ(raster.nu, 40);
  ASSERT_EQ(raster.nv, 40);
  ASSERT_EQ(raster.values.size(), 1600u);
  auto at = [&](double u, double v) {
    const auto iu = static_cast<std::size_t>(u / 0.1);
    const auto iv = static_cast<std::size_t>(v / 0.1);
    return raster.values[iv * 40 + iu];
  };
  EXPECT_EQ(at(2.05, 2.05), -1.0F);  // obstacle
  EXPECT_FLOAT_EQ(at(1.05, 1.05), static_cast<float>(*map.CertaintyAtUv(Uv(1.05, 1.05))));
  EXPECT_GT(at(1.05, 1.05), 0.5F);
  EXPECT_EQ(at(3.55, 3.55), 0.0F);
}

TEST(CoverageMapTest, MovedMapKeepsItsState) {
  const auto s = PaperCylinderWithObstacles();
  CoverageMap map(*s, CoverageMapParams{});
  map.Observe(Uv(1.0, 1.0));
  const std::vector<double> before = Certainties(map);
  CoverageMap moved(std::move(map));
  EXPECT_EQ(Certainties(moved), before);
  EXPECT_GT(moved.Observe(Uv(3.0, 3.0)), 0u);
}

}  // namespace
}  // namespace swarmtwin
