#include "services/coverage/coverage_map.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace swarmtwin {
namespace {

// Smallest certainty stored in the OcTree: octomap keeps log-odds, and p = 0 (or 1) would be
// -inf (+inf). Cells hold max(c, kMinStored) (and min(c, 1 - kMinStored)) in the tree; values
// read back within kDecodeSlack of either end decode to exactly 0 (1). The flat array keeps the
// exact value.
constexpr double kMinStored = 1e-6;
constexpr double kDecodeSlack = kMinStored * 1.001;
// Regular samples per voxel length when building the cells (the brief's step <= resolution / 4):
// they pick each cell's fallback representative point, the sample nearest the voxel centre.
constexpr double kSamplesPerVoxel = 4.0;
// Largest raster Unrolled() builds (about 400 MB of floats): beyond it pixel_m is surely a typo.
constexpr std::size_t kMaxRasterPixels = 100'000'000;

std::uint64_t Pack(const octomap::OcTreeKey& key) {
  return (static_cast<std::uint64_t>(key[0]) << 32) | (static_cast<std::uint64_t>(key[1]) << 16) |
         static_cast<std::uint64_t>(key[2]);
}

float StoredLogOdds(double certainty) {
  return octomap::logodds(std::clamp(certainty, kMinStored, 1.0 - kMinStored));
}

double DecodeProbability(double p) {
  if (p <= kDecodeSlack) return 0.0;
  if (p >= 1.0 - kDecodeSlack) return 1.0;
  return p;
}

struct OtHeader {
  std::string id;          // the tree type, "OcTree" for a coverage map
  double resolution_m{0.0};
  std::size_t size{0};     // nodes
  std::size_t data_pos{0};  // where the node data starts
};

// Checks the structure of an .ot stream (header, then exactly `size` nodes of a float and a
// child-mask byte, no deeper than the tree depth) before octomap's reader sees it: that reader
// recurses on whatever bytes it gets and has no bounds checks for truncated or corrupt data.
OtHeader ValidateOtBytes(const std::string& bytes, const std::string& where) {
  static const std::string kFirstLine = "# Octomap OcTree file";
  if (bytes.compare(0, kFirstLine.size(), kFirstLine) != 0) {
    ThrowInvalidArgument(where + "the stream does not start with \"" + kFirstLine + "\" (not an .ot file)");
  }
  std::size_t pos = 0;
  OtHeader header;
  std::size_t& declared_size = header.size;
  bool have_size = false;
  bool have_res = false;
  bool have_data = false;
  while (pos < bytes.size()) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) break;
    const std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream tokens(line);
    std::string token;
    tokens >> token;
    if (token == "data") {
      have_data = true;
      break;
    }
    if (token == "size") have_size = static_cast<bool>(tokens >> declared_size);
    if (token == "res") have_res = tokens >> header.resolution_m && header.resolution_m > 0.0;
    if (token == "id") tokens >> header.id;
  }
  if (!have_data || !have_size || !have_res || header.id.empty()) {
    ThrowInvalidArgument(where + "the .ot header lacks an \"id\", \"size\", \"res\" (> 0) or \"data\" line");
  }
  header.data_pos = pos;
  if (declared_size == 0) {  // an empty tree (a map without cells): no node data at all
    if (pos != bytes.size()) ThrowInvalidArgument(where + "an empty .ot tree is followed by data");
    return header;
  }
  constexpr std::size_t kNodeBytes = sizeof(float) + 1;
  constexpr int kMaxDepth = 16;
  // Iterative walk: remaining children to visit at each open depth.
  std::vector<int> pending;
  std::size_t nodes = 0;
  bool root = true;
  while (root || !pending.empty()) {
    if (!root) {
      if (pending.back() == 0) {
        pending.pop_back();
        continue;
      }
      --pending.back();
    }
    root = false;
    if (bytes.size() - pos < kNodeBytes) {
      ThrowInvalidArgument(where + "the .ot data ends after " + std::to_string(nodes) +
                   " nodes (truncated)");
    }
    const unsigned char mask = static_cast<unsigned char>(bytes[pos + sizeof(float)]);
    pos += kNodeBytes;
    ++nodes;
    const int children = std::popcount(mask);
    if (children > 0) {
      if (static_cast<int>(pending.size()) >= kMaxDepth) {
        ThrowInvalidArgument(where + "the .ot data nests deeper than " + std::to_string(kMaxDepth) +
                     " levels (corrupt)");
      }
      pending.push_back(children);
    }
  }
  if (nodes != declared_size) {
    ThrowInvalidArgument(where + "the .ot header declares " + std::to_string(declared_size) +
                 " nodes, the data holds " + std::to_string(nodes));
  }
  if (pos != bytes.size()) {
    ThrowInvalidArgument(where + std::to_string(bytes.size() - pos) +
                 " bytes follow the .ot data (corrupt or concatenated)");
  }
  return header;
}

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

