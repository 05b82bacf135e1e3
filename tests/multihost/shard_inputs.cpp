// swarmtwin-shard-inputs: the measured inputs for choosing how to shard the twin (SCALE.md §6).
// For flat patches of growing area (10 cm cells, the default coverage parameters), one process:
//   build     wall time to build the CoverageMap (every cell of the patch), and its resident memory
//             (VmRSS before and after, per cell)
//   observe   CoverageMap::Observe per sample while the map fills (uniform seeded samples)
//   merge     MergeFrom (element-wise max) of a full replica into a map, per cell
// and, for a 1 km x 1 km patch cut into M strips along u, the share of samples whose sensor
// footprint (cutoff 3 sigma = 0.3 m) reaches over a strip boundary: each such sample is applied by
// two shards, so region sharding multiplies ingest by (1 + that share).
// Prints tables. Seeded (seed 2022); nothing is asserted.
#include "services/coverage/coverage_map.hpp"
#include "services/geometry/surface.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

long RssKib() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kib = 0;
      in >> kib;
      return kib;
    }
    in.ignore(4096, '\n');
  }
  return -1;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sides_m{30.0, 100.0, 200.0};
  if (argc > 1) {
    sides_m.clear();
    for (int i = 1; i < argc; ++i) sides_m.push_back(std::stod(argv[i]));
  }
  const swarmtwin::CoverageMapParams params{};
  std::printf("== CoverageMap cost by patch size (plane, %.2f m cells, sensor sigma %.2f m)\n", params.resolution_m,
              params.sensor.sigma_m);
  std::printf("%10s %12s %9s %11s %12s %14s %13s\n", "patch m", "cells", "build s", "RSS MiB", "bytes/cell",
              "observe ns/S", "merge ns/cell");
  for (const double side : sides_m) {
    const swarmtwin::PlaneSurface surface(side, side);
    const long rss0 = RssKib();
    auto start = std::chrono::steady_clock::now();
    swarmtwin::CoverageMap map(surface, params);
    const double build_s = Seconds(start);
    const long rss1 = RssKib();
    const std::size_t cells = map.cell_count();

    std::mt19937_64 rng(2022);
    std::uniform_real_distribution<double> u(0.0, side);
    const std::size_t samples = 1'000'000;
    std::vector<swarmtwin::Uv> uv(samples);
    for (auto& p : uv) p = swarmtwin::Uv(u(rng), u(rng));
    start = std::chrono::steady_clock::now();
    for (const auto& p : uv) map.Observe(p);
    const double observe_ns = Seconds(start) / static_cast<double>(samples) * 1e9;

    swarmtwin::CoverageMap other = map.Clone();
    for (std::size_t i = 0; i < 200'000; ++i) other.Observe(swarmtwin::Uv(u(rng), u(rng)));
    start = std::chrono::steady_clock::now();
    map.MergeFrom(other);
    const double merge_ns = Seconds(start) / static_cast<double>(cells) * 1e9;
    std::printf("%10s %12zu %9.2f %11.1f %12.1f %14.1f %13.1f\n",
                (std::to_string(static_cast<int>(side)) + "x" + std::to_string(static_cast<int>(side))).c_str(), cells,
                build_s, static_cast<double>(rss1 - rss0) / 1024.0,
                static_cast<double>(rss1 - rss0) * 1024.0 / static_cast<double>(cells), observe_ns, merge_ns);
  }

  std::printf("\n== region sharding of a 1000 m x 1000 m patch in M strips along u: samples applied twice\n");
  std::printf("%4s %10s %22s\n", "M", "strip m", "samples near a boundary");
  const double cutoff_m = params.sensor.cutoff_m();
  for (const int m : {2, 4, 8, 16, 64}) {
    const double width = 1000.0 / m;
    std::mt19937_64 rng(2022);
    std::uniform_real_distribution<double> u(0.0, 1000.0);
    const int n = 10'000'000;
    int near = 0;
    for (int i = 0; i < n; ++i) {
      const double x = u(rng);
      const double in_strip = x - width * static_cast<int>(x / width);
      const bool left = in_strip < cutoff_m && x > width * 0.5;
      const bool right = width - in_strip < cutoff_m && x < 1000.0 - width * 0.5;
      near += (left || right) ? 1 : 0;
    }
    std::printf("%4d %10.1f %21.4f%%\n", m, width, 100.0 * near / n);
  }
  return 0;
}
