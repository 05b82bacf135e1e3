#include "services/coverage/coverage_map_impl.hpp"

#include "services/common/atomic_file.hpp"
#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin {
using namespace coverage_internal;

namespace {

// OcTree's fixed depth: cells (the leaves WriteOt writes) are nodes at this depth.
constexpr int kTreeDepth = 16;

// A serialized node: its float log-odds, then a byte whose bit i says child i exists.
constexpr std::size_t kNodeBytes = sizeof(float) + 1;

struct OtHeader {
  std::string id;          // the tree type, "OcTree" for a coverage map
  double resolution_m{0.0};
  std::size_t size{0};     // nodes
  std::size_t data_pos{0};  // where the node data starts
  std::optional<int> shallow_leaf_depth;  // of the first leaf above kTreeDepth, in file order
};

// Checks the structure of an .ot stream (header, then exactly `size` nodes of a float and a
// child-mask byte, in pre-order: a node, then its children's subtrees in child order 0..7; no
// deeper than the tree depth) before octomap's reader sees it: that reader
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
    const int depth = static_cast<int>(pending.size());
    if (children > 0) {
      if (depth >= kTreeDepth) {
        ThrowInvalidArgument(where + "the .ot data nests deeper than " + std::to_string(kTreeDepth) +
                     " levels (corrupt)");
      }
      pending.push_back(children);
    } else if (depth < kTreeDepth && !header.shallow_leaf_depth) {
      header.shallow_leaf_depth = depth;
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

// ValidateOtBytes for a stream that must hold an OcTree (the tree type of a coverage map).
OtHeader ValidateOcTreeBytes(const std::string& bytes, const std::string& where) {
  OtHeader header = ValidateOtBytes(bytes, where);
  if (header.id != "OcTree") {
    ThrowInvalidArgument(where + "the stream holds an octomap " + header.id + "; expected an OcTree");
  }
  return header;
}

// The OcTree of validated .ot bytes. The node data is read straight into an OcTree: octomap's
// AbstractOcTree::read would parse the header again and print "Reading octree type ..." on
// stderr for every read.
std::unique_ptr<octomap::OcTree> ReadOcTree(const std::string& bytes, const std::string& where) {
  const OtHeader header = ValidateOcTreeBytes(bytes, where);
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

// Merges OcTree node data in its serialized form (ValidateOtBytes' pre-order layout) without
// building a tree: a subtree that one file alone holds is copied whole, a node several files hold
// is merged child by child, and a cell several hold takes their largest log-odds. Every inner node
// gets the largest log-odds of its children, as OccupancyOcTreeBase::updateInnerOccupancy sets
// it. The cost is one read and one write of each file's node bytes: no node is allocated and no
// cell is looked up by key. The inputs must have passed ValidateOcTreeBytes with every leaf at
// full depth, so that at any node the files either all have children or are all at a cell.
class SerializedTreeMerger {
 public:
  // Room for `max_nodes` nodes: the sum of the inputs' node counts bounds the merge's.
  explicit SerializedTreeMerger(std::size_t max_nodes)
      : out_(std::make_unique_for_overwrite<char[]>(max_nodes * kNodeBytes)),
        capacity_(max_nodes * kNodeBytes) {}

  // Appends the merge of the subtrees that start at *at[k] (the same node in every file) and
  // moves each *at[k] past its subtree. Returns the merged node's log-odds.
  float Merge(const std::vector<const char**>& at) {
    if (at.size() == 1) return Graft(*at.front());
    std::vector<unsigned char> masks(at.size());
    float leaf = 0.0f;
    unsigned char any = 0;
    for (std::size_t k = 0; k < at.size(); ++k) {
      const float value = ReadValue(*at[k]);
      masks[k] = ReadMask(*at[k]);
      *at[k] += kNodeBytes;
      leaf = k == 0 ? value : std::max(leaf, value);
      any |= masks[k];
    }
    const std::size_t node = Put(leaf, any);
    if (any == 0) return leaf;
    // Leaves above full depth were refused: at an inner node of one file, every file has children.
    for (const unsigned char mask : masks) SWARMTWIN_DEMAND(mask != 0);
    float max = -std::numeric_limits<float>::max();
    std::vector<const char**> child_at;
    for (unsigned i = 0; i < 8; ++i) {
      if ((any >> i & 1u) == 0) continue;
      child_at.clear();
      for (std::size_t k = 0; k < at.size(); ++k) {
        if (masks[k] >> i & 1u) child_at.push_back(at[k]);
      }
      max = std::max(max, Merge(child_at));
    }
    SetValue(node, max);
    return max;
  }

  std::size_t nodes() const { return used_ / kNodeBytes; }
  std::string_view data() const { return {out_.get(), used_}; }

 private:
  // Copies the subtree at `at` and moves `at` past it; returns its root's log-odds.
  float Graft(const char*& at) {
    const float value = ReadValue(at);
    const unsigned char mask = ReadMask(at);
    at += kNodeBytes;
    const std::size_t node = Put(value, mask);
    if (mask == 0) return value;
    float max = -std::numeric_limits<float>::max();
    for (unsigned i = 0; i < 8; ++i) {
      if (mask >> i & 1u) max = std::max(max, Graft(at));
    }
    SetValue(node, max);
    return max;
  }

  static float ReadValue(const char* at) {
    float value;
    std::memcpy(&value, at, sizeof(float));
    return value;
  }
  static unsigned char ReadMask(const char* at) { return static_cast<unsigned char>(at[sizeof(float)]); }

  std::size_t Put(float value, unsigned char mask) {
    SWARMTWIN_DEMAND(used_ + kNodeBytes <= capacity_);
    const std::size_t at = used_;
    std::memcpy(out_.get() + at, &value, sizeof(float));
    out_[at + sizeof(float)] = static_cast<char>(mask);
    used_ += kNodeBytes;
    return at;
  }
  void SetValue(std::size_t node, float value) { std::memcpy(out_.get() + node, &value, sizeof(float)); }

  std::unique_ptr<char[]> out_;
  std::size_t capacity_;
  std::size_t used_{0};
};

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
  std::ostringstream out(std::ios::binary);
  WriteOt(out);
  try {
    WriteFileAtomically(path, out.view());
  } catch (const Error& e) {
    throw Error(ErrorCode::kMiddleware, std::string("CoverageMap::WriteOtFile: ") + e.what());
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
  std::vector<OtHeader> headers;
  std::size_t max_nodes = 0;
  for (std::size_t f = 0; f < shard_ot.size(); ++f) {
    const std::string file = where + "file " + std::to_string(f) + ": ";
    const OtHeader& header = headers.emplace_back(ValidateOcTreeBytes(shard_ot[f], file));
    const double resolution_m = headers.front().resolution_m;
    if (!SameResolution(header.resolution_m, resolution_m)) {
      ThrowInvalidArgument(file + "its resolution " + FormatNumber(header.resolution_m) +
                           " m differs from file 0's " + FormatNumber(resolution_m) + " m");
    }
    if (header.shallow_leaf_depth) {
      const double size_m = header.resolution_m * std::ldexp(1.0, kTreeDepth - *header.shallow_leaf_depth);
      ThrowInvalidArgument(file + "a voxel of size " + FormatNumber(size_m) + " m is not a cell (cells are " +
                           FormatNumber(header.resolution_m) +
                           " m voxels at full depth); expected a file written by CoverageMap::WriteOt");
    }
    max_nodes += header.size;
  }
  SerializedTreeMerger merger(max_nodes);
  std::vector<const char*> cursors;
  for (std::size_t f = 0; f < shard_ot.size(); ++f) {
    if (headers[f].size > 0) cursors.push_back(shard_ot[f].data() + headers[f].data_pos);
  }
  std::vector<const char**> roots;
  for (const char*& cursor : cursors) roots.push_back(&cursor);
  if (!roots.empty()) merger.Merge(roots);
  // The header as octomap's AbstractOcTree::write prints it (the resolution with the stream's
  // default 6 significant digits).
  std::ostringstream out;
  out << "# Octomap OcTree file\n"
      << "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id OcTree\nsize " << merger.nodes() << "\nres " << headers.front().resolution_m << "\ndata\n";
  std::string merged = std::move(out).str();
  merged.append(merger.data());
  return merged;
}

}  // namespace swarmtwin
