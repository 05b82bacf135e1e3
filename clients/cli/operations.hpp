#pragma once
/// The operations subcommands: the mission's events and its alarms (twin/model/operations.hpp).
/// Each prints to stdout (a table or lines, or JSON with --json) and returns the exit code.

#include "clients/cli/commands.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace swarmtwin::cli {

struct EventsOptions {
  bool follow{false};                  ///< keep printing new events until Ctrl-C or --timeout
  std::optional<double> since_s;       ///< only events at or after this mission time
  std::optional<std::string> severity; ///< only events at least this severe (info, watch, ...)
};
/// @throws swarmtwin::Error (kInvalidArgument) for an unknown severity name.
int RunEvents(const GlobalOptions& options, const EventsOptions& events);

int RunAlarms(const GlobalOptions& options);

struct CommandOptions {
  bool wait{true};    ///< wait for the verification to end and print its stages as they pass
  std::string user;   ///< who commands, for the event log (empty: $USER)
};
/// command is "start", "pause", "resume" or "abort" (CLI11 checks). Exit 0 when complete (or sent,
/// without wait); a command the twin refused throws TwinRefused (exit 1); a verification that
/// timed out at the robots' acknowledgement exits 1 naming the robots.
int RunCommand(const GlobalOptions& options, const std::string& command, const CommandOptions& how);
/// The twin's latest commands and their stages, newest first.
int RunCommands(const GlobalOptions& options);

/// action is "ack", "shelve" or "unshelve" (CLI11 checks); user names who acts ($USER if empty).
int RunAlarmAction(const GlobalOptions& options, const std::string& action, std::uint64_t alarm_id, std::string user);

}  // namespace swarmtwin::cli
