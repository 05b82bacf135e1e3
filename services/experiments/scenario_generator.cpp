#include "services/experiments/scenario_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "services/controller/path_planner.hpp"
#include "services/sim/mission.hpp"

namespace swarmtwin::experiments {
namespace {

constexpr std::uint64_t kGeneratorStream = 101;
constexpr double kPassageM = 0.4;
constexpr double kWallMarginM = 0.1;

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double Uniform(double low, double high) {
    if (!(high > low)) return low;
    return std::uniform_real_distribution<double>(low, high)(rng_);
  }
  int Integer(int low, int high) { return std::uniform_int_distribution<int>(low, high)(rng_); }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }

 private:
  std::mt19937_64 rng_;
};

std::unique_ptr<Surface> MakeSurface(const std::string& kind, double radius_m, double u_m, double v_m) {
  if (kind == "plane") return std::make_unique<PlaneSurface>(u_m, v_m);
  return std::make_unique<CylinderSurface>(radius_m, u_m, v_m);
}

bool Overlaps(const RectUv& a, const RectUv& b, double gap_m) {
  return a.u_min_m < b.u_max_m + gap_m && b.u_min_m < a.u_max_m + gap_m &&
         a.v_min_m < b.v_max_m + gap_m && b.v_min_m < a.v_max_m + gap_m;
}

// Every free cell of the planner's grid (0.12 m clearance) reaches every other.
bool FreeSpaceConnected(const Surface& surface) {
  WavefrontPlanner planner(surface, PathPlannerParams{});
  std::optional<Uv> first;
  std::vector<Uv> free;
  const double cell = PathPlannerParams{}.cell_m;
  for (int iv = 0; iv < planner.nv(); ++iv) {
    for (int iu = 0; iu < planner.nu(); ++iu) {
      if (!planner.IsFreeCell(iu, iv)) continue;
      free.emplace_back((iu + 0.5) * cell, (iv + 0.5) * cell);
    }
  }
  if (free.empty()) return false;
  if (!planner.SetGoal(free.front())) return false;
  return std::all_of(free.begin(), free.end(),
                     [&](const Uv& uv_S) { return planner.PathLength(uv_S).has_value(); });
}

}  // namespace

