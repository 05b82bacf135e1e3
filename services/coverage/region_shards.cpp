#include "services/coverage/region_shards.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

namespace swarmtwin {

namespace {
constexpr int kMaxShards = 256;

bool ParseInt(std::string_view s, int& out) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}
}  // namespace

void ValidateShard(const ShardId& shard, const std::string& where) {
  if (shard.count < 1 || shard.count > kMaxShards || shard.index < 0 || shard.index >= shard.count) {
    ThrowInvalidArgument(where + " = " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                         " is not valid; expected K/M with integers 0 <= K < M <= " + std::to_string(kMaxShards));
  }
}

ShardId ParseShard(std::string_view text) {
  const auto slash = text.find('/');
  ShardId id;
  if (slash == std::string_view::npos || !ParseInt(text.substr(0, slash), id.index) ||
      !ParseInt(text.substr(slash + 1), id.count) || id.count < 1 || id.count > kMaxShards || id.index < 0 ||
      id.index >= id.count) {
    throw Error(ErrorCode::kInvalidArgument, "--shard: expected K/M with integers 0 <= K < M <= " +
                                                 std::to_string(kMaxShards) + ", got \"" + std::string(text) +
                                                 "\"");
  }
  return id;
}

RegionShards::RegionShards(double u_length_m, int count, double margin_m, bool wraps)
    : length_m_(u_length_m), count_(count), margin_m_(margin_m), wraps_(wraps) {
  if (!std::isfinite(u_length_m) || u_length_m <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                "RegionShards: u length must be finite and > 0 m, got " + FormatNumber(u_length_m));
  }
  if (count < 1 || count > kMaxShards) {
    throw Error(ErrorCode::kInvalidArgument, "RegionShards: shard count must be in [1, " +
                                                 std::to_string(kMaxShards) + "], got " + std::to_string(count));
  }
  if (!std::isfinite(margin_m) || margin_m < 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                "RegionShards: margin must be finite and >= 0 m, got " + FormatNumber(margin_m));
  }
  width_m_ = length_m_ / count_;
}

RegionShards::RegionShards(const Surface& surface, int count, double margin_m)
    : RegionShards(surface.u_length_m(), count, margin_m, surface.wraps_u()) {}

int RegionShards::StripOf(double u_m) const {
  if (wraps_) {
    u_m = std::fmod(u_m, length_m_);
    if (u_m < 0.0) u_m += length_m_;
  }
  const int strip = static_cast<int>(std::floor(u_m / width_m_));
  return std::clamp(strip, 0, count_ - 1);
}

int RegionShards::OwnerOf(const Uv& uv_S) const { return StripOf(uv_S.x()); }

double RegionShards::DistanceToStrip(double u_m, int shard) const {
  const double lo = shard * width_m_;
  const double hi = lo + width_m_;
  const double shifts[] = {0.0, -length_m_, length_m_};
  double best = INFINITY;
  for (int i = 0; i < (wraps_ ? 3 : 1); ++i) {
    const double u = u_m + shifts[i];
    best = std::min(best, u < lo ? lo - u : (u > hi ? u - hi : 0.0));
  }
  return best;
}

std::vector<int> RegionShards::ShardsTouching(const Uv& uv_S) const {
  const int owner = OwnerOf(uv_S);
  std::vector<int> shards{owner};
  // Neighbours outwards on both sides while their strips are within the margin (strips may be
  // narrower than the margin, then a sample reaches several).
  for (const int dir : {-1, 1}) {
    for (int step = 1; step < count_; ++step) {
      int s = owner + dir * step;
      if (wraps_) {
        s = ((s % count_) + count_) % count_;
      } else if (s < 0 || s >= count_) {
        break;
      }
      if (DistanceToStrip(uv_S.x(), s) > margin_m_) break;
      if (std::find(shards.begin(), shards.end(), s) == shards.end()) shards.push_back(s);
    }
  }
  return shards;
}

double MergedCoveredFraction(const std::vector<ShardCoverage>& shards) {
  double covered = 0.0;
  double total = 0.0;
  for (const auto& s : shards) {
    covered += s.covered_area_m2;
    total += s.total_area_m2;
  }
  return total > 0.0 ? covered / total : 0.0;
}

}  // namespace swarmtwin
