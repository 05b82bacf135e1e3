#pragma once
/// Coverage certainty over the inspectable surface, one value in [0, 1] per cell. The cells are the
/// leaf voxels (resolution_m cubes) of an octomap::OcTree that the inspectable surface passes
/// through; the certainty of a cell is stored as the voxel's occupancy probability, so that a
/// written .ot file opens in OctoMap's own tools with the certainty intact.
///
/// Each sample raises every cell near it to max(old, SensorModel(distance along the surface from
/// the sample to the cell's representative surface point)): a grow-only max-register per cell, so
/// observing is idempotent and order-free, and merging two maps is element-wise max.
/// A cell counts as covered when its certainty >= covered_threshold. Fractions and means are by
/// surface area: every cell weighs the area of inspectable surface its voxel holds (computed once,
/// when the map is built), so a voxel the curved surface only clips counts for the sliver it holds.
/// Thread-compatible, not thread-safe.

#include "services/coverage/region_shards.hpp"
#include "services/geometry/surface.hpp"

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin {

/// Gaussian sensor model: certainty(d) = peak * exp(-d² / (2 sigma²)), zero beyond cutoff_sigmas·σ.
struct SensorModelParams {
  double sigma_m{0.1};
  double peak_certainty{1.0};
  double cutoff_sigmas{3.0};
  double CertaintyAt(double distance_m) const;
  double cutoff_m() const { return sigma_m * cutoff_sigmas; }
  /// Width of the strip whose certainty reaches `threshold` when a robot sweeps a straight line:
  /// 2 σ sqrt(2 ln(peak / threshold)); 0 if threshold > peak; never more than 2 cutoff_m().
  double SweepWidth(double threshold) const;
};

struct CoverageMapParams {
  double resolution_m{0.1};        ///< OctoMap leaf size
  double covered_threshold{0.5};   ///< certainty at which a cell counts as covered
  SensorModelParams sensor;
  /// A twin sharded by region (region_shards.hpp) holds only the cells its shard owns: those
  /// whose representative point lies in strip `shard.index` of `shard.count`. Every total, query
  /// and .ot file is then of those cells; a sample anywhere on the surface may be observed (it
  /// raises the owned cells within its cutoff, if any). {0, 1}: every cell.
  ShardId shard;
};

/// One cell of the map: its representative surface point and its index in the map.
struct CoverageCell {
  Uv uv_S;                   ///< representative surface point (surface point nearest the voxel centre)
  Eigen::Vector3d center_W;  ///< the voxel centre
  double area_m2{0.0};       ///< inspectable surface inside the voxel, m² (> 0)
};

/// The coverage of a rectangle of the surface.
struct RegionCoverage {
  RectUv region;
  double covered_fraction{0.0};  ///< of the region's cells' area; 0 if it has none
  double mean_certainty{0.0};    ///< area-weighted
  std::size_t cells{0};
  double area_m2{0.0};           ///< the region's cells' area
};

class CoverageMap {
 public:
  /// Builds the cell set: every leaf voxel the inspectable surface passes through (obstacles
  /// excluded), with its representative point; precomputes what stamping needs.
  /// Keeps a pointer to surface: it must outlive the map and every clone (obstacles added later
  /// are not seen). Cell indices are canonical: equal surfaces and params give equal cells.
  /// @throws swarmtwin::Error (kInvalidArgument) for a non-positive resolution or sigma, or a
  /// threshold outside (0, 1], a peak certainty outside (0, 1], a non-positive cutoff, or a
  /// surface too large for the octree at this resolution.
  CoverageMap(const Surface& surface, const CoverageMapParams& params);
  ~CoverageMap();
  /// A moved-from map may only be assigned to or destroyed.
  CoverageMap(CoverageMap&&) noexcept;
  CoverageMap& operator=(CoverageMap&&) noexcept;
  /// A deep copy (a replica).
  CoverageMap Clone() const;

  /// Applies one sample taken at uv_S. Returns the number of cells whose certainty rose.
  /// Visits only the cells of the 3 x 3 (u, v) buckets (bucket size >= sensor cutoff) around
  /// uv_S; distances as Surface::Distance (short way round a closed cylinder).
  /// @throws swarmtwin::Error (kInvalidArgument) if uv_S is not finite or not inspectable.
  std::size_t Observe(const Uv& uv_S);
  /// Raises cell i to max(old, certainty). Returns true if it rose. Used by merge and restore.
  /// @throws swarmtwin::Error (kInvalidArgument) for an unknown cell or a certainty outside [0, 1].
  bool Raise(std::size_t cell, double certainty);
  /// Element-wise max with another map built for the same surface and params.
  /// @throws swarmtwin::Error (kInvalidArgument) if the cell sets differ.
  void MergeFrom(const CoverageMap& other);

  std::size_t cell_count() const;
  const CoverageCell& cell(std::size_t i) const;
  double certainty(std::size_t i) const;
  /// Certainty of the cell containing p_W (world frame), if p_W falls in a cell (nullopt for a
  /// non-finite point).
  std::optional<double> CertaintyAt(const Eigen::Vector3d& p_W) const;
  /// Certainty of the cell whose voxel contains the surface point uv_S, if any.
  std::optional<double> CertaintyAtUv(const Uv& uv_S) const;
  /// Index of the cell whose voxel contains the surface point uv_S, if any (nullopt outside the
  /// patch). A point inside an obstacle may still fall in a cell whose voxel also holds
  /// inspectable surface.
  std::optional<std::size_t> CellAtUv(const Uv& uv_S) const;

  std::size_t covered_cells() const { return totals_.covered_cells; }
  /// Covered area / inspectable area (the cells' areas). O(1), kept incrementally.
  double covered_fraction() const;
  /// Area-weighted mean certainty. O(1), kept incrementally.
  double mean_certainty() const;
  /// The cells' total area: the inspectable surface, m².
  double area_m2() const;
  /// Cells whose representative uv lies in region (closed), weighted by area. On a closed cylinder u is taken
  /// modulo the circumference, so a region with u_max > u_length runs across the seam.
  /// @throws swarmtwin::Error (kInvalidArgument) for non-finite or inverted bounds.
  RegionCoverage CoverageOf(const RectUv& region) const;
  /// The k windows of window_m × window_m (sliding in steps of stride_m over the patch, windows
  /// with no cells skipped) with the lowest covered fraction (by area), lowest first (ties: lower mean
  /// certainty, then lower u, then lower v). Origins are 0, stride, 2 stride, ... plus one window
  /// flush with the far edge; a window larger than the patch is clipped to it. On a closed
  /// cylinder the windows run across the seam (region.u_max_m may exceed u_length).
  /// @throws swarmtwin::Error (kInvalidArgument) for a non-positive window or stride.
  std::vector<RegionCoverage> LeastCovered(double window_m, double stride_m, std::size_t k) const;

  /// The unrolled surface as a raster of nu × nv pixels of pixel_m (row-major, u fastest):
  /// certainty of the cell at each pixel centre, or -1 where no cell (obstacle / off surface).
  struct Raster {
    int nu{0};
    int nv{0};
    double pixel_m{0.0};
    std::vector<float> values;
  };
  /// @throws swarmtwin::Error (kInvalidArgument) for a non-positive pixel_m or a raster above 1e8
  /// pixels.
  Raster Unrolled(double pixel_m) const;

  /// Writes the OcTree in OctoMap's binary-free full format (.ot, readable by octovis,
  /// convert_octree, compare_octrees). @throws swarmtwin::Error (kMiddleware) on write failure.
  /// Each voxel holds clamp(certainty, 1e-6, 1 - 1e-6) as its occupancy; octomap's occupancy
  /// threshold is set to covered_threshold, so "occupied" voxels are the covered cells.
  /// Refreshes the tree's inner nodes first: do not call concurrently with any other member.
  void WriteOt(std::ostream& out) const;
  /// As WriteOt, to path atomically (services/common/atomic_file.hpp): a reader never sees a
  /// partial file. @throws swarmtwin::Error (kMiddleware) if writing or the rename fails (the
  /// temporary is removed), the message naming the call and the errno text.
  void WriteOtFile(const std::string& path) const;
  /// Raises this map's cells from an .ot stream written by WriteOt for the same surface/params.
  /// Probabilities within ~1e-6 of 0 (1) read as exactly 0 (1). The whole stream is checked
  /// before any cell is raised: on error the map is unchanged.
  /// @throws swarmtwin::Error (kInvalidArgument) if it is not such a file.
  void RaiseFromOt(std::istream& in);

  const CoverageMapParams& params() const { return params_; }
  const Surface& surface() const { return *surface_; }

 private:
  class Impl;
  /// The running totals behind covered_cells(), covered_fraction() and mean_certainty().
  struct Totals {
    std::size_t covered_cells{0};
    double covered_area_m2{0.0};
    double certainty_area_m2{0.0};  ///< Σ certainty · area
  };
  CoverageMap(const Surface* surface, const CoverageMapParams& params, std::unique_ptr<Impl> impl,
              Totals totals);

  const Surface* surface_;
  CoverageMapParams params_;
  std::unique_ptr<Impl> impl_;
  Totals totals_;
};

/// The .ot file of a whole map from the .ot files of its region shards (WriteOt of maps of one
/// surface and params, shards 0..M-1 of M): the union of their cells, a cell present in several
/// files taking its largest certainty, every inner node the largest of its children (as WriteOt
/// writes them). It reads into the unsharded map (RaiseFromOt) when the files are of every shard.
/// The trees are merged in their serialized form: a subtree held by one file alone is copied
/// whole, so the cost is linear in the files' bytes (no per-cell insertion). Thread-safe (no
/// shared state).
/// @throws swarmtwin::Error (kInvalidArgument) naming the file (by its index) that is not an .ot
/// file of an OcTree at full depth, or whose resolution differs from the first file's.
std::string MergeShardOt(const std::vector<std::string>& shard_ot);

}  // namespace swarmtwin
