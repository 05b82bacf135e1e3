#pragma once
/// Child processes for integration tests: started with posix_spawn, output captured to a file,
/// every wait bounded, killed on destruction so that no test leaves a process behind.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::test {

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv; stdout and stderr go to output_file (or a temp file).
  explicit ChildProcess(std::vector<std::string> argv, std::string output_file = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The exit code, or 128 + signal, once it ended within timeout; nullopt if still running.
  std::optional<int> WaitExit(std::chrono::milliseconds timeout);
  void Signal(int signal);
  bool running();
  pid_t pid() const { return pid_; }
  /// Everything the process printed so far.
  std::string Output() const;
  const std::string& output_file() const { return output_file_; }

 private:
  pid_t pid_{-1};
  std::optional<int> exit_code_;
  std::string output_file_;
};

/// Polls condition every 10 ms until it holds or timeout passes; returns its last value.
bool WaitUntil(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

/// Runs a command to completion within timeout and returns {exit code, output}.
/// The exit code is -1 if it had to be killed.
std::pair<int, std::string> RunCommand(std::vector<std::string> argv,
                                       std::chrono::milliseconds timeout);

/// The dashboard URL (http://127.0.0.1:PORT/) a swarmtwin-gateway started with --listen
/// 127.0.0.1:0 writes to its log, once it is there; "" after timeout.
std::string WaitForGatewayUrl(const std::string& log_path, std::chrono::milliseconds timeout);

/// A fresh empty directory under $TMPDIR for one test.
std::string MakeTempDir(const std::string& prefix);

}  // namespace swarmtwin::test