void ValidateParams(const CoverageMapParams& params) {
  const std::string where = "CoverageMap: params.";
  if (!std::isfinite(params.resolution_m) || params.resolution_m <= 0.0) {
    ThrowInvalidArgument(where + "resolution_m = " + FormatNumber(params.resolution_m) +
                 " is not valid; expected a finite value > 0");
  }
  if (!(params.covered_threshold > 0.0 && params.covered_threshold <= 1.0)) {
    ThrowInvalidArgument(where + "covered_threshold = " + FormatNumber(params.covered_threshold) +
                 " is not valid; expected a value in (0, 1]");
  }
  if (!std::isfinite(params.sensor.sigma_m) || params.sensor.sigma_m <= 0.0) {
    ThrowInvalidArgument(where + "sensor.sigma_m = " + FormatNumber(params.sensor.sigma_m) +
                 " is not valid; expected a finite value > 0");
  }
  if (!(params.sensor.peak_certainty > 0.0 && params.sensor.peak_certainty <= 1.0)) {
    ThrowInvalidArgument(where + "sensor.peak_certainty = " + FormatNumber(params.sensor.peak_certainty) +
                 " is not valid; expected a value in (0, 1]");
  }
  if (!std::isfinite(params.sensor.cutoff_sigmas) || params.sensor.cutoff_sigmas <= 0.0) {
    ThrowInvalidArgument(where + "sensor.cutoff_sigmas = " + FormatNumber(params.sensor.cutoff_sigmas) +
                 " is not valid; expected a finite value > 0");
  }
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// SensorModelParams

double SensorModelParams::CertaintyAt(double distance_m) const {
  const double d = std::abs(distance_m);
  if (!(d <= cutoff_m())) return 0.0;  // also NaN
  return peak_certainty * std::exp(-d * d / (2.0 * sigma_m * sigma_m));
}

double SensorModelParams::SweepWidth(double threshold) const {
  if (threshold > peak_certainty) return 0.0;
  if (threshold <= 0.0) return 2.0 * cutoff_m();
  // Beyond the cutoff nothing is raised, so the strip is never wider than 2 cutoffs.
  return std::min(2.0 * sigma_m * std::sqrt(2.0 * std::log(peak_certainty / threshold)),
                  2.0 * cutoff_m());
}

// ----------------------------------------------------------------------------------------------
// Impl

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
    nodes.of_cell[i]->setLogOdds(StoredLogOdds(value));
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
  const std::vector<double> us = SampleCoordinates(s, resolution, /*along_u=*/true);
  const std::vector<double> vs = SampleCoordinates(s, resolution, /*along_u=*/false);

  // Each sample stands for the rectangle between the midpoints to its neighbours (the surfaces
  // are developable: (u, v) metres are surface metres), so a voxel's samples sum to its area.
  const std::vector<double> us_width = SampleWidths(us, u_length);
  const std::vector<double> vs_width = SampleWidths(vs, v_length);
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
  //    when that lies in the voxel and is inspectable, else the nearest sample.
  const std::size_t count = candidates.size();
  cells.reserve(count);
  keys.reserve(count);
  index_of_key.reserve(count);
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
    index_of_key.emplace(Pack(candidate.key), static_cast<std::uint32_t>(cells.size()));
    cells.push_back({uv_S, center_W, candidate.area_m2});
    area_m2 += candidate.area_m2;
    keys.push_back(candidate.key);
  }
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

