#include "services/coverage/coverage_map_impl.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

namespace swarmtwin {
using namespace coverage_internal;

namespace {

struct OtHeader {
  std::string id;          // the tree type, "OcTree" for a coverage map
  double resolution_m{0.0};
  std::size_t size{0};     // nodes
  std::size_t data_pos{0};  // where the node data starts
};

// Checks the structure of an .ot stream (header, then exactly `size` nodes of a float and a
// child-mask byte, no deeper than the tree depth) before octomap's reader sees it: that reader
// recurses on whatever bytes it gets and has no bounds checks for truncated or corrupt data.
OtHeader ValidateOtBytes(const std::string& bytes, const std::string& where) {
  static const std::string kFirstLine = "# Octomap OcTree file";
  if (bytes.compare(0, kFirstLine.size(), kFirstLine) != 0) {
    ThrowInvalidArgument(where + "the stream does not start with \"" + kFirstLine + "\" (not an .ot file)");
  }
  std::size_t pos = 0;
  OtHeader header;
  std::size_t& declared_size = header.size;
  bool have_size = false;
  bool have_res = false;
  bool have_data = false;
  while (pos < bytes.size()) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) break;
    const std::string line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream tokens(line);
    std::string token;
    tokens >> token;
    if (token == "data") {
      have_data = true;
      break;
    }
    if (token == "size") have_size = static_cast<bool>(tokens >> declared_size);
    if (token == "res") have_res = tokens >> header.resolution_m && header.resolution_m > 0.0;
    if (token == "id") tokens >> header.id;
  }
  if (!have_data || !have_size || !have_res || header.id.empty()) {
    ThrowInvalidArgument(where + "the .ot header lacks an \"id\", \"size\", \"res\" (> 0) or \"data\" line");
  }
  header.data_pos = pos;
  if (declared_size == 0) {  // an empty tree (a map without cells): no node data at all
    if (pos != bytes.size()) ThrowInvalidArgument(where + "an empty .ot tree is followed by data");
    return header;
  }
  constexpr std::size_t kNodeBytes = sizeof(float) + 1;
  constexpr int kMaxDepth = 16;
  // Iterative walk: remaining children to visit at each open depth.
  std::vector<int> pending;
  std::size_t nodes = 0;
  bool root = true;
  while (root || !pending.empty()) {
    if (!root) {
      if (pending.back() == 0) {
        pending.pop_back();
        continue;
      }
      --pending.back();
    }
    root = false;
    if (bytes.size() - pos < kNodeBytes) {
      ThrowInvalidArgument(where + "the .ot data ends after " + std::to_string(nodes) +
                   " nodes (truncated)");
    }
    const unsigned char mask = static_cast<unsigned char>(bytes[pos + sizeof(float)]);
    pos += kNodeBytes;
    ++nodes;
    const int children = std::popcount(mask);
    if (children > 0) {
      if (static_cast<int>(pending.size()) >= kMaxDepth) {
        ThrowInvalidArgument(where + "the .ot data nests deeper than " + std::to_string(kMaxDepth) +
                     " levels (corrupt)");
      }
      pending.push_back(children);
    }
  }
  if (nodes != declared_size) {
    ThrowInvalidArgument(where + "the .ot header declares " + std::to_string(declared_size) +
                 " nodes, the data holds " + std::to_string(nodes));
  }
  if (pos != bytes.size()) {
    ThrowInvalidArgument(where + std::to_string(bytes.size() - pos) +
                 " bytes follow the .ot data (corrupt or concatenated)");
  }
  return header;
}

// The OcTree of validated .ot bytes. The node data is read straight into an OcTree: octomap's
// AbstractOcTree::read would parse the header again and print "Reading octree type ..." on
// stderr for every read.
std::unique_ptr<octomap::OcTree> ReadOcTree(const std::string& bytes, const std::string& where) {
  const OtHeader header = ValidateOtBytes(bytes, where);
  if (header.id != "OcTree") {
    ThrowInvalidArgument(where + "the stream holds an octomap " + header.id + "; expected an OcTree");
  }
  auto tree = std::make_unique<octomap::OcTree>(header.resolution_m);
  if (header.size > 0) {
    std::istringstream stream(bytes.substr(header.data_pos));
    tree->readData(stream);
    if (!stream) ThrowInvalidArgument(where + "octomap could not read the node data");
  }
  return tree;
}

// The .ot header prints the resolution with 6 significant digits.
bool SameResolution(double a_m, double b_m) { return std::abs(a_m - b_m) <= 1e-5 * b_m; }

}  // namespace

