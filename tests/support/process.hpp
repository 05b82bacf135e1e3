#pragma once
/// Child processes for the DDS tests, the one helper of every tier: started with posix_spawn,
/// output captured to a file (or stdout read line by line through a pipe), every wait bounded and
/// waiting on file descriptors (a pidfd, the pipe), killed on destruction so that no test leaves
/// a process behind. Not thread-safe.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::test {

using Clock = std::chrono::steady_clock;

struct ChildOptions {
  /// stdout and stderr go to this file ("" = a new temporary file), unless pipe_stdout.
  std::string output_file;
  /// stdout through a pipe, read with ReadLine; stderr shared with the test, so that the child's
  /// messages land in the test's log. Output() is then empty.
  bool pipe_stdout{false};
  /// "NAME=value" entries that replace or add to the test's environment.
  std::vector<std::string> extra_env;
};

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv; stdout and stderr go to output_file (or a temp file).
  /// @throws std::runtime_error naming the program if it cannot be started.
  explicit ChildProcess(std::vector<std::string> argv, std::string output_file = {});
  ChildProcess(std::vector<std::string> argv, ChildOptions options);
  /// Kills (SIGKILL) and reaps the child if it still runs.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The exit code, or 128 + signal, once it ended within timeout (or by deadline); nullopt if
  /// still running.
  std::optional<int> WaitExit(std::chrono::milliseconds timeout);
  std::optional<int> WaitExit(Clock::time_point deadline);
  void Signal(int signal);
  /// Sends SIGTERM.
  void Terminate();
  bool running();
  pid_t pid() const { return pid_; }
  /// Everything the process printed so far (to its output file).
  std::string Output() const;
  const std::string& output_file() const { return output_file_; }
  /// For messages: the command line.
  const std::string& command_line() const { return command_line_; }

  /// With pipe_stdout: the next complete line of the child's stdout (without the newline);
  /// nullopt when the child closed stdout or the deadline passed first.
  std::optional<std::string> ReadLine(Clock::time_point deadline);
  /// With pipe_stdout: every line up to end of file; stops early (returns what it has) at the
  /// deadline.
  std::vector<std::string> ReadAllLines(Clock::time_point deadline);

 private:
  bool FillBuffer(Clock::time_point deadline);  // false on EOF or deadline

  std::string command_line_;
  std::string output_file_;
  pid_t pid_{-1};
  int pidfd_{-1};
  int stdout_fd_{-1};
  bool eof_{false};
  std::optional<int> exit_code_;
  std::string buffer_;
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
