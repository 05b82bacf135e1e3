// Fuzz harness: the gridded vibration field file reader (services/world,
// GriddedVibrationField::FromFile) on arbitrary file contents. The bytes are written to an
// in-memory file (memfd) and read back through its /proc path, so the reader runs unchanged. An
// accepted grid is probed inside, on and outside its edges: the amplitude must be finite and >= 0.
#include "services/world/vibration_field.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace {
constexpr std::string_view kHarness = "grid_field";

// One memfd per process, rewritten for every input.
int FieldFile() {
  static const int fd = [] {
    const int f = memfd_create("swarmtwin-fuzz-field", 0);
    if (f < 0) swarmtwin::fuzz::Broken(kHarness, "memfd_create failed");
    return f;
  }();
  return fd;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmtwin;
  const int fd = FieldFile();
  if (ftruncate(fd, 0) != 0 || pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) {
    fuzz::Broken(kHarness, "cannot write the memfd");
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    const GriddedVibrationField field = GriddedVibrationField::FromFile(path);
    for (const double u : {-1e9, -1.0, 0.0, 0.37, 1.0, 2.5, 4.0, 1e9}) {
      for (const double v : {-1e9, 0.0, 0.61, 3.0, 1e9}) {
        const double a = field.AmplitudeAt(Uv(u, v));
        fuzz::Demand(kHarness, std::isfinite(a) && a >= 0.0,
                     "an accepted grid gives a negative or non-finite amplitude");
      }
    }
  } catch (const Error& e) {
    fuzz::DemandReason(kHarness, e);
  }
  return 0;
}