template <typename Fn>
void CoverageMap::Impl::ForEachCellIn(const RectUv& region, Fn&& fn) const {
  const double u_length = surface->u_length_m();
  double intervals[2][2];
  int interval_count = 1;
  if (!surface->wraps_u()) {
    intervals[0][0] = region.u_min_m;
    intervals[0][1] = region.u_max_m;
  } else if (region.u_max_m - region.u_min_m >= u_length) {
    intervals[0][0] = 0.0;
    intervals[0][1] = u_length;
  } else {
    const double a = surface->Normalize(Uv(region.u_min_m, 0.0)).x();
    const double b = a + (region.u_max_m - region.u_min_m);
    intervals[0][0] = a;
    intervals[0][1] = std::min(b, u_length);
    if (b > u_length) {
      intervals[1][0] = 0.0;
      intervals[1][1] = b - u_length;
      interval_count = 2;
    }
  }
  const int bv_begin = BucketV(region.v_min_m);
  const int bv_end = BucketV(region.v_max_m);
  for (int k = 0; k < interval_count; ++k) {
    const double u_lo = intervals[k][0];
    const double u_hi = intervals[k][1];
    if (u_hi < u_lo) continue;
    const int bu_begin = BucketU(u_lo);
    const int bu_end = BucketU(u_hi);
    for (int bv = bv_begin; bv <= bv_end; ++bv) {
      for (int bu = bu_begin; bu <= bu_end; ++bu) {
        const std::size_t b = static_cast<std::size_t>(bv) * buckets_u + bu;
        for (std::uint32_t slot = bucket_begin[b]; slot < bucket_begin[b + 1]; ++slot) {
          const double u = bucket_cell_u[slot];
          const double v = bucket_cell_v[slot];
          if (u >= u_lo && u <= u_hi && v >= region.v_min_m && v <= region.v_max_m) {
            fn(bucket_cell[slot]);
          }
        }
      }
    }
  }
}

RegionCoverage CoverageMap::Impl::Coverage(const RectUv& region, double threshold) const {
  RegionCoverage result;
  result.region = region;
  double covered_m2 = 0.0;
  double certainty_m2 = 0.0;
  ForEachCellIn(region, [&](std::uint32_t i) {
    const double area = cells[i].area_m2;
    ++result.cells;
    result.area_m2 += area;
    certainty_m2 += certainty[i] * area;
    if (certainty[i] >= threshold) covered_m2 += area;
  });
  if (result.area_m2 > 0.0) {
    result.covered_fraction = std::min(1.0, covered_m2 / result.area_m2);
    result.mean_certainty = std::min(1.0, certainty_m2 / result.area_m2);
  }
  return result;
}

// ----------------------------------------------------------------------------------------------
// CoverageMap

CoverageMap::CoverageMap(const Surface& surface, const CoverageMapParams& params)
    : surface_(&surface), params_(params) {
  ValidateParams(params_);
  impl_ = std::make_unique<Impl>(surface, params_);
}

CoverageMap::CoverageMap(const Surface* surface, const CoverageMapParams& params,
                         std::unique_ptr<Impl> impl, Totals totals)
    : surface_(surface), params_(params), impl_(std::move(impl)), totals_(totals) {}

CoverageMap::~CoverageMap() = default;
CoverageMap::CoverageMap(CoverageMap&&) noexcept = default;
CoverageMap& CoverageMap::operator=(CoverageMap&&) noexcept = default;

CoverageMap CoverageMap::Clone() const {
  auto copy = std::make_unique<Impl>(*impl_);
  copy->CacheNodes();
  return CoverageMap(surface_, params_, std::move(copy), totals_);
}

