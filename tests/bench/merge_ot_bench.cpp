// Cost of MergeShardOt (the sharded `map export`) against one map's WriteOt, in the same run.
// For each size, a plane patch is built once as one map and once as M region shards (every map
// observes the same seeded samples); each shard's WriteOt is the file the CLI merges. Timed, as
// the median of --reps runs:
//   WriteOt   the unsharded map's WriteOt (the single twin's export)
//   insert    the per-cell insertion MergeShardOt did before it merged the serialized trees: every
//             cell of files 1..M-1 set into file 0's OcTree, then updateInnerOccupancy and write.
//             A copy kept here as the baseline. It reads the files with octomap's readData alone,
//             without the byte validation the old function ran first (the graft pays it), so
//             insert/graft is if anything understated.
//   graft     MergeShardOt as it is
// The graft's output is compared byte for byte with the unsharded map's .ot and with the
// insertion's. A benchmark: it prints a table and never fails on a number.
//   swarmtwin_bench_merge [--reps N] [--max-cells 1e6|1e7]
#include "services/coverage/coverage_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace swarmtwin {
namespace {

struct Size {
  const char* label;
  double side_m;  // a side_m x side_m plane at the default 0.1 m cells
};
constexpr Size kSizes[] = {{"1e6", 100.0}, {"1e7", 316.0}};
constexpr int kStrips[] = {2, 4};
constexpr int kSamples = 100000;

double SecondsOf(const auto& fn) {
  const auto start = std::chrono::steady_clock::now();
  fn();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

void ObserveSamples(const Surface& surface, CoverageMap& map) {
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(0.0, surface.u_length_m());
  std::uniform_real_distribution<double> v(0.0, surface.v_length_m());
  for (int i = 0; i < kSamples; ++i) map.Observe(Uv(u(rng), v(rng)));
}

std::string OtOf(const CoverageMap& map) {
  std::ostringstream out;
  map.WriteOt(out);
  return out.str();
}

std::unique_ptr<octomap::OcTree> ReadTree(const std::string& ot, double resolution_m) {
  auto tree = std::make_unique<octomap::OcTree>(resolution_m);
  std::istringstream in(ot.substr(ot.find("\ndata\n") + 6));
  tree->readData(in);
  return tree;
}

// The per-cell insertion (the baseline).
std::string InsertCells(const std::vector<std::string>& files, double resolution_m) {
  constexpr double kMinStored = 1e-6;
  std::unique_ptr<octomap::OcTree> merged = ReadTree(files.front(), resolution_m);
  merged->setClampingThresMin(kMinStored);
  merged->setClampingThresMax(1.0 - kMinStored);
  for (std::size_t f = 1; f < files.size(); ++f) {
    const auto tree = ReadTree(files[f], resolution_m);
    for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
      const octomap::OcTreeNode* existing = merged->search(it.getKey());
      const float value = existing ? std::max(existing->getLogOdds(), it->getLogOdds()) : it->getLogOdds();
      merged->setNodeValue(it.getKey(), value, /*lazy_eval=*/true);
    }
  }
  merged->updateInnerOccupancy();
  std::ostringstream out;
  merged->write(out);
  return out.str();
}

int Run(int reps, double max_cells) {
  std::printf("%-6s %6s %10s %10s %9s %9s %10s %10s %9s %12s\n", "size", "strips", "cells", "WriteOt s",
              "insert s", "graft s", "insert/W", "graft/W", "ins/graft", "graft=single");
  for (const Size& size : kSizes) {
    const CoverageMapParams params{};
    const double side_cells = size.side_m / params.resolution_m;
    if (side_cells * side_cells > max_cells * 1.01) break;
    const PlaneSurface plane(size.side_m, size.side_m);
    std::string single_ot;
    std::size_t cells = 0;
    std::vector<double> write_s;
    {
      CoverageMap single(plane, params);
      cells = single.cell_count();
      ObserveSamples(plane, single);
      for (int r = 0; r < reps; ++r) write_s.push_back(SecondsOf([&] { single_ot = OtOf(single); }));
    }
    for (const int strips : kStrips) {
      std::vector<std::string> files;
      for (int k = 0; k < strips; ++k) {
        CoverageMapParams shard_params = params;
        shard_params.shard = ShardId{k, strips};
        CoverageMap shard(plane, shard_params);
        ObserveSamples(plane, shard);
        files.push_back(OtOf(shard));
      }
      std::string inserted;
      std::string grafted;
      std::vector<double> insert_s;
      std::vector<double> graft_s;
      for (int r = 0; r < reps; ++r) {
        insert_s.push_back(SecondsOf([&] { inserted = InsertCells(files, params.resolution_m); }));
        graft_s.push_back(SecondsOf([&] { grafted = MergeShardOt(files); }));
      }
      const double w = Median(write_s);
      const double ins = Median(insert_s);
      const double g = Median(graft_s);
      std::printf("%-6s %6d %10zu %10.3f %9.3f %9.3f %10.2f %10.2f %9.1f %12s\n", size.label, strips, cells, w,
                  ins, g, ins / w, g / w, ins / g,
                  grafted == single_ot ? (inserted == grafted ? "yes" : "yes (ins no)") : "NO");
      std::fflush(stdout);
    }
  }
  std::printf("(median of %d; W = the unsharded map's WriteOt; graft=single: MergeShardOt's bytes equal that\n"
              " map's .ot, and \"ins no\" if the insertion's bytes differ from them)\n",
              reps);
  return 0;
}

}  // namespace
}  // namespace swarmtwin

int main(int argc, char** argv) {
  int reps = 3;
  double max_cells = 1e7;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (i + 1 < argc && flag == "--reps") {
      reps = std::max(1, std::atoi(argv[i + 1]));
    } else if (i + 1 < argc && flag == "--max-cells") {
      max_cells = std::atof(argv[i + 1]);
    } else {
      std::fprintf(stderr, "usage: %s [--reps N] [--max-cells 1e6|1e7]\n", argv[0]);
      return 2;
    }
  }
  return swarmtwin::Run(reps, max_cells);
}
