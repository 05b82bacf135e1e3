// Cost of CoverageMap::Observe() per sample (the twin stamps 100k+ samples/s), and of building
// the map, for surfaces from the paper's 4 m x 4 m patch up to 100 m x 10 m, cylinder and plane.
// Samples are uniform over the inspectable surface, pre-drawn with a fixed seed.
//   Filling:   a map that is being filled (reset every kResetEvery samples, outside the timing).
//   Saturated: every cell already at its maximum (the steady state late in a mission).
#include "services/coverage/coverage_map.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace swarmtwin {
namespace {

constexpr std::size_t kSamples = 1 << 16;
constexpr std::size_t kResetEvery = 1 << 14;

struct Case {
  const char* name;
  bool cylinder;
  double u_length_m;
  double v_length_m;
};

// Cylinders: radius 4 m as in the paper while the arc fits around it, closed (wrapping) with the
// smallest radius that holds the arc beyond that.
const Case kCases[] = {
    {"plane_4x4", false, 4.0, 4.0},         {"cylinder_4x4_r4", true, 4.0, 4.0},
    {"plane_25x10", false, 25.0, 10.0},     {"cylinder_25x10_closed", true, 25.0, 10.0},
    {"plane_100x10", false, 100.0, 10.0},   {"cylinder_100x10_closed", true, 100.0, 10.0},
};

std::unique_ptr<Surface> MakeSurface(const Case& c) {
  if (!c.cylinder) return std::make_unique<PlaneSurface>(c.u_length_m, c.v_length_m);
  const double radius = std::max(4.0, c.u_length_m / (2.0 * std::numbers::pi));
  const double arc = std::min(c.u_length_m, 2.0 * std::numbers::pi * radius);
  return std::make_unique<CylinderSurface>(radius, arc, c.v_length_m);
}

std::vector<Uv> Samples(const Surface& s) {
  std::mt19937_64 rng(2022);
  std::uniform_real_distribution<double> u(0.0, s.u_length_m());
  std::uniform_real_distribution<double> v(0.0, s.v_length_m());
  std::vector<Uv> result(kSamples);
  for (Uv& uv : result) uv = Uv(u(rng), v(rng));
  return result;
}

void BM_ObserveFilling(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  state.SetLabel(c.name);
  const std::unique_ptr<Surface> surface = MakeSurface(c);
  const CoverageMap empty(*surface, CoverageMapParams{});
  CoverageMap map = empty.Clone();
  const std::vector<Uv> samples = Samples(*surface);
  std::size_t i = 0;
  std::size_t raised = 0;
  for (auto _ : state) {
    if (i % kResetEvery == 0 && i > 0) {
      state.PauseTiming();
      map = empty.Clone();
      state.ResumeTiming();
    }
    raised += map.Observe(samples[i++ % kSamples]);
  }
  benchmark::DoNotOptimize(raised);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["cells"] = static_cast<double>(map.cell_count());
  state.counters["raised/sample"] =
      static_cast<double>(raised) / static_cast<double>(state.iterations());
}

void BM_ObserveSaturated(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  state.SetLabel(c.name);
  const std::unique_ptr<Surface> surface = MakeSurface(c);
  CoverageMap map(*surface, CoverageMapParams{});
  for (std::size_t cell = 0; cell < map.cell_count(); ++cell) map.Raise(cell, 1.0);
  const std::vector<Uv> samples = Samples(*surface);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(map.Observe(samples[i++ % kSamples]));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["cells"] = static_cast<double>(map.cell_count());
}

void BM_Build(benchmark::State& state) {
  const Case& c = kCases[state.range(0)];
  state.SetLabel(c.name);
  const std::unique_ptr<Surface> surface = MakeSurface(c);
  std::size_t cells = 0;
  for (auto _ : state) {
    const CoverageMap map(*surface, CoverageMapParams{});
    cells = map.cell_count();
  }
  state.counters["cells"] = static_cast<double>(cells);
}

BENCHMARK(BM_ObserveFilling)->DenseRange(0, 5);
BENCHMARK(BM_ObserveSaturated)->DenseRange(0, 5);
BENCHMARK(BM_Build)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace swarmtwin