std::size_t CoverageMap::Observe(const Uv& uv_S) {
  if (!std::isfinite(uv_S.x()) || !std::isfinite(uv_S.y())) {
    ThrowInvalidArgument("CoverageMap::Observe: uv_S = " + FormatVector(uv_S) + " is not finite");
  }
  if (!surface_->IsInspectable(uv_S)) {
    std::string why = "outside the patch [0, " + FormatNumber(surface_->u_length_m()) + "] x [0, " +
                      FormatNumber(surface_->v_length_m()) + "]";
    if (surface_->Contains(uv_S)) why = "inside an obstacle";
    ThrowInvalidArgument("CoverageMap::Observe: uv_S = " + FormatVector(uv_S) + " is not inspectable (" + why +
                 "); expected a point of the inspectable surface");
  }
  Impl& m = *impl_;
  const Uv n = surface_->Normalize(uv_S);
  const bool wraps = surface_->wraps_u();
  const double u_length = surface_->u_length_m();
  // The short way round a cylinder: d_u = min(d_u, wrap - d_u), no branch.
  const double wrap = wraps ? u_length : std::numeric_limits<double>::infinity();
  const double inv_two_sigma2 = 1.0 / (2.0 * params_.sensor.sigma_m * params_.sensor.sigma_m);
  const double peak = params_.sensor.peak_certainty;
  const double threshold = params_.covered_threshold;
  const int bu = m.BucketU(n.x());
  const int bv = m.BucketV(n.y());
  // The squared distance from the sample to a neighbouring bucket's rectangle: one bucket width
  // minus the sample's offset in its own bucket, per axis (0 for its own row or column). Around a
  // cylinder of fewer than 3 buckets a neighbour is also reached the other way: no gap along u.
  const double in_u = n.x() - bu * m.bucket_u_m;
  const double in_v = n.y() - bv * m.bucket_v_m;
  const bool gap_u_valid = !wraps || m.buckets_u >= 3;
  const auto gap = [](int d, double in, double width) {
    return d < 0 ? std::max(0.0, in) : d > 0 ? std::max(0.0, width - in) : 0.0;
  };
  std::size_t raised = 0;
  for (int jv = std::max(bv - 1, 0); jv <= std::min(bv + 1, m.buckets_v - 1); ++jv) {
    const double gap_v = gap(jv - bv, in_v, m.bucket_v_m);
    for (int du = -1; du <= 1; ++du) {
      int ju = bu + du;
      if (wraps) {
        // With fewer than 3 buckets a bucket is visited twice: harmless, raising is idempotent.
        ju = (ju + m.buckets_u) % m.buckets_u;
      } else if (ju < 0 || ju >= m.buckets_u) {
        continue;
      }
      const std::size_t b = static_cast<std::size_t>(jv) * m.buckets_u + ju;
      const double gap_u = gap_u_valid ? gap(du, in_u, m.bucket_u_m) : 0.0;
      if (gap_u * gap_u + gap_v * gap_v >= m.bucket_max_raise_d2[b]) continue;
      const std::uint32_t end = m.bucket_begin[b + 1];
      const std::size_t raised_before = raised;
      for (std::uint32_t slot = m.bucket_begin[b]; slot < end; ++slot) {
        const double d_u0 = std::abs(m.bucket_cell_u[slot] - n.x());
        const double d_u = std::min(d_u0, wrap - d_u0);
        const double d_v = m.bucket_cell_v[slot] - n.y();
        const double d2 = d_u * d_u + d_v * d_v;
        if (!(d2 < m.bucket_raise_d2[slot])) continue;
        const double value = peak * std::exp(-d2 * inv_two_sigma2);
        if (m.Raise(m.bucket_cell[slot], value, threshold, totals_)) {
          ++raised;
        }
      }
      if (raised != raised_before) m.RefreshBucketMax(b);
    }
  }
  return raised;
}

