#pragma once
/// Where the interop tests find the executables they start (compile definitions from
/// tests/interop/CMakeLists.txt) and the shared helpers to parse JSON lines.

#include "tests/support/process.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#ifndef SWARMTWIN_CYCLONE_CLIENT
#error "SWARMTWIN_CYCLONE_CLIENT must name the swarmtwin-cyclone executable"
#endif

namespace swarmtwin::interop {

using test::ChildProcess;
using test::Clock;
/// How the interop tests start a child: its stdout read line by line (JSON lines), its stderr in
/// the test's log.
inline const test::ChildOptions kReadStdout{.pipe_stdout = true};

inline std::string CycloneClient() { return SWARMTWIN_CYCLONE_CLIENT; }

/// Parses a JSON line; a line that is not JSON fails the test with the line in the message.
nlohmann::json ParseLine(const std::string& line, const std::string& command_line);

/// The "sample" members of the lines that have one, in order.
std::vector<nlohmann::json> SamplesOf(const std::vector<nlohmann::json>& lines);

/// Sorts samples by their identity member, so that two vendors' deliveries line up.
std::vector<nlohmann::json> SortedBy(std::vector<nlohmann::json> samples, const char* identity);

}  // namespace swarmtwin::interop
