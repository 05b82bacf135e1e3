// Fuzz harness: OctoMap .ot import (services/coverage, CoverageMap::RaiseFromOt) on arbitrary
// bytes, into a replica of a map that already holds observations. The contract checked: a stream
// is either refused with a reason and the map is unchanged, or accepted and the map only rose
// (a max-register: no cell lower than before, certainties in [0, 1], the counters consistent).
#include "services/coverage/coverage_map.hpp"
#include "tests/fuzz/fixtures.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

namespace {
constexpr std::string_view kHarness = "ot_import";

const swarmtwin::CoverageMap& Base() {
  static const swarmtwin::CoverageMap map = [] {
    swarmtwin::CoverageMap m(swarmtwin::fuzz::Surface(), swarmtwin::CoverageMapParams{});
    m.Observe(swarmtwin::Uv(0.2, 0.3));
    m.Observe(swarmtwin::Uv(0.8, 0.1));
    return m;
  }();
  return map;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmtwin;
  const CoverageMap& base = Base();
  CoverageMap map = base.Clone();
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  bool accepted = false;
  try {
    map.RaiseFromOt(in);
    accepted = true;
  } catch (const Error& e) {
    fuzz::DemandReason(kHarness, e);
  }
  std::size_t covered = 0;
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    const double c = map.certainty(i);
    fuzz::Demand(kHarness, c >= 0.0 && c <= 1.0, "a certainty outside [0, 1]");
    if (accepted) {
      fuzz::Demand(kHarness, c >= base.certainty(i), "an accepted import lowered a cell");
    } else {
      fuzz::Demand(kHarness, c == base.certainty(i), "a refused import changed a cell");
    }
    if (c >= map.params().covered_threshold) ++covered;
  }
  fuzz::Demand(kHarness, covered == map.covered_cells(), "covered_cells() disagrees with the cells");
  return 0;
}