bool CoverageMap::Raise(std::size_t cell, double certainty) {
  if (cell >= impl_->cells.size()) {
    ThrowInvalidArgument("CoverageMap::Raise: cell " + std::to_string(cell) +
                 " does not exist; expected an index below " +
                 std::to_string(impl_->cells.size()));
  }
  if (!(certainty >= 0.0 && certainty <= 1.0)) {
    ThrowInvalidArgument("CoverageMap::Raise: certainty " + FormatNumber(certainty) + " for cell " +
                 std::to_string(cell) + " is not valid; expected a value in [0, 1]");
  }
  const bool raised =
      impl_->Raise(cell, certainty, params_.covered_threshold, totals_);
  if (raised) impl_->RefreshBucketMax(impl_->bucket_of_cell[cell]);
  return raised;
}

void CoverageMap::MergeFrom(const CoverageMap& other) {
  if (&other == this) return;
  const Impl& theirs = *other.impl_;
  if (theirs.keys.size() != impl_->keys.size() ||
      other.params_.resolution_m != params_.resolution_m || theirs.keys != impl_->keys) {
    ThrowInvalidArgument("CoverageMap::MergeFrom: the other map has " +
                 std::to_string(theirs.keys.size()) + " cells at resolution_m = " +
                 FormatNumber(other.params_.resolution_m) + ", this one " +
                 std::to_string(impl_->keys.size()) + " at " + FormatNumber(params_.resolution_m) +
                 "; expected maps built for the same surface and params");
  }
  for (std::size_t i = 0; i < theirs.certainty.size(); ++i) {
    impl_->Raise(i, theirs.certainty[i], params_.covered_threshold, totals_);
  }
  impl_->RefreshAllBucketMax();
}

std::size_t CoverageMap::cell_count() const { return impl_->cells.size(); }

const CoverageCell& CoverageMap::cell(std::size_t i) const {
  SWARMTWIN_DEMAND(i < impl_->cells.size());
  return impl_->cells[i];
}

double CoverageMap::certainty(std::size_t i) const {
  SWARMTWIN_DEMAND(i < impl_->certainty.size());
  return impl_->certainty[i];
}

std::optional<double> CoverageMap::CertaintyAt(const Eigen::Vector3d& p_W) const {
  const std::optional<std::size_t> i = impl_->IndexOf(p_W);
  if (!i) return std::nullopt;
  return impl_->certainty[*i];
}

std::optional<std::size_t> CoverageMap::CellAtUv(const Uv& uv_S) const {
  if (!surface_->Contains(uv_S)) return std::nullopt;
  return impl_->IndexOf(surface_->PointAt(uv_S));
}

std::optional<double> CoverageMap::CertaintyAtUv(const Uv& uv_S) const {
  const std::optional<std::size_t> i = CellAtUv(uv_S);
  if (!i) return std::nullopt;
  return impl_->certainty[*i];
}

double CoverageMap::covered_fraction() const {
  const double area = impl_->area_m2;
  return area > 0.0 ? std::min(1.0, totals_.covered_area_m2 / area) : 0.0;
}

double CoverageMap::mean_certainty() const {
  const double area = impl_->area_m2;
  return area > 0.0 ? std::min(1.0, totals_.certainty_area_m2 / area) : 0.0;
}

double CoverageMap::area_m2() const { return impl_->area_m2; }

RegionCoverage CoverageMap::CoverageOf(const RectUv& region) const {
  const bool finite = std::isfinite(region.u_min_m) && std::isfinite(region.u_max_m) &&
                      std::isfinite(region.v_min_m) && std::isfinite(region.v_max_m);
  if (!finite || region.u_min_m > region.u_max_m || region.v_min_m > region.v_max_m) {
    ThrowInvalidArgument("CoverageMap::CoverageOf: region [" + FormatNumber(region.u_min_m) + ", " +
                 FormatNumber(region.u_max_m) + "] x [" + FormatNumber(region.v_min_m) + ", " +
                 FormatNumber(region.v_max_m) + "] is not valid; expected finite bounds with min <= max");
  }
  return impl_->Coverage(region, params_.covered_threshold);
}

