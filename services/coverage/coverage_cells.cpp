#include "services/coverage/coverage_map_impl.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace swarmtwin {
using namespace coverage_internal;

namespace {

// Regular samples per voxel length when building the cells (the brief's step <= resolution / 4):
// they pick each cell's fallback representative point, the sample nearest the voxel centre.
constexpr double kSamplesPerVoxel = 4.0;

// Where the voxel key changes along u (along_u) or v, for the surfaces whose key separates into
// a part that depends on u only and one that depends on v only (both of this library's):
// cylinder: x, y depend on u (grid-line crossings of the circle), z = v; plane: x = u, y = v.
// Empty for other surfaces (they rely on the regular samples alone).
std::vector<double> VoxelBreaks(const Surface& s, double resolution, bool along_u) {
  std::vector<double> breaks;
  const double length = along_u ? s.u_length_m() : s.v_length_m();
  const auto* cylinder = dynamic_cast<const CylinderSurface*>(&s);
  const bool plane = dynamic_cast<const PlaneSurface*>(&s) != nullptr;
  if (plane || (cylinder != nullptr && !along_u)) {
    for (double k = 0.0; k * resolution <= length; k += 1.0) breaks.push_back(k * resolution);
  } else if (cylinder != nullptr) {
    const double radius = cylinder->radius_m();
    const double two_pi = 2.0 * std::numbers::pi;
    auto add_angle = [&](double angle_rad) {
      angle_rad = std::fmod(angle_rad + 2.0 * two_pi, two_pi);
      const double u = radius * angle_rad;
      if (u <= length) breaks.push_back(u);
    };
    const double k_max = std::floor(radius / resolution);
    for (double k = -k_max; k <= k_max; k += 1.0) {
      const double ratio = std::clamp(k * resolution / radius, -1.0, 1.0);
      add_angle(std::acos(ratio));   // x = R cos = k res
      add_angle(-std::acos(ratio));
      add_angle(std::asin(ratio));   // y = R sin = k res
      add_angle(std::numbers::pi - std::asin(ratio));
    }
  }
  return breaks;
}

// Sample coordinates along one axis of the patch: centres of a regular grid of step
// resolution / kSamplesPerVoxel, plus the midpoint of every interval between consecutive voxel
// breaks and obstacle edges (each such piece of the patch lies in one voxel and is entirely
// inside or entirely outside every obstacle, so its midpoint decides it).
std::vector<double> SampleCoordinates(const Surface& s, double resolution, bool along_u) {
  const double length = along_u ? s.u_length_m() : s.v_length_m();
  const double step_target = resolution / kSamplesPerVoxel;
  const long n = std::max(1L, static_cast<long>(std::ceil(length / step_target)));
  const double step = length / static_cast<double>(n);
  std::vector<double> samples;
  samples.reserve(static_cast<std::size_t>(n) * 2);
  for (long i = 0; i < n; ++i) samples.push_back((static_cast<double>(i) + 0.5) * step);
  std::vector<double> breaks = VoxelBreaks(s, resolution, along_u);
  breaks.push_back(0.0);
  breaks.push_back(length);
  for (const RectUv& obstacle : s.obstacles()) {
    breaks.push_back(along_u ? obstacle.u_min_m : obstacle.v_min_m);
    breaks.push_back(along_u ? obstacle.u_max_m : obstacle.v_max_m);
  }
  std::sort(breaks.begin(), breaks.end());
  for (std::size_t i = 1; i < breaks.size(); ++i) {
    if (breaks[i] > breaks[i - 1]) samples.push_back(0.5 * (breaks[i - 1] + breaks[i]));
  }
  std::sort(samples.begin(), samples.end());
  samples.erase(std::unique(samples.begin(), samples.end()), samples.end());
  return samples;
}

// The width each of the sorted sample coordinates stands for: from the midpoint to its left
// neighbour (or 0) to the midpoint to its right one (or length). They sum to length.
std::vector<double> SampleWidths(const std::vector<double>& samples, double length) {
  std::vector<double> widths(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double left = i == 0 ? 0.0 : 0.5 * (samples[i - 1] + samples[i]);
    const double right = i + 1 == samples.size() ? length : 0.5 * (samples[i] + samples[i + 1]);
    widths[i] = right - left;
  }
  return widths;
}

}  // namespace

