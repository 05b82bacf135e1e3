// Fuzz harness: the sharded map export's merge (services/coverage, MergeShardOt) on arbitrary .ot
// files, as the CLI and the gateway get them from the shards of a twin. An input is a list of
// files, each starting with a line "@@ shard"; an input without "@@ shard" at its start is one
// file. Checked: a refusal names the file (by an index the input has); an accepted merge holds
// exactly the union of the files' cells, each with the largest log-odds any file gives it, every
// file is accepted alone, and the merged file merges to itself (its inner nodes are already the
// largest of their children, and it is a valid .ot file of cells at full depth).
#include "services/coverage/coverage_map.hpp"
#include "services/common/error.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace {
constexpr std::string_view kHarness = "merge_ot";
constexpr std::string_view kSeparator = "@@ shard\n";
constexpr std::size_t kNodeBytes = sizeof(float) + 1;  // a node's log-odds, then its child mask

std::vector<std::string> SplitFiles(std::string_view input) {
  std::vector<std::string> files;
  if (input.empty()) return files;
  if (input.starts_with(kSeparator)) input.remove_prefix(kSeparator.size());
  for (;;) {
    const std::size_t next = input.find(kSeparator);
    files.emplace_back(input.substr(0, next));
    if (next == std::string_view::npos) return files;
    input.remove_prefix(next + kSeparator.size());
  }
}

// The leaves (cells) of a file MergeShardOt wrote, by their path of child indices from the root,
// read by a pre-order walk of the node data written here apart from the merger's own.
using Leaves = std::map<std::string, float>;

void Walk(std::string_view data, std::size_t& at, std::string& path, Leaves& leaves) {
  swarmtwin::fuzz::Demand(kHarness, data.size() - at >= kNodeBytes, "a merged file ends inside a node");
  float value;
  std::memcpy(&value, data.data() + at, sizeof(float));
  const auto mask = static_cast<unsigned char>(data[at + sizeof(float)]);
  at += kNodeBytes;
  if (mask == 0) {
    swarmtwin::fuzz::Demand(kHarness, path.size() == 16, "a merged cell is not at the tree's full depth (16)");
    leaves.emplace(path, value);
    return;
  }
  for (char i = 0; i < 8; ++i) {
    if ((mask >> i & 1u) == 0) continue;
    path.push_back(static_cast<char>('0' + i));
    Walk(data, at, path, leaves);
    path.pop_back();
  }
}

Leaves LeavesOf(const std::string& merged) {
  // MergeShardOt writes the header of octomap's AbstractOcTree::write: its last line is "data".
  const std::size_t data_line = merged.find("\ndata\n");
  swarmtwin::fuzz::Demand(kHarness, data_line != std::string::npos, "a merged file without a \"data\" line");
  const std::string_view data = std::string_view(merged).substr(data_line + 6);
  Leaves leaves;
  std::size_t at = 0;
  std::string path;
  if (!data.empty()) Walk(data, at, path, leaves);
  swarmtwin::fuzz::Demand(kHarness, at == data.size(), "bytes follow a merged file's tree");
  return leaves;
}

void DemandNamesAFile(const swarmtwin::Error& e, std::size_t files) {
  swarmtwin::fuzz::DemandReason(kHarness, e);
  const std::string message = e.what();
  constexpr std::string_view kPrefix = "MergeShardOt: file ";
  bool named = false;
  if (message.starts_with(kPrefix)) {
    std::size_t end = kPrefix.size();
    std::size_t index = 0;
    while (end < message.size() && message[end] >= '0' && message[end] <= '9' && end < kPrefix.size() + 6) {
      index = index * 10 + static_cast<std::size_t>(message[end] - '0');
      ++end;
    }
    named = end > kPrefix.size() && message.compare(end, 2, ": ") == 0 && index < files;
  }
  swarmtwin::fuzz::Demand(kHarness, named, "a refusal that names no file of the input: " + message);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmtwin;
  const std::vector<std::string> files = SplitFiles(std::string_view(reinterpret_cast<const char*>(data), size));
  if (files.empty()) {
    try {
      MergeShardOt(files);
    } catch (const Error& e) {
      fuzz::DemandReason(kHarness, e);
      return 0;
    }
    fuzz::Broken(kHarness, "an empty list of files was merged");
  }
  std::string merged;
  try {
    merged = MergeShardOt(files);
  } catch (const Error& e) {
    DemandNamesAFile(e, files.size());
    return 0;
  }

  Leaves expected;
  bool finite = true;
  for (const std::string& file : files) {
    std::string alone;
    try {
      alone = MergeShardOt({file});
    } catch (const Error& e) {
      fuzz::Broken(kHarness, std::string("a file of an accepted merge is refused alone: ") + e.what());
    }
    for (const auto& [path, value] : LeavesOf(alone)) {
      finite = finite && std::isfinite(value);
      const auto [it, added] = expected.emplace(path, value);
      if (!added) it->second = std::max(it->second, value);
    }
  }
  const Leaves leaves = LeavesOf(merged);
  fuzz::Demand(kHarness, leaves.size() == expected.size(), "the merge's cells are not the union of the files' cells");
  for (const auto& [path, value] : leaves) {
    const auto it = expected.find(path);
    fuzz::Demand(kHarness, it != expected.end(), "the merge holds a cell no file has");
    // The largest of NaNs and numbers has no meaning; finite files must give exactly the largest.
    if (finite) fuzz::Demand(kHarness, value == it->second, "a merged cell is not the largest of the files' values");
  }
  try {
    fuzz::Demand(kHarness, MergeShardOt({merged}) == merged, "the merged file does not merge to itself");
  } catch (const Error& e) {
    fuzz::Broken(kHarness, std::string("the merged file is refused: ") + e.what());
  }
  return 0;
}
