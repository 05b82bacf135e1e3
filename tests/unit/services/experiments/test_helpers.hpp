#pragma once
// Builders shared by the experiments unit tests.

#include "services/common/error.hpp"
#include "services/sim/mission.hpp"

#include <functional>
#include <string>
#include <vector>

namespace swarmtwin::experiments::test_helpers {

inline std::string ThrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

/// A track of one point per 3 s tick through the given positions, all in state `state`.
inline std::vector<TrackPoint> Track(const std::vector<Uv>& positions,
                                     ControlState state = ControlState::kRandomWalk) {
  std::vector<TrackPoint> track;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    track.push_back(TrackPoint{3.0 * static_cast<double>(i), positions[i], state});
  }
  return track;
}

/// A robot that walks `moving` ticks along +u in 5 cm steps from (1, 1), then stands still for
/// `still` ticks.
inline std::vector<Uv> WalkThenStand(int moving, int still) {
  std::vector<Uv> positions;
  for (int i = 0; i <= moving; ++i) positions.emplace_back(1.0 + 0.05 * i, 1.0);
  for (int i = 0; i < still; ++i) positions.push_back(positions.back());
  return positions;
}

}  // namespace swarmtwin::experiments::test_helpers
