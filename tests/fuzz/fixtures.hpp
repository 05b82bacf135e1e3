#pragma once
// The small mission the twin-side harnesses and the seed generator share: a 1.0 m x 0.6 m patch of
// the paper's 4 m cylinder (about 60 cells at 10 cm, so that an .ot file or a checkpoint is a few
// kilobytes and every fuzz input is cheap), mission 7.
#include "services/geometry/surface.hpp"
#include "twin/model/twin_model.hpp"

#include <chrono>

namespace swarmtwin::fuzz {

inline const MissionId kMission{7};

inline const CylinderSurface& Surface() {
  static const CylinderSurface surface(4.0, 1.0, 0.6);
  return surface;
}

inline TwinModelParams ModelParams() {
  TwinModelParams params;
  params.mission_id = kMission;
  return params;
}

/// A fixed wall-clock instant, so that every run of an input is the same.
inline SteadyTime Now() { return SteadyTime{} + std::chrono::hours(1); }

}  // namespace swarmtwin::fuzz
