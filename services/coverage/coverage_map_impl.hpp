#pragma once
// Internal to services/coverage: the state behind CoverageMap (its pimpl), shared by the files
// that each do one of the map's jobs:
//   coverage_map.cpp      the map's core: construction, Observe / Raise / MergeFrom, accessors
//   coverage_cells.cpp    cell discovery (which voxels the surface crosses, their areas and
//                         representative points) and the bucket index Observe scans
//   coverage_queries.cpp  region coverage, least-covered windows, the unrolled raster
//   coverage_ot.cpp       the .ot format: validation before octomap's reader, write, import
// The state is plain copyable data except the node cache (pointers into the tree), so that the
// defaulted copy of Impl is a deep copy and a member added later is copied too.

#include "services/coverage/coverage_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

namespace swarmtwin {
namespace coverage_internal {

// Smallest certainty stored in the OcTree: octomap keeps log-odds, and p = 0 (or 1) would be
// -inf (+inf). Cells hold max(c, kMinStored) (and min(c, 1 - kMinStored)) in the tree; values
// read back within kDecodeSlack of either end decode to exactly 0 (1). The flat array keeps the
// exact value.
inline constexpr double kMinStored = 1e-6;
inline constexpr double kDecodeSlack = kMinStored * 1.001;

inline std::uint64_t Pack(const octomap::OcTreeKey& key) {
  return (static_cast<std::uint64_t>(key[0]) << 32) | (static_cast<std::uint64_t>(key[1]) << 16) |
         static_cast<std::uint64_t>(key[2]);
}

inline float StoredLogOdds(double certainty) {
  return octomap::logodds(std::clamp(certainty, kMinStored, 1.0 - kMinStored));
}

inline double DecodeProbability(double p) {
  if (p <= kDecodeSlack) return 0.0;
  if (p >= 1.0 - kDecodeSlack) return 1.0;
  return p;
}

}  // namespace coverage_internal

class CoverageMap::Impl {
 public:
  Impl(const Surface& surface, const CoverageMapParams& params);
  // Deep copy of every member but the node cache, which points into the other tree: the copy
  // calls CacheNodes() (Clone does).
  Impl(const Impl& other) = default;
  Impl& operator=(const Impl&) = delete;

  std::optional<std::size_t> IndexOf(const Eigen::Vector3d& p_W) const;
  // Calls fn(i) for every cell whose representative uv lies in region (u modulo the length when
  // u wraps).
  template <typename Fn>
  void ForEachCellIn(const RectUv& region, Fn&& fn) const;
  RegionCoverage Coverage(const RectUv& region, double threshold) const;

  const Surface* surface;
  octomap::OcTree tree;
  std::vector<CoverageCell> cells;
  std::vector<octomap::OcTreeKey> keys;
  // Leaf pointers into `tree`, by cell. A copy starts empty: CacheNodes() fills it.
  struct NodeCache {
    std::vector<octomap::OcTreeNode*> of_cell;
    NodeCache() = default;
    NodeCache(const NodeCache&) {}
    NodeCache& operator=(const NodeCache&) = delete;
  };
  NodeCache nodes;
  std::vector<double> certainty;
  std::unordered_map<std::uint64_t, std::uint32_t> index_of_key;
  double area_m2{0.0};  // Σ the cells' areas

  // Uniform (u, v) bucket grid over the representative points, bucket size >= the sensor cutoff,
  // so that every cell within the cutoff of a sample lies in the 3 x 3 buckets around it.
  double bucket_u_m{1.0};
  double bucket_v_m{1.0};
  int buckets_u{1};
  int buckets_v{1};
  std::vector<std::uint32_t> bucket_begin;  // buckets_u * buckets_v + 1 offsets into the arrays
  std::vector<double> bucket_cell_u;        // the cells' representative u, bucket by bucket
  std::vector<double> bucket_cell_v;
  std::vector<std::uint32_t> bucket_cell;   // the cells' indices
  // Per slot: a sample at a squared distance d2 below this may raise that cell: d2 is within the
  // sensor cutoff and peak · exp(-d2 / 2σ²) exceeds the cell's certainty (widened by a hair, so
  // that it never hides a raise). Observe's scan is then one compare per cell, rarely true (a
  // robot stepping 5 cm raises a few of the ~30 cells in its sensor's reach), and exp is
  // evaluated only for the cells it raises.
  std::vector<double> bucket_raise_d2;
  std::vector<std::uint32_t> slot_of_cell;
  std::vector<std::uint32_t> bucket_of_cell;
  // Per bucket: the largest raise bound of its cells. A sample whose squared distance to the
  // bucket's rectangle is at least that raises none of them, so Observe skips the bucket; once an
  // area is well covered, most buckets around a robot are skipped.
  std::vector<double> bucket_max_raise_d2;
  double two_sigma2{1.0};
  double peak{1.0};
  double reach_d2{0.0};  // just above the squared cutoff: d2 < reach_d2 iff d2 <= cutoff²

  double RaiseWithinD2(double value) const {
    if (value <= 0.0) return reach_d2;
    if (value >= peak) return -1.0;  // no sample raises it
    const double d2 = -two_sigma2 * std::log(value / peak);
    return std::min(reach_d2, d2 * (1.0 + 1e-9) + 1e-12 * two_sigma2);
  }
  /// The one place a cell's certainty rises: flat array, tree node, raise bound and the running
  /// totals together. The caller then refreshes the bucket's maximum (RefreshBucketMax), once per
  /// pass over the bucket.
  bool Raise(std::size_t i, double value, double threshold, Totals& totals) {
    const double old = certainty[i];
    if (!(value > old)) return false;
    certainty[i] = value;
    totals.certainty_area_m2 += (value - old) * cells[i].area_m2;
    if (old < threshold && value >= threshold) {
      ++totals.covered_cells;
      totals.covered_area_m2 += cells[i].area_m2;
    }
    nodes.of_cell[i]->setLogOdds(coverage_internal::StoredLogOdds(value));
    bucket_raise_d2[slot_of_cell[i]] = RaiseWithinD2(value);
    return true;
  }
  /// Brings bucket b's largest raise bound up to date after Raise lowered some of its cells'.
  void RefreshBucketMax(std::size_t b) {
    const auto begin = bucket_raise_d2.begin() + bucket_begin[b];
    const auto end = bucket_raise_d2.begin() + bucket_begin[b + 1];
    bucket_max_raise_d2[b] = begin == end ? -1.0 : *std::max_element(begin, end);
  }
  void RefreshAllBucketMax() {
    for (std::size_t b = 0; b < bucket_max_raise_d2.size(); ++b) RefreshBucketMax(b);
  }

  // Clamped as doubles before the cast: a far-off finite coordinate (a query region of 1e300 m)
  // would overflow int.
  int BucketU(double u) const {
    return static_cast<int>(std::clamp(std::floor(u / bucket_u_m), 0.0, static_cast<double>(buckets_u - 1)));
  }
  int BucketV(double v) const {
    return static_cast<int>(std::clamp(std::floor(v / bucket_v_m), 0.0, static_cast<double>(buckets_v - 1)));
  }

 public:
  void CacheNodes();
};

}  // namespace swarmtwin
