// Fuzz harness: the checkpoint reader (twin/model/checkpoint, DecodeCheckpoint) and the all-or-
// nothing restore (TwinModel::Restore) on arbitrary bytes.
// Input: one mode byte, then the file. Mode bit 0 set: the harness first rewrites the file's last 4
// bytes with the right CRC-32 of the rest, so that the fuzzer reaches the payload decoder and the
// restore checks instead of stopping at the checksum. A refused file must carry a reason and leave
// the model exactly as it was; an accepted one must give a consistent model.
#include "tests/fuzz/fixtures.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "twin/model/checkpoint.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace {
constexpr std::string_view kHarness = "checkpoint";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmtwin;
  if (size < 1) return 0;
  const bool fix_crc = (data[0] & 1) != 0;
  std::vector<std::uint8_t> file(data + 1, data + size);
  if (fix_crc && file.size() >= 4) {
    const std::uint32_t crc = Crc32(std::span<const std::uint8_t>(file.data(), file.size() - 4));
    for (int i = 0; i < 4; ++i) file[file.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  }

  TwinModelSnapshot snapshot;
  try {
    snapshot = DecodeCheckpoint(file, "fuzz-input.ckpt");
  } catch (const Error& e) {
    fuzz::DemandReason(kHarness, e);
    return 0;
  }
  // Built only for a decoded file: an OcTree costs more than decoding most inputs.
  TwinModel model(fuzz::Surface(), fuzz::ModelParams());
  const std::uint64_t version_before = model.version();
  try {
    model.Restore(snapshot);
  } catch (const Error& e) {
    fuzz::DemandReason(kHarness, e);
    fuzz::Demand(kHarness, model.version() == version_before, "a refused restore changed the model");
    fuzz::Demand(kHarness, model.map().covered_cells() == 0 && model.robots().empty() && model.sources().empty(),
                 "a refused restore left state behind");
    return 0;
  }
  const MissionStatus status = model.status();
  fuzz::Demand(kHarness, status.coverage_fraction >= 0.0 && status.coverage_fraction <= 1.0,
               "a restored coverage fraction outside [0, 1]");
  fuzz::Demand(kHarness, status.covered_cells <= status.total_cells, "more covered cells than cells");
  fuzz::Demand(kHarness, std::isfinite(status.elapsed_s) && status.elapsed_s >= 0.0,
               "a restored mission time that is negative or not finite");
  // What a restored model holds must encode again and decode to the same cells.
  const TwinModelSnapshot again = DecodeCheckpoint(EncodeCheckpoint(model.Snapshot()), "re-encoded");
  fuzz::Demand(kHarness, again.certainties == model.Snapshot().certainties, "a restored map does not round-trip");
  // And the restored model keeps working: one more sample must be judged, not crash.
  SampleRecord sample;
  sample.robot_id = RobotId(1);
  sample.mission_id = fuzz::kMission;
  sample.seq = 1u << 20;
  sample.mission_time_s = status.elapsed_s;
  sample.uv_S = Uv(0.5, 0.3);
  sample.p_W = fuzz::Surface().PointAt(sample.uv_S);
  sample.amplitude_mps2 = 1e-4;
  const IngestResult result = model.IngestSample(sample, fuzz::Now());
  if (result.rejection) fuzz::DemandReason(kHarness, "sample rejection", result.rejection->message);
  return 0;
}