std::vector<RegionCoverage> CoverageMap::LeastCovered(double window_m, double stride_m,
                                                      std::size_t k) const {
  if (!std::isfinite(window_m) || window_m <= 0.0 || !std::isfinite(stride_m) ||
      stride_m <= 0.0) {
    ThrowInvalidArgument("CoverageMap::LeastCovered: window_m = " + FormatNumber(window_m) + ", stride_m = " +
                 FormatNumber(stride_m) + " are not valid; expected finite values > 0");
  }
  constexpr double kEdge = 1e-9;
  // Counted before the origins are listed: a tiny stride would otherwise grow them without bound.
  constexpr double kMaxWindows = 1e7;
  const double per_u = surface_->u_length_m() / stride_m + 2.0;
  const double per_v = surface_->v_length_m() / stride_m + 2.0;
  if (per_u * per_v > kMaxWindows) {
    ThrowInvalidArgument("CoverageMap::LeastCovered: stride_m = " + FormatNumber(stride_m) +
                 " gives more than 1e7 windows; expected a larger stride");
  }
  // Window origins along one axis; `wraps`: windows may run across the seam.
  auto origins = [&](double length, bool wraps, double& width) {
    std::vector<double> result;
    width = std::min(window_m, length);
    if (window_m >= length) {
      result.push_back(0.0);
      return result;
    }
    for (double o = 0.0;; o += stride_m) {
      if (wraps ? o >= length - kEdge : o + window_m > length + kEdge) break;
      result.push_back(o);
    }
    if (!wraps && result.back() + window_m < length - kEdge) result.push_back(length - window_m);
    return result;
  };
  double width_u = 0.0;
  double width_v = 0.0;
  const std::vector<double> us = origins(surface_->u_length_m(), surface_->wraps_u(), width_u);
  const std::vector<double> vs = origins(surface_->v_length_m(), false, width_v);
  if (us.size() * vs.size() > 10'000'000) {
    ThrowInvalidArgument("CoverageMap::LeastCovered: stride_m = " + FormatNumber(stride_m) +
                 " gives more than 1e7 windows; expected a larger stride");
  }
  std::vector<RegionCoverage> windows;
  windows.reserve(us.size() * vs.size());
  for (const double v0 : vs) {
    for (const double u0 : us) {
      RegionCoverage w =
          impl_->Coverage(RectUv{u0, u0 + width_u, v0, v0 + width_v}, params_.covered_threshold);
      if (w.cells > 0) windows.push_back(w);
    }
  }
  auto lower = [](const RegionCoverage& a, const RegionCoverage& b) {
    if (a.covered_fraction != b.covered_fraction) return a.covered_fraction < b.covered_fraction;
    if (a.mean_certainty != b.mean_certainty) return a.mean_certainty < b.mean_certainty;
    if (a.region.u_min_m != b.region.u_min_m) return a.region.u_min_m < b.region.u_min_m;
    return a.region.v_min_m < b.region.v_min_m;
  };
  const std::size_t keep = std::min(k, windows.size());
  std::partial_sort(windows.begin(), windows.begin() + static_cast<std::ptrdiff_t>(keep),
                    windows.end(), lower);
  windows.resize(keep);
  return windows;
}

CoverageMap::Raster CoverageMap::Unrolled(double pixel_m) const {
  if (!std::isfinite(pixel_m) || pixel_m <= 0.0) {
    ThrowInvalidArgument("CoverageMap::Unrolled: pixel_m = " + FormatNumber(pixel_m) +
                 " is not valid; expected a finite value > 0");
  }
  const double nu_real = std::ceil(surface_->u_length_m() / pixel_m - 1e-9);
  const double nv_real = std::ceil(surface_->v_length_m() / pixel_m - 1e-9);
  if (nu_real * nv_real > static_cast<double>(kMaxRasterPixels)) {
    ThrowInvalidArgument("CoverageMap::Unrolled: pixel_m = " + FormatNumber(pixel_m) + " gives " +
                 FormatNumber(nu_real * nv_real) + " pixels; expected at most " +
                 std::to_string(kMaxRasterPixels));
  }
  Raster raster;
  raster.nu = std::max(1, static_cast<int>(nu_real));
  raster.nv = std::max(1, static_cast<int>(nv_real));
  raster.pixel_m = pixel_m;
  raster.values.assign(static_cast<std::size_t>(raster.nu) * raster.nv, -1.0F);
  for (int iv = 0; iv < raster.nv; ++iv) {
    for (int iu = 0; iu < raster.nu; ++iu) {
      const Uv centre((iu + 0.5) * pixel_m, (iv + 0.5) * pixel_m);
      if (!surface_->IsInspectable(centre)) continue;
      if (const std::optional<std::size_t> i = CellAtUv(centre)) {
        raster.values[static_cast<std::size_t>(iv) * raster.nu + iu] =
            static_cast<float>(impl_->certainty[*i]);
      }
    }
  }
  return raster;
}