CoverageMap::Impl::Impl(const Surface& surface_in, const CoverageMapParams& params)
    : surface(&surface_in), tree(params.resolution_m) {
  const Surface& s = surface_in;
  const double resolution = params.resolution_m;
  const double u_length = s.u_length_m();
  const double v_length = s.v_length_m();

  // 1. Sample the surface: a fine regular grid (to find each voxel's point nearest its centre)
  //    plus the midpoint of every piece between voxel-boundary crossings and obstacle edges, so
  //    that no voxel the inspectable surface passes through is missed, however thin its sliver.
  if ((u_length / resolution) * (v_length / resolution) > 1e9) {
    ThrowInvalidArgument("CoverageMap: a " + FormatNumber(u_length) + " m x " + FormatNumber(v_length) +
                 " m surface at resolution_m = " + FormatNumber(resolution) +
                 " needs too many cells; expected a coarser resolution");
  }
  std::vector<double> us = SampleCoordinates(s, resolution, /*along_u=*/true);
  const std::vector<double> vs = SampleCoordinates(s, resolution, /*along_u=*/false);

  // Each sample stands for the rectangle between the midpoints to its neighbours (the surfaces
  // are developable: (u, v) metres are surface metres), so a voxel's samples sum to its area.
  std::vector<double> us_width = SampleWidths(us, u_length);
  const std::vector<double> vs_width = SampleWidths(vs, v_length);
  // A shard samples only the band of u around its strip, so that building its map costs 1/M of
  // the whole map's time and memory too. A voxel's surface spans at most √3 resolutions along u
  // (a cube; a curved surface through it is longer by a hair), so every voxel whose
  // representative point lies in the strip has all its samples within 3 resolutions of it.
  const RegionShards shards(s, params.shard.count, 0.0);
  if (params.shard.count > 1) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < us.size(); ++i) {
      if (shards.DistanceToStrip(us[i], params.shard.index) > 3.0 * resolution) continue;
      us[kept] = us[i];
      us_width[kept] = us_width[i];
      ++kept;
    }
    us.resize(kept);
    us_width.resize(kept);
  }
  struct Candidate {
    octomap::OcTreeKey key;
    Uv uv_S;
    double distance2;
    double area_m2;
  };
  std::vector<Candidate> candidates;
  std::unordered_map<std::uint64_t, std::uint32_t> candidate_of_key;
  std::uint64_t last_packed = std::numeric_limits<std::uint64_t>::max();
  std::uint32_t last_index = 0;
  for (std::size_t j = 0; j < vs.size(); ++j) {
    const double v = vs[j];
    for (std::size_t i = 0; i < us.size(); ++i) {
      const double u = us[i];
      const Uv uv_S(u, v);
      if (!s.IsInspectable(uv_S)) continue;
      const Eigen::Vector3d p_W = s.PointAt(uv_S);
      octomap::OcTreeKey key;
      if (!tree.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), key)) {
        ThrowInvalidArgument("CoverageMap: surface point " + FormatVector(uv_S) +
                     " lies outside the octree's range at resolution_m = " + FormatNumber(resolution) +
                     "; expected a smaller surface or a coarser resolution");
      }
      const std::uint64_t packed = Pack(key);
      std::uint32_t index = last_index;
      if (packed != last_packed) {
        const auto [it, inserted] =
            candidate_of_key.try_emplace(packed, static_cast<std::uint32_t>(candidates.size()));
        if (inserted) {
          candidates.push_back({key, uv_S, std::numeric_limits<double>::infinity(), 0.0});
        }
        index = it->second;
        last_packed = packed;
        last_index = index;
      }
      Candidate& candidate = candidates[index];
      candidate.area_m2 += us_width[i] * vs_width[j];
      const octomap::point3d c = tree.keyToCoord(key);
      const double d2 = (p_W - Eigen::Vector3d(c.x(), c.y(), c.z())).squaredNorm();
      if (d2 < candidate.distance2) {
        candidate.distance2 = d2;
        candidate.uv_S = uv_S;
      }
    }
  }
  // Canonical order (by key) so that equal surfaces and params give equal cell indices.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return Pack(a.key) < Pack(b.key);
  });

  // 2. Cells: the representative point is the exact nearest surface point to the voxel centre
  //    when that lies in the voxel and is inspectable, else the nearest sample. A shard keeps the
  //    cells whose representative point its strip holds.
  cells.reserve(candidates.size());
  keys.reserve(candidates.size());
  index_of_key.reserve(candidates.size());
  for (const Candidate& candidate : candidates) {
    const octomap::point3d c = tree.keyToCoord(candidate.key);
    const Eigen::Vector3d center_W(c.x(), c.y(), c.z());
    Uv uv_S = s.Normalize(candidate.uv_S);
    if (const std::optional<Uv> projected = s.Project(center_W, resolution)) {
      const Eigen::Vector3d p_W = s.PointAt(*projected);
      octomap::OcTreeKey key;
      if (s.IsInspectable(*projected) && tree.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), key) &&
          key == candidate.key) {
        uv_S = s.Normalize(*projected);
      }
    }
    if (shards.OwnerOf(uv_S) != params.shard.index) continue;
    index_of_key.emplace(Pack(candidate.key), static_cast<std::uint32_t>(cells.size()));
    cells.push_back({uv_S, center_W, candidate.area_m2});
    area_m2 += candidate.area_m2;
    keys.push_back(candidate.key);
  }
  const std::size_t count = cells.size();
  certainty.assign(count, 0.0);

  // 3. The OcTree: every cell a leaf at full depth, created once, never pruned (lazy_eval skips
  //    the pruning that setNodeValue would do when 8 siblings agree), so that cached node
  //    pointers stay valid. Clamping is widened so that stored certainties are never cut.
  tree.setClampingThresMin(kMinStored);
  tree.setClampingThresMax(1.0 - kMinStored);
  tree.setOccupancyThres(params.covered_threshold);  // "occupied" in octovis = covered
  for (const octomap::OcTreeKey& key : keys) {
    tree.setNodeValue(key, StoredLogOdds(0.0), /*lazy_eval=*/true);
  }
  tree.updateInnerOccupancy();
  CacheNodes();

  // 4. Buckets.
  const double cutoff_m = params.sensor.cutoff_m();
  if (s.wraps_u()) {
    // Whole buckets around the circumference, each at least one cutoff wide.
    buckets_u = std::max(1, static_cast<int>(std::floor(u_length / cutoff_m)));
    bucket_u_m = u_length / buckets_u;
  } else {
    buckets_u = std::max(1, static_cast<int>(std::ceil(u_length / cutoff_m)));
    bucket_u_m = cutoff_m;
  }
  buckets_v = std::max(1, static_cast<int>(std::ceil(v_length / cutoff_m)));
  bucket_v_m = cutoff_m;
  if (static_cast<double>(buckets_u) * buckets_v > 1e8) {
    ThrowInvalidArgument("CoverageMap: params.sensor.cutoff_m() = " + FormatNumber(cutoff_m) +
                 " is too small for a " + FormatNumber(u_length) + " m x " + FormatNumber(v_length) +
                 " m surface; expected a larger sensor sigma");
  }
  const std::size_t bucket_count = static_cast<std::size_t>(buckets_u) * buckets_v;
  std::vector<std::uint32_t> bucket_of(count);
  bucket_begin.assign(bucket_count + 1, 0);
  for (std::size_t i = 0; i < count; ++i) {
    bucket_of[i] = static_cast<std::uint32_t>(BucketV(cells[i].uv_S.y()) * buckets_u +
                                              BucketU(cells[i].uv_S.x()));
    ++bucket_begin[bucket_of[i] + 1];
  }
  for (std::size_t b = 0; b < bucket_count; ++b) bucket_begin[b + 1] += bucket_begin[b];
  std::vector<std::uint32_t> fill(bucket_begin.begin(), bucket_begin.end() - 1);
  bucket_cell_u.resize(count);
  bucket_cell_v.resize(count);
  bucket_cell.resize(count);
  slot_of_cell.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t slot = fill[bucket_of[i]]++;
    bucket_cell_u[slot] = cells[i].uv_S.x();
    bucket_cell_v[slot] = cells[i].uv_S.y();
    bucket_cell[slot] = static_cast<std::uint32_t>(i);
    slot_of_cell[i] = slot;
  }
  two_sigma2 = 2.0 * params.sensor.sigma_m * params.sensor.sigma_m;
  peak = params.sensor.peak_certainty;
  reach_d2 = std::nextafter(cutoff_m * cutoff_m, std::numeric_limits<double>::infinity());
  bucket_raise_d2.assign(count, RaiseWithinD2(0.0));
  bucket_of_cell = std::move(bucket_of);
  bucket_max_raise_d2.resize(bucket_count);
  RefreshAllBucketMax();
}

void CoverageMap::Impl::CacheNodes() {
  nodes.of_cell.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    nodes.of_cell[i] = tree.search(keys[i]);
    SWARMTWIN_DEMAND(nodes.of_cell[i] != nullptr && !tree.nodeHasChildren(nodes.of_cell[i]));
  }
}

std::optional<std::size_t> CoverageMap::Impl::IndexOf(const Eigen::Vector3d& p_W) const {
  if (!p_W.allFinite()) return std::nullopt;
  octomap::OcTreeKey key;
  if (!tree.coordToKeyChecked(p_W.x(), p_W.y(), p_W.z(), key)) return std::nullopt;
  const auto it = index_of_key.find(Pack(key));
  if (it == index_of_key.end()) return std::nullopt;
  return it->second;
}

}  // namespace swarmtwin
