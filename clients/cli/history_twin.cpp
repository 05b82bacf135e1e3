#include "clients/cli/history_twin.hpp"

#include "services/common/error.hpp"
#include "services/history/recording_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace swarmtwin::cli {

namespace {
namespace fs = std::filesystem;

std::string Tail(const fs::path& path, std::size_t n) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  return text.size() > n ? text.substr(text.size() - n) : text;
}
}  // namespace

std::string TwinProgram() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const auto& candidate : {self.parent_path() / "swarmtwin-twin",
                                  self.parent_path() / "../../twin/service/swarmtwin-twin"}) {
      if (fs::exists(candidate, ec)) return fs::weakly_canonical(candidate, ec).string();
    }
  }
  return "swarmtwin-twin";  // from $PATH
}

HistoryTwin::HistoryTwin(const fs::path& recording, const ConnectOptions& options) : connect_(options) {
  const history::RecordingFile file(recording);
  const std::string scenario = file.Header("scenario_file");
  const std::string mission = file.Header("mission_id");
  if (scenario.empty() || mission.empty()) {
    ThrowInvalidArgument("--recording " + recording.string() +
                         ": the file names no scenario_file or mission_id in its swarmtwin metadata (record with "
                         "swarmtwin-recorder --scenario FILE.json --mission-id N)");
  }
  if (!fs::exists(scenario)) {
    throw Error(ErrorCode::kNotFound, "--recording " + recording.string() + ": its scenario file " + scenario +
                                          " does not exist here");
  }
  // A domain of its own in [100, 199], apart from the missions' (0 unless told otherwise).
  connect_.domain_id = 100 + static_cast<int>(::getpid() % 100);
  char pattern[] = "/tmp/swarmtwin-history-XXXXXX";
  if (::mkdtemp(pattern) == nullptr) {
    throw Error(ErrorCode::kInternal, std::string("--recording: mkdtemp: ") + std::strerror(errno));
  }
  dir_ = pattern;
  const std::string program = TwinProgram();
  std::vector<std::string> args{program, "--scenario", scenario, "--mission-id", mission, "--history", recording.string(),
                                "--state-dir", (dir_ / "state").string(), "--no-restore"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "SWARMTWIN_DOMAIN_ID=", 20) != 0) env_strings.emplace_back(*e);
  }
  env_strings.push_back("SWARMTWIN_DOMAIN_ID=" + std::to_string(connect_.domain_id));
  if (!options.profile_file.empty()) env_strings.push_back("SWARMTWIN_DDS_PROFILE=" + options.profile_file);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string log = (dir_ / "twin.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  const int spawned = program.find('/') == std::string::npos
                          ? posix_spawnp(&pid_, program.c_str(), &actions, nullptr, argv.data(), envp.data())
                          : posix_spawn(&pid_, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    pid_ = -1;
    fs::remove_all(dir_);
    throw Error(ErrorCode::kNotFound, "--recording: cannot start " + program + ": " + std::strerror(spawned));
  }
  // Up when it answers a status query; start-up (and the first --at, which builds the seek
  // points) gets 20 s beyond --timeout.
  TwinClient probe(connect_);
  const auto deadline = std::chrono::steady_clock::now() + options.timeout + std::chrono::seconds(20);
  while (true) {
    try {
      probe.Status();
      return;
    } catch (const Error& e) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        const std::string tail = Tail(log, 800);
        Stop();
        throw Error(ErrorCode::kInternal, "--recording: the history twin stopped: " + tail);
      }
      if (std::chrono::steady_clock::now() >= deadline) {
        const std::string tail = Tail(log, 800);
        Stop();
        throw Error(ErrorCode::kTimeout, "--recording: the history twin did not answer (" + std::string(e.what()) +
                                             "); its log: " + tail);
      }
    }
  }
}

HistoryTwin::~HistoryTwin() { Stop(); }

void HistoryTwin::Stop() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (::waitpid(pid_, &status, WNOHANG) != pid_) {
      if (std::chrono::steady_clock::now() >= deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  pid_ = -1;
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);
  dir_.clear();
}

}  // namespace swarmtwin::cli
