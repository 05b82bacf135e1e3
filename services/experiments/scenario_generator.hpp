#pragma once
/// Seeded random scenarios for testing the algorithm's generality (`swarmtwin-campaign
/// --generate N --seed S`): cylinders of radius 1–8 m (some closed all the way round) and planes,
/// patches 2–8 m per side, 0–6 sources anywhere (also near walls and corners, also two close
/// together), 0–4 obstacles (also touching a wall), 4–16 robots. Each scenario is written as a
/// scenario document and loaded by the strict scenario loader, so it is valid by construction
/// and can be saved and rerun with --scenario. Pure function of (seed, index).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "services/sim/scenario.hpp"

namespace swarmtwin::experiments {

/// The ranges drawn from (uniformly unless stated).
struct GeneratorParams {
  double plane_probability{0.25};
  double min_radius_m{1.0};
  double max_radius_m{8.0};
  double closed_probability{0.25};  ///< of a cylinder whose circumference is <= max_side_m
  double min_side_m{2.0};
  double max_side_m{8.0};
  int max_sources{6};
  double edge_probability{0.3};     ///< a source 0.1–0.4 m from a wall
  double corner_probability{0.15};  ///< a source 0.1–0.4 m from two walls
  double pair_probability{0.3};     ///< with >= 2 sources: the second 0.8–1.5 m from the first
  double min_pair_m{0.8};
  double max_pair_m{1.5};
  double min_peak_mps2{3e-4};
  double max_peak_mps2{8e-4};
  double min_sigma_u_m{0.25};
  double max_sigma_u_m{0.45};
  double min_anisotropy{1.5};  ///< sigma_v / sigma_u (propagation is stronger along the axis)
  double max_anisotropy{2.5};
  int max_obstacles{4};
  double touch_probability{0.3};  ///< an obstacle flush with a wall
  double source_obstacle_clearance_m{0.3};
  int min_robots{4};
  int max_robots{16};
};

/// Scenario `index` of the set seeded by `seed`, as a scenario document (name "gen-<seed>-<index>").
/// Obstacles never overlap, keep 0.4 m passages unless flush with a wall, and never cut the free
/// space apart; sources keep source_obstacle_clearance_m from obstacles.
nlohmann::json GenerateScenarioJson(std::uint64_t seed, int index, const GeneratorParams& params = {});

/// GenerateScenarioJson loaded by the scenario loader.
/// @throws swarmtwin::Error if the document does not load (a generator bug).
Scenario GenerateScenario(std::uint64_t seed, int index, const GeneratorParams& params = {});

}  // namespace swarmtwin::experiments
