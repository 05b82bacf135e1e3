#pragma once
/// The exit codes of every swarmtwin program, one table for all (README.md, "Exit codes"; a test
/// keeps that table equal to this one). A code means the same in every program; a program uses
/// only the codes that can happen to it.

namespace swarmtwin {

/// Unscoped so that main() and the CLI's Run* functions return them as int.
enum ExitCode : int {
  kExitOk = 0,             ///< done: the program did what was asked
  kExitFailed = 1,         ///< failed while running: a request refused, a mission ABORTED, a DDS or file error
  kExitBadArguments = 2,   ///< usage: a wrong command line, or an input file named on it that does not parse
  kExitTimeout = 3,        ///< no answer in time: no twin, a shard missing, a peer that never acknowledged
  kExitDataLost = 4,       ///< ran to its end but lost data: messages the recorder could not write
  kExitCheckFailed = 5,    ///< a check asked for on the command line found a difference (campaign --dds-check)
  kExitInterrupted = 130,  ///< stopped by SIGINT before it finished (watch, replay)
};

}  // namespace swarmtwin
