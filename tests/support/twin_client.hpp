#pragma once
/// Test helpers that talk to a running swarmtwin-twin through the project's own DDS runtime.

#include "services/dds/request_reply.hpp"
#include "services/coverage/coverage_map.hpp"

#include <chrono>
#include <string>

namespace swarmtwin::test {

/// Every chunk of the twin's answer to a query of `kind`; throws swarmtwin::Error on timeout or
/// an error reply (with the reply's code and message).
std::vector<msg::QueryReply> Ask(dds::QueryClient& client, msg::QueryKind kind,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(10));
/// The twin's status; throws swarmtwin::Error on timeout or an error reply.
msg::MissionStatus QueryStatus(dds::QueryClient& client,
                               std::chrono::milliseconds timeout = std::chrono::seconds(5));
/// The twin's coverage map as .ot bytes (chunks reassembled).
std::string ExportMap(dds::QueryClient& client,
                      std::chrono::milliseconds timeout = std::chrono::seconds(10));
/// A map of `surface` raised from .ot bytes.
CoverageMap MapFromOt(const Surface& surface, const CoverageMapParams& params, const std::string& ot);
/// Number of cells whose certainties differ by more than tolerance (the maps must match in cells).
std::size_t DifferingCells(const CoverageMap& a, const CoverageMap& b, double tolerance = 1e-9);

}  // namespace swarmtwin::test