void CoverageMap::WriteOt(std::ostream& out) const {
  // Inner nodes are kept lazily (Raise writes only leaves); bring them up to date for viewers.
  impl_->tree.updateInnerOccupancy();
  if (!impl_->tree.write(out) || !out) {
    throw Error(ErrorCode::kMiddleware, "CoverageMap::WriteOt: octomap::OcTree::write failed "
                                        "(the output stream is in a failed state)");
  }
}

void CoverageMap::WriteOtFile(const std::string& path) const {
  // Written beside and renamed over: whoever waits for the file never reads half of it.
  const std::string tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw Error(ErrorCode::kMiddleware,
                "CoverageMap::WriteOtFile(" + path + "): cannot open " + tmp + " for writing");
  }
  WriteOt(out);
  out.close();
  std::error_code renamed;
  if (out) std::filesystem::rename(tmp, path, renamed);
  if (!out || renamed) {
    std::filesystem::remove(tmp, renamed);
    throw Error(ErrorCode::kMiddleware,
                "CoverageMap::WriteOtFile(" + path + "): writing the file failed");
  }
}

void CoverageMap::RaiseFromOt(std::istream& in) {
  const std::string where = "CoverageMap::RaiseFromOt: ";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto tree = ReadOcTree(bytes, where);
  if (!SameResolution(tree->getResolution(), params_.resolution_m)) {
    ThrowInvalidArgument(where + "the stream's resolution " + FormatNumber(tree->getResolution()) +
                 " m differs from this map's " + FormatNumber(params_.resolution_m) + " m");
  }
  // Every leaf must be one of this map's cells, at full depth, and every cell must be there.
  std::vector<double> values(impl_->cells.size(), -1.0);
  std::size_t leaves = 0;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    ++leaves;
    const auto found = impl_->index_of_key.find(Pack(it.getKey()));
    if (it.getDepth() != tree->getTreeDepth() || found == impl_->index_of_key.end()) {
      const octomap::point3d c = it.getCoordinate();
      ThrowInvalidArgument(where + "the stream has a voxel at (" + FormatNumber(c.x()) + ", " + FormatNumber(c.y()) + ", " +
                   FormatNumber(c.z()) + ") of size " + FormatNumber(it.getSize()) +
                   " m that is not a cell of this map; expected a file written by WriteOt for "
                   "the same surface and params");
    }
    const double p = it->getOccupancy();
    if (!std::isfinite(p)) {
      ThrowInvalidArgument(where + "the voxel of cell " + std::to_string(found->second) +
                   " has a non-finite occupancy");
    }
    values[found->second] = DecodeProbability(p);
  }
  if (leaves != impl_->cells.size()) {
    ThrowInvalidArgument(where + "the stream has " + std::to_string(leaves) + " voxels, this map " +
                 std::to_string(impl_->cells.size()) +
                 " cells; expected a file written by WriteOt for the same surface and params");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    impl_->Raise(i, values[i], params_.covered_threshold, totals_);
  }
  impl_->RefreshAllBucketMax();
}

std::string MergeShardOt(const std::vector<std::string>& shard_ot) {
  const std::string where = "MergeShardOt: ";
  if (shard_ot.empty()) ThrowInvalidArgument(where + "no .ot file given; expected one per shard");
  const auto check_cells = [](const octomap::OcTree& tree, const std::string& file) {
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      if (it.getDepth() != tree.getTreeDepth()) {
        ThrowInvalidArgument(file + "a voxel of size " + FormatNumber(it.getSize()) +
                             " m is not a cell; expected a file written by CoverageMap::WriteOt");
      }
    }
  };
  // The first file's tree is the base (its cells need no second insertion); the others' cells
  // are inserted into it, the larger certainty winning where files share a cell.
  std::unique_ptr<octomap::OcTree> merged = ReadOcTree(shard_ot.front(), where + "file 0: ");
  check_cells(*merged, where + "file 0: ");
  merged->setClampingThresMin(kMinStored);
  merged->setClampingThresMax(1.0 - kMinStored);
  for (std::size_t f = 1; f < shard_ot.size(); ++f) {
    const std::string file = where + "file " + std::to_string(f) + ": ";
    const auto tree = ReadOcTree(shard_ot[f], file);
    if (!SameResolution(tree->getResolution(), merged->getResolution())) {
      ThrowInvalidArgument(file + "its resolution " + FormatNumber(tree->getResolution()) + " m differs from file 0's " +
                           FormatNumber(merged->getResolution()) + " m");
    }
    check_cells(*tree, file);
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

}  // namespace swarmtwin
