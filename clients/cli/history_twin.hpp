#pragma once
/// `--recording FILE`: a private twin for one CLI call. Starts `swarmtwin-twin --history FILE` (the
/// scenario file and mission id from the recording's metadata, a fresh state folder) on a DDS
/// domain of its own, so that no mission's processes meet it, waits until it answers, and stops
/// it (SIGTERM, then SIGKILL) when destroyed. The CLI then asks it as it asks any twin.

#include "clients/cli/twin_client.hpp"

#include <filesystem>
#include <string>
#include <sys/types.h>

namespace swarmtwin::cli {

class HistoryTwin {
 public:
  /// @throws swarmtwin::Error (kNotFound) for a missing twin program or scenario file,
  /// (kInvalidArgument) for a recording without the metadata, (kTimeout) if the twin does not
  /// answer within `options.timeout` plus its start-up allowance (its log is quoted).
  HistoryTwin(const std::filesystem::path& recording, const ConnectOptions& options);
  ~HistoryTwin();
  HistoryTwin(const HistoryTwin&) = delete;
  HistoryTwin& operator=(const HistoryTwin&) = delete;

  /// The connection to use: `options` with the private domain.
  const ConnectOptions& connect() const { return connect_; }

 private:
  void Stop();  // the twin and its folder; idempotent

  ConnectOptions connect_;
  std::filesystem::path dir_;
  pid_t pid_{-1};
};

/// The swarmtwin-twin program beside this executable (installed, or in the build tree), or on $PATH.
std::string TwinProgram();

}  // namespace swarmtwin::cli