void CoverageMap::WriteOt(std::ostream& out) const {
  // Inner nodes are kept lazily (Raise writes only leaves); bring them up to date for viewers.
  impl_->tree.updateInnerOccupancy();
  if (!impl_->tree.write(out) || !out) {
    throw Error(ErrorCode::kMiddleware, "CoverageMap::WriteOt: octomap::OcTree::write failed "
                                        "(the output stream is in a failed state)");
  }
}

void CoverageMap::WriteOtFile(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw Error(ErrorCode::kMiddleware,
                "CoverageMap::WriteOtFile(" + path + "): cannot open the file for writing");
  }
  WriteOt(out);
  out.close();
  if (!out) {
    throw Error(ErrorCode::kMiddleware,
                "CoverageMap::WriteOtFile(" + path + "): writing the file failed");
  }
}

void CoverageMap::RaiseFromOt(std::istream& in) {
  const std::string where = "CoverageMap::RaiseFromOt: ";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const OtHeader header = ValidateOtBytes(bytes, where);
  if (header.id != "OcTree") {
    ThrowInvalidArgument(where + "the stream holds an octomap " + header.id + "; expected an OcTree");
  }
  // The .ot header prints the resolution with 6 significant digits.
  if (std::abs(header.resolution_m - params_.resolution_m) > 1e-5 * params_.resolution_m) {
    ThrowInvalidArgument(where + "the stream's resolution " + FormatNumber(header.resolution_m) +
                 " m differs from this map's " + FormatNumber(params_.resolution_m) + " m");
  }
  // The node data read straight into an OcTree: octomap's AbstractOcTree::read would parse the
  // header again and print "Reading octree type ..." on stderr for every read.
  auto tree = std::make_unique<octomap::OcTree>(header.resolution_m);
  if (header.size > 0) {
    std::istringstream stream(bytes.substr(header.data_pos));
    tree->readData(stream);
    if (!stream) ThrowInvalidArgument(where + "octomap could not read the node data");
  }
  // Every leaf must be one of this map's cells, at full depth, and every cell must be there.
  std::vector<double> values(impl_->cells.size(), -1.0);
  std::size_t leaves = 0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    ++leaves;
    const auto found = impl_->index_of_key.find(Pack(it.getKey()));
    if (it.getDepth() != tree->getTreeDepth() || found == impl_->index_of_key.end()) {
      const octomap::point3d c = it.getCoordinate();
      ThrowInvalidArgument(where + "the stream has a voxel at (" + FormatNumber(c.x()) + ", " + FormatNumber(c.y()) + ", " +
                   FormatNumber(c.z()) + ") of size " + FormatNumber(it.getSize()) +
                   " m that is not a cell of this map; expected a file written by WriteOt for "
                   "the same surface and params");
    }
    const double p = it->getOccupancy();
    if (!std::isfinite(p)) {
      ThrowInvalidArgument(where + "the voxel of cell " + std::to_string(found->second) +
                   " has a non-finite occupancy");
    }
    values[found->second] = DecodeProbability(p);
  }
  if (leaves != impl_->cells.size()) {
    ThrowInvalidArgument(where + "the stream has " + std::to_string(leaves) + " voxels, this map " +
                 std::to_string(impl_->cells.size()) +
                 " cells; expected a file written by WriteOt for the same surface and params");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    impl_->Raise(i, values[i], params_.covered_threshold, totals_);
  }
  impl_->RefreshAllBucketMax();
}

}  // namespace swarmtwin