nlohmann::json GenerateScenarioJson(std::uint64_t seed, int index, const GeneratorParams& p) {
  Draw draw(DeriveSeed(seed, static_cast<std::uint64_t>(index), kGeneratorStream));
  nlohmann::json doc;
  doc["name"] = "gen-" + std::to_string(seed) + "-" + std::to_string(index);

  const bool plane = draw.Chance(p.plane_probability);
  const double radius_m = draw.Uniform(p.min_radius_m, p.max_radius_m);
  const double circumference_m = 2.0 * std::numbers::pi * radius_m;
  double u_m = 0.0;
  bool closed = false;
  if (plane) {
    u_m = draw.Uniform(p.min_side_m, p.max_side_m);
  } else if (circumference_m <= p.max_side_m && draw.Chance(p.closed_probability)) {
    u_m = circumference_m;
    closed = true;
  } else {
    u_m = draw.Uniform(p.min_side_m, std::min(p.max_side_m, circumference_m));
  }
  const double v_m = draw.Uniform(p.min_side_m, p.max_side_m);
  if (plane) {
    doc["surface"] = {{"kind", "plane"}, {"u_length_m", u_m}, {"v_length_m", v_m}};
  } else {
    doc["surface"] = {{"kind", "cylinder"}, {"radius_m", radius_m}, {"arc_length_m", u_m},
                      {"axial_length_m", v_m}};
  }
  auto surface = MakeSurface(plane ? "plane" : "cylinder", radius_m, u_m, v_m);

  // Obstacles: ridges and boxes, apart by passages, some flush with a wall.
  std::vector<RectUv> obstacles;
  const int obstacle_count = draw.Integer(0, p.max_obstacles);
  for (int k = 0; k < obstacle_count; ++k) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      double du = 0.0;
      double dv = 0.0;
      if (draw.Chance(0.5)) {  // a ridge
        const double thick = draw.Uniform(0.1, 0.3);
        const double length = draw.Uniform(0.3, std::min(1.5, 0.5 * std::min(u_m, v_m)));
        if (draw.Chance(0.5)) {
          du = thick;
          dv = length;
        } else {
          du = length;
          dv = thick;
        }
      } else {  // a box
        du = draw.Uniform(0.2, std::min(0.8, 0.3 * u_m));
        dv = draw.Uniform(0.2, std::min(0.8, 0.3 * v_m));
      }
      double u0 = draw.Uniform(kPassageM, u_m - kPassageM - du);
      double v0 = draw.Uniform(kPassageM, v_m - kPassageM - dv);
      if (draw.Chance(p.touch_probability)) {
        const int wall = draw.Integer(closed ? 2 : 0, 3);
        if (wall == 0) u0 = 0.0;
        if (wall == 1) u0 = u_m - du;
        if (wall == 2) v0 = 0.0;
        if (wall == 3) v0 = v_m - dv;
      }
      const RectUv rect{u0, u0 + du, v0, v0 + dv};
      if (!(u0 >= 0.0 && v0 >= 0.0 && rect.u_max_m <= u_m && rect.v_max_m <= v_m)) continue;
      if (std::any_of(obstacles.begin(), obstacles.end(),
                      [&](const RectUv& other) { return Overlaps(rect, other, kPassageM); })) {
        continue;
      }
      auto trial = MakeSurface(plane ? "plane" : "cylinder", radius_m, u_m, v_m);
      for (const RectUv& other : obstacles) trial->AddObstacle(other);
      trial->AddObstacle(rect);
      if (!FreeSpaceConnected(*trial)) continue;
      obstacles.push_back(rect);
      surface->AddObstacle(rect);
      break;
    }
  }
  doc["obstacles"] = nlohmann::json::array();
  for (const RectUv& o : obstacles) {
    doc["obstacles"].push_back(
        {{"u_min_m", o.u_min_m}, {"u_max_m", o.u_max_m}, {"v_min_m", o.v_min_m}, {"v_max_m", o.v_max_m}});
  }

  // Sources: uniform, near a wall, near a corner, or (once) a close pair.
  std::vector<Uv> sources;
  const int source_count = draw.Integer(0, p.max_sources);
  bool paired = false;
  const auto acceptable = [&](const Uv& uv_S, double min_separation_m) {
    if (!surface->IsInspectable(uv_S)) return false;
    if (!closed && (uv_S.x() < kWallMarginM || uv_S.x() > u_m - kWallMarginM)) return false;
    if (uv_S.y() < kWallMarginM || uv_S.y() > v_m - kWallMarginM) return false;
    for (const RectUv& o : obstacles) {
      if ((o.NearestPoint(uv_S) - uv_S).norm() < p.source_obstacle_clearance_m) return false;
    }
    return std::all_of(sources.begin(), sources.end(), [&](const Uv& other) {
      return surface->Distance(other, uv_S) >= min_separation_m;
    });
  };
  doc["sources"] = nlohmann::json::array();
  for (int k = 0; k < source_count; ++k) {
    for (int attempt = 0; attempt < 500; ++attempt) {
      Uv uv_S(draw.Uniform(kWallMarginM, u_m - kWallMarginM), draw.Uniform(kWallMarginM, v_m - kWallMarginM));
      double separation_m = p.max_pair_m;
      if (!paired && !sources.empty() && draw.Chance(p.pair_probability)) {
        const double d = draw.Uniform(p.min_pair_m, p.max_pair_m);
        const double a = draw.Uniform(-std::numbers::pi, std::numbers::pi);
        uv_S = surface->Normalize(sources.front() + d * Uv(std::cos(a), std::sin(a)));
        separation_m = p.min_pair_m;
      } else if (draw.Chance(p.corner_probability)) {
        const double du = draw.Uniform(kWallMarginM, 0.4);
        const double dv = draw.Uniform(kWallMarginM, 0.4);
        uv_S = Uv(draw.Chance(0.5) ? du : u_m - du, draw.Chance(0.5) ? dv : v_m - dv);
      } else if (draw.Chance(p.edge_probability)) {
        const double d = draw.Uniform(kWallMarginM, 0.4);
        const int wall = draw.Integer(closed ? 2 : 0, 3);
        if (wall == 0) uv_S.x() = d;
        if (wall == 1) uv_S.x() = u_m - d;
        if (wall == 2) uv_S.y() = d;
        if (wall == 3) uv_S.y() = v_m - d;
      }
      if (!acceptable(uv_S, separation_m)) continue;
      if (separation_m == p.min_pair_m) paired = true;
      sources.push_back(uv_S);
      const double sigma_u = draw.Uniform(p.min_sigma_u_m, p.max_sigma_u_m);
      doc["sources"].push_back({{"uv_m", {uv_S.x(), uv_S.y()}},
                                {"peak_mps2", draw.Uniform(p.min_peak_mps2, p.max_peak_mps2)},
                                {"sigma_u_m", sigma_u},
                                {"sigma_v_m", sigma_u * draw.Uniform(p.min_anisotropy, p.max_anisotropy)}});
      break;
    }
  }
  doc["field"] = {{"model", "gaussian"}, {"background_mps2", 2e-5}, {"obstacle_transmission", 0.3}};
  doc["sensor"] = {{"noise_sigma_mps2", 5e-6}};
  doc["coverage"] = {{"resolution_m", 0.1}, {"covered_threshold", 0.5}, {"sensor_sigma_m", 0.1}};
  doc["robots"] = {{"count", draw.Integer(p.min_robots, p.max_robots)}};
  doc["controller"] = {{"coverage_threshold", 0.8}};
  doc["mission"] = {{"time_limit_s", 14400}};
  return doc;
}

Scenario GenerateScenario(std::uint64_t seed, int index, const GeneratorParams& params) {
  return ParseScenarioText(GenerateScenarioJson(seed, index, params).dump(), ".");
}

}  // namespace swarmtwin::experiments
