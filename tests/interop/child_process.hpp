#pragma once
/// A child process for interop tests: started with posix_spawn, stdout read line by line through a
/// pipe, stderr shared with the test (so that its messages land in the test log). Every wait is
/// bounded by a deadline and waits on file descriptors (the pipe, a pidfd), never by sleeping.
/// Not thread-safe.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::interop {

using Clock = std::chrono::steady_clock;

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv, the test's environment plus extra_env ("NAME=value").
  /// @throws std::runtime_error naming the program if it cannot be started.
  explicit ChildProcess(std::vector<std::string> argv, std::vector<std::string> extra_env = {});
  /// Kills (SIGKILL) and reaps the child if it still runs.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The next complete line of the child's stdout (without the newline); nullopt when the child
  /// closed stdout or the deadline passed first.
  std::optional<std::string> ReadLine(Clock::time_point deadline);
  /// Everything up to end of file; stops early (returns what it has) at the deadline.
  std::vector<std::string> ReadAllLines(Clock::time_point deadline);
  /// The exit code (128 + signal number if killed by a signal); nullopt if it still runs at the
  /// deadline.
  std::optional<int> WaitForExit(Clock::time_point deadline);
  /// Sends SIGTERM.
  void Terminate();
  /// For messages: the command line.
  const std::string& command_line() const { return command_line_; }

 private:
  bool FillBuffer(Clock::time_point deadline);  // false on EOF or deadline

  std::string command_line_;
  int pid_{-1};
  int pidfd_{-1};
  int stdout_fd_{-1};
  bool eof_{false};
  std::optional<int> exit_code_;
  std::string buffer_;
};

}  // namespace swarmtwin::interop
