#pragma once
/// How a twin split into M shards by surface region divides the coverage map (SCALE.md §6):
/// M strips of equal width along u, shard K owning the cells whose representative point lies in
/// strip K. A sample is applied by every shard whose strip lies within `margin_m` (the sensor
/// cutoff) of it in u, so each shard's owned cells get exactly the samples that can raise them,
/// and the owned cells of all shards together are the single-twin map cell by cell (max-register:
/// the samples applied twice near a boundary change nothing). Ownership is disjoint, so the mission's
/// coverage is the sum of the shards' covered areas over the sum of their areas.
/// Surface coordinates (u, v) in metres. Immutable after construction; thread-safe to share.

#include "services/geometry/surface.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin {

/// One shard of M: index in [0, count).
struct ShardId {
  int index{0};
  int count{1};
};

/// @throws swarmtwin::Error (kInvalidArgument) unless 0 <= index < count <= 256, naming `where`
/// and the values: `CoverageMap: params.shard = 4/4 is not valid; expected K/M with ...`.
void ValidateShard(const ShardId& shard, const std::string& where);

/// Parses "K/M" (e.g. "0/4").
/// @throws swarmtwin::Error (kInvalidArgument) naming the text and the valid form:
/// `--shard: expected K/M with integers 0 <= K < M <= 256, got "4/4"`.
ShardId ParseShard(std::string_view text);

class RegionShards {
 public:
  /// `count` strips over u in [0, u_length_m); `wraps`: u is periodic (a closed cylinder), so the
  /// first and last strips are neighbours.
  /// @throws swarmtwin::Error (kInvalidArgument) for a non-positive or non-finite length, a count
  /// outside [1, 256], or a negative or non-finite margin.
  RegionShards(double u_length_m, int count, double margin_m, bool wraps);
  /// For a surface: its u length and wrapping, margin = the sensor's cutoff.
  RegionShards(const Surface& surface, int count, double margin_m);

  /// The shard whose strip contains u (u outside [0, L) is clamped, or wrapped when u wraps).
  int OwnerOf(const Uv& uv_S) const;
  /// Every shard that must apply a sample at uv_S, the owner first, each once.
  std::vector<int> ShardsTouching(const Uv& uv_S) const;
  /// Distance in u from u_m to strip `shard` (0 inside it; the short way round when u wraps), m.
  double DistanceToStrip(double u_m, int shard) const;
  int count() const { return count_; }
  double strip_width_m() const { return width_m_; }

 private:
  int StripOf(double u_m) const;
  double length_m_;
  int count_;
  double margin_m_;
  bool wraps_;
  double width_m_;
};

/// The covered and total area of the cells one shard owns (MissionStatus.covered_area_m2,
/// total_area_m2), m².
struct ShardCoverage {
  double covered_area_m2{0.0};
  double total_area_m2{0.0};
};
/// The mission's covered fraction over region shards: Σ covered / Σ total; 0 if no area.
double MergedCoveredFraction(const std::vector<ShardCoverage>& shards);

}  // namespace swarmtwin
