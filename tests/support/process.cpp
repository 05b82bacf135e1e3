#include "tests/support/process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace swarmtwin::test {

namespace {
int MillisecondsUntil(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::clamp<std::chrono::milliseconds::rep>(left.count(), 0, 1'000'000));
}

std::runtime_error SystemError(const std::string& what, int error) {
  return std::runtime_error(what + ": " + std::strerror(error));
}

// The test's environment with extra ("NAME=value") replacing or adding entries.
std::vector<std::string> Environment(std::vector<std::string> extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) env.emplace_back(*e);
  for (auto& entry : extra) {
    const std::string name = entry.substr(0, entry.find('=') + 1);
    std::erase_if(env, [&](const std::string& e) { return e.rfind(name, 0) == 0; });
    env.push_back(std::move(entry));
  }
  return env;
}
}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, std::string output_file)
    : ChildProcess(std::move(argv), ChildOptions{.output_file = std::move(output_file)}) {}

ChildProcess::ChildProcess(std::vector<std::string> argv, ChildOptions options) {
  if (argv.empty()) throw std::runtime_error("ChildProcess: empty argv");
  for (const auto& a : argv) command_line_ += (command_line_.empty() ? "" : " ") + a;
  std::vector<std::string> env_storage = Environment(std::move(options.extra_env));
  std::vector<char*> envp;
  for (auto& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);

  int fds[2] = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (options.pipe_stdout) {
    if (pipe2(fds, O_CLOEXEC) != 0) throw SystemError("pipe2 for " + command_line_, errno);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  } else {
    output_file_ = options.output_file.empty() ? MakeTempDir("child") + "/output.txt" : options.output_file;
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  }
  const int spawned = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (fds[1] >= 0) close(fds[1]);
  if (spawned != 0) {
    if (fds[0] >= 0) close(fds[0]);
    pid_ = -1;
    throw SystemError("posix_spawn(" + command_line_ + ")", spawned);
  }
  stdout_fd_ = fds[0];
  pidfd_ = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
  if (pidfd_ < 0) {
    const int error = errno;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    if (stdout_fd_ >= 0) close(stdout_fd_);
    throw SystemError("pidfd_open for " + command_line_, error);
  }
}

ChildProcess::~ChildProcess() {
  if (running()) {
    Signal(SIGKILL);
    WaitExit(std::chrono::seconds(5));
  }
  close(pidfd_);
  if (stdout_fd_ >= 0) close(stdout_fd_);
}

std::optional<int> ChildProcess::WaitExit(std::chrono::milliseconds timeout) {
  return WaitExit(Clock::now() + timeout);
}

std::optional<int> ChildProcess::WaitExit(Clock::time_point deadline) {
  if (exit_code_) return exit_code_;
  pollfd p{.fd = pidfd_, .events = POLLIN, .revents = 0};
  while (true) {
    const int ready = poll(&p, 1, MillisecondsUntil(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return std::nullopt;
    break;
  }
  int status = 0;
  if (waitpid(pid_, &status, 0) != pid_) throw SystemError("waitpid(" + command_line_ + ")", errno);
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return exit_code_;
}

void ChildProcess::Signal(int signal) {
  if (pid_ > 0 && !exit_code_) kill(pid_, signal);
}

void ChildProcess::Terminate() { Signal(SIGTERM); }

bool ChildProcess::running() { return pid_ > 0 && !WaitExit(std::chrono::milliseconds(0)); }

std::string ChildProcess::Output() const {
  if (output_file_.empty()) return "";
  std::ifstream in(output_file_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool ChildProcess::FillBuffer(Clock::time_point deadline) {
  if (eof_ || stdout_fd_ < 0) return false;
  pollfd p{.fd = stdout_fd_, .events = POLLIN, .revents = 0};
  const int ready = poll(&p, 1, MillisecondsUntil(deadline));
  if (ready < 0 && errno == EINTR) return true;
  if (ready <= 0) return false;
  char chunk[65536];
  const ssize_t n = read(stdout_fd_, chunk, sizeof chunk);
  if (n < 0 && errno == EINTR) return true;
  if (n <= 0) {
    eof_ = true;
    return false;
  }
  buffer_.append(chunk, static_cast<std::size_t>(n));
  return true;
}

std::optional<std::string> ChildProcess::ReadLine(Clock::time_point deadline) {
  while (true) {
    if (const auto newline = buffer_.find('\n'); newline != std::string::npos) {
      std::string line = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      return line;
    }
    if (!FillBuffer(deadline)) return std::nullopt;
  }
}

std::vector<std::string> ChildProcess::ReadAllLines(Clock::time_point deadline) {
  std::vector<std::string> lines;
  while (auto line = ReadLine(deadline)) lines.push_back(std::move(*line));
  return lines;
}

bool WaitUntil(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (condition()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return condition();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::pair<int, std::string> RunCommand(std::vector<std::string> argv,
                                       std::chrono::milliseconds timeout) {
  ChildProcess child(std::move(argv));
  auto code = child.WaitExit(timeout);
  if (!code) {
    child.Signal(SIGKILL);
    child.WaitExit(std::chrono::seconds(5));
    return {-1, child.Output()};
  }
  return {*code, child.Output()};
}

std::string WaitForGatewayUrl(const std::string& log_path, std::chrono::milliseconds timeout) {
  const std::regex dashboard("dashboard (http://127\\.0\\.0\\.1:[0-9]+/)");
  std::string url;
  WaitUntil(
      [&] {
        std::ifstream in(log_path);
        const std::string log{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        std::smatch found;
        if (std::regex_search(log, found, dashboard)) url = found[1];
        return !url.empty();
      },
      timeout);
  return url;
}

std::string MakeTempDir(const std::string& prefix) {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base ? base : "/tmp") + "/swarmtwin-" + prefix + "-XXXXXX";
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
  return pattern;
}

}  // namespace swarmtwin::test
