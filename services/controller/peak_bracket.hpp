#pragma once
/// Source confirmation evidence: is the best reading of a niche a peak? It is, once readings
/// clearly lower than it have been taken on every side of it.

#include <cstdint>
#include <optional>

#include "services/geometry/surface.hpp"

namespace swarmtwin {

/// Defaults and why:
/// - sectors = 8: a lower reading in each 45° sector around the best rules out a slope in any
///   direction (on a slope, the uphill sector keeps producing higher readings, which move the
///   best). 60° sectors left room for a narrow uphill direction beside a lower reading in the same
///   sector (a shadow edge, a flank along a source's long axis): with 6, the paper mode declared 3
///   false sources and missed 3 in 400 missions of Scenarios I/II, with 8 none; 12 sectors were
///   too many to fill and missed 4 (EXPERIMENTS.md section 2).
/// - probe_min_m = 0.05 (one gait step), probe_max_m = 0.4: readings in this ring count; farther
///   ones say little about this point.
/// - improvement_margin_mps2 = 5e-6 (one noise σ of the paper's sensor): a reading must beat the
///   best by more than this to reset the sectors (smaller gains move the best, keep the sectors).
/// - lower_margin_mps2 = 1e-5 (two noise σ): a sector counts only for a reading lower than the
///   best by more than this. The best is the maximum of many noisy readings, so it is biased
///   upwards by a σ or two; without a margin, readings a step uphill on a slope often fail to
///   beat it and a slope passes for a peak. At the paper's peaks the field drops by 2σ within
///   0.1 m across and 0.14 m along the cylinder, inside the ring.
/// - blocked_clearance_m = 0.05: a sector whose probe point (2 · probe_min_m out) is off the
///   patch or closer than this to one of its walls cannot be probed and counts as bracketed, so
///   that sources next to walls can be confirmed; but at least half the sectors must hold a real
///   lower reading. Obstacles do not block a sector: the field's shadow edge next to an
///   obstacle's corner is a real local maximum, which only a lower reading beside the obstacle
///   tells from a source (a source closer than ~0.1 m to an obstacle is therefore not confirmed).
struct PeakBracketParams {
  int sectors{8};
  double probe_min_m{0.05};
  double probe_max_m{0.4};
  double improvement_margin_mps2{5e-6};
  double lower_margin_mps2{1e-5};
  double blocked_clearance_m{0.05};
};

/// Tracks the best of a stream of readings and which sectors around it hold a clearly lower
/// reading. Thread-compatible.
class PeakBracket {
 public:
  explicit PeakBracket(const PeakBracketParams& params) : params_(params) {}

  /// Forgets everything.
  void Reset();
  /// Feeds one reading taken at uv_S. A reading above the best by more than the margin becomes
  /// the best and clears the sectors; a smaller gain moves the best there and keeps them.
  void Add(const Surface& surface, const Uv& uv_S, double amplitude_mps2);
  /// True if every sector holds a lower reading or is blocked by a wall, and at
  /// least half of them hold a lower reading.
  bool Complete(const Surface& surface) const;

  const std::optional<Uv>& best_uv_S() const { return best_uv_S_; }
  double best_mps2() const { return best_mps2_; }
  std::uint32_t sector_mask() const { return mask_; }
  /// The sector (0 .. sectors-1, counter-clockwise from +u) of direction d_S.
  int SectorOf(const Uv& d_S) const;

 private:
  bool Blocked(const Surface& surface, int sector) const;

  PeakBracketParams params_;
  std::optional<Uv> best_uv_S_;
  double best_mps2_{0.0};
  std::uint32_t mask_{0};
};

}  // namespace swarmtwin
