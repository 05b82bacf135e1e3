#pragma once
// Small helpers shared by the DDS benchmark programs: percentiles of measured values and the
// memory and CPU time of a process from /proc. Benchmarks only; nothing here is used by a service.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace swarmtwin::bench {

/// The q-quantile (nearest rank, ceil(q n)) of values; 0 for no values. Nearest rank reports a
/// value that was measured, which is what a latency table should show.
inline double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

struct ProcessMemory {
  double vm_rss_mib{0.0};  ///< resident now
  double vm_hwm_mib{0.0};  ///< peak resident ("high water mark")
};

/// VmRSS and VmHWM of a process from /proc/<pid>/status; nullopt if it is gone.
inline std::optional<ProcessMemory> ReadProcessMemory(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  if (!in) return std::nullopt;
  ProcessMemory memory;
  for (std::string line; std::getline(in, line);) {
    const auto kib = [&] { return std::stod(line.substr(line.find(':') + 1)) / 1024.0; };
    if (line.rfind("VmRSS:", 0) == 0) memory.vm_rss_mib = kib();
    if (line.rfind("VmHWM:", 0) == 0) memory.vm_hwm_mib = kib();
  }
  return memory;
}

/// CPU time (user + system, all threads) a process used so far, from /proc/<pid>/stat; nullopt
/// if it is gone.
inline std::optional<double> ReadProcessCpuSeconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return std::nullopt;
  // Fields after the command (which may hold spaces) start after its closing parenthesis; utime
  // and stime are fields 14 and 15 of the line, i.e. the 12th and 13th after it.
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));
  std::string field;
  for (int i = 0; i < 11; ++i) rest >> field;
  double utime = 0.0;
  double stime = 0.0;
  if (!(rest >> utime >> stime)) return std::nullopt;
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace swarmtwin::bench
