#include "tests/support/twin_client.hpp"

#include <cmath>
#include <sstream>

namespace swarmtwin::test {

std::vector<msg::QueryReply> Ask(dds::QueryClient& client, msg::QueryKind kind,
                                 std::chrono::milliseconds timeout) {
  msg::QueryRequest request;
  request.kind(kind);
  auto replies = client.Request(request, timeout);
  if (replies.front().error_code() != 0) {
    throw Error(static_cast<ErrorCode>(replies.front().error_code()), replies.front().error_msg().to_string());
  }
  return replies;
}

msg::MissionStatus QueryStatus(dds::QueryClient& client, std::chrono::milliseconds timeout) {
  return Ask(client, msg::QUERY_KIND_STATUS, timeout).front().status();
}

std::string ExportMap(dds::QueryClient& client, std::chrono::milliseconds timeout) {
  std::string bytes;
  for (const auto& chunk : Ask(client, msg::QUERY_KIND_MAP_EXPORT, timeout)) {
    bytes.append(chunk.map_bytes().begin(), chunk.map_bytes().end());
  }
  return bytes;
}

CoverageMap MapFromOt(const Surface& surface, const CoverageMapParams& params, const std::string& ot) {
  CoverageMap map(surface, params);
  std::istringstream in(ot);
  map.RaiseFromOt(in);
  return map;
}

std::size_t DifferingCells(const CoverageMap& a, const CoverageMap& b, double tolerance) {
  SWARMTWIN_DEMAND(a.cell_count() == b.cell_count());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.cell_count(); ++i) {
    if (std::abs(a.certainty(i) - b.certainty(i)) > tolerance) ++differing;
  }
  return differing;
}

}  // namespace swarmtwin::test
