#pragma once
/// The CLI's subcommands. Each prints to stdout (tables, or JSON with --json) and returns the
/// process exit code; failures throw swarmtwin::Error, which main() maps to an exit code
/// (see ExitCodeFor).

#include "clients/cli/twin_client.hpp"
#include "services/common/exit_codes.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace swarmtwin::cli {

/// The CLI's name for kExitTimeout of the shared table (services/common/exit_codes.hpp, --help).
inline constexpr ExitCode kExitNoTwin = kExitTimeout;

/// kTimeout -> 3; TwinRefused -> 1; kInvalidArgument / kNotFound from local inputs -> 2; else 1.
int ExitCodeFor(const Error& error);

struct GlobalOptions {
  ConnectOptions connect;
  bool json{false};
  bool timeout_given{false};  ///< --timeout was on the command line
};

int RunStatus(const GlobalOptions& options);
int RunRobots(const GlobalOptions& options);
int RunSources(const GlobalOptions& options);
int RunCoverageAt(const GlobalOptions& options, double u_m, double v_m);
int RunCoverageRegion(const GlobalOptions& options, double u0_m, double u1_m, double v0_m, double v1_m);
int RunCoverageLeast(const GlobalOptions& options, std::uint32_t k, double window_m);
int RunMapExport(const GlobalOptions& options, const std::string& file);

struct MapShowOptions {
  bool ascii{false};     ///< force ASCII shades even on a terminal
  int columns{0};        ///< 0: the terminal's width ($COLUMNS, else the tty's, else 80)
};
int RunMapShow(const GlobalOptions& options, const MapShowOptions& show);


struct WatchOptions {
  bool until_complete{false};
  double interval_s{1.0};  ///< least time between lines when not on a terminal
};
int RunWatch(const GlobalOptions& options, const WatchOptions& watch);

struct ReportOptions {
  std::string sim_result_file;
  std::string scenario_file;
  std::string out_dir;
};
int RunReport(const GlobalOptions& options, const ReportOptions& report);

}  // namespace swarmtwin::cli
