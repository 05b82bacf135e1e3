#include "services/controller/peak_bracket.hpp"

#include "services/common/format.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "services/common/error.hpp"

namespace swarmtwin {

void PeakBracket::Reset() {
  best_uv_S_.reset();
  best_mps2_ = 0.0;
  mask_ = 0;
}

int PeakBracket::SectorOf(const Uv& d_S) const {
  double angle = std::atan2(d_S.y(), d_S.x());
  if (angle < 0.0) angle += 2.0 * std::numbers::pi;
  const int sector = static_cast<int>(angle / (2.0 * std::numbers::pi) * params_.sectors);
  return sector >= params_.sectors ? params_.sectors - 1 : sector;
}

void PeakBracket::Add(const Surface& surface, const Uv& uv_S, double amplitude_mps2) {
  if (!best_uv_S_ || amplitude_mps2 > best_mps2_ + params_.improvement_margin_mps2) {
    best_uv_S_ = uv_S;
    best_mps2_ = amplitude_mps2;
    mask_ = 0;
    return;
  }
  if (amplitude_mps2 > best_mps2_) {
    best_uv_S_ = uv_S;
    best_mps2_ = amplitude_mps2;
    return;
  }
  if (amplitude_mps2 >= best_mps2_ - params_.lower_margin_mps2) return;
  const Uv d_S = surface.Displacement(*best_uv_S_, uv_S);
  const double distance = d_S.norm();
  if (distance < params_.probe_min_m || distance > params_.probe_max_m) return;
  mask_ |= 1u << SectorOf(d_S);
}

bool PeakBracket::Blocked(const Surface& surface, int sector) const {
  const double angle = (sector + 0.5) * 2.0 * std::numbers::pi / params_.sectors;
  const Uv probe_S = surface.Normalize(*best_uv_S_ + 2.0 * params_.probe_min_m *
                                                         Uv(std::cos(angle), std::sin(angle)));
  // Only the patch's walls block a sector. An obstacle does not: it shadows the field behind
  // it, and next to its corner the shadow's edge makes a real local maximum of the sensed field
  // (one was declared, 1.4e-4 m/s² at a ridge's corner, when an obstacle blocked a sector).
  // A sector towards an obstacle must hold a lower reading taken beside the obstacle.
  if (!surface.Contains(probe_S)) return true;
  return surface.WallDistance(probe_S) < params_.blocked_clearance_m;
}

bool PeakBracket::Complete(const Surface& surface) const {
  if (!best_uv_S_) return false;
  int probed = 0;
  for (int sector = 0; sector < params_.sectors; ++sector) {
    if ((mask_ & (1u << sector)) != 0) {
      ++probed;
    } else if (!Blocked(surface, sector)) {
      return false;
    }
  }
  return 2 * probed >= params_.sectors;
}

}  // namespace swarmtwin
