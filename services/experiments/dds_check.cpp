#include "services/experiments/dds_check.hpp"

#include "services/common/error.hpp"
#include "services/sim/sim_result.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace swarmtwin::experiments {
namespace {

// JSON numbers are printed with up to 17 significant digits and read back exactly by nlohmann,
// so 1e-9 only absorbs a printer that rounds; any real divergence of two missions is far larger.
constexpr double kTolerance = 1e-9;

std::string Text(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

bool Near(double a, double b) { return std::abs(a - b) <= kTolerance * std::max(1.0, std::abs(b)); }

std::string Tail(const std::string& path, std::size_t bytes) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string all = buffer.str();
  return all.size() <= bytes ? all : all.substr(all.size() - bytes);
}

}  // namespace

std::vector<std::string> CompareWithSimResult(const nlohmann::json& document, const TrialMetrics& trial) {
  std::vector<std::string> diffs;
  SimResult sim;
  try {
    sim = ParseSimResult(document);
  } catch (const Error& e) {
    diffs.push_back(std::string("simulator result is not a mission result document: ") + e.what());
    return diffs;
  }
  if (sim.seed != trial.seed) {
    diffs.push_back("seed: simulator " + std::to_string(sim.seed) + ", in process " + std::to_string(trial.seed));
  }
  const std::optional<double>& threshold = sim.time_to_threshold_s;
  if (threshold.has_value() != trial.time_to_threshold_s.has_value() ||
      (threshold && !Near(*threshold, *trial.time_to_threshold_s))) {
    diffs.push_back("time_to_threshold_s: simulator " + (threshold ? Text(*threshold) : "not reached") +
                    ", in process " + (trial.time_to_threshold_s ? Text(*trial.time_to_threshold_s) : "not reached"));
  }
  if (sim.sources.size() != trial.sources.size()) {
    diffs.push_back("sources: simulator " + std::to_string(sim.sources.size()) + ", in process " +
                    std::to_string(trial.sources.size()));
    return diffs;
  }
  for (std::size_t k = 0; k < sim.sources.size(); ++k) {
    const SimSource& theirs = sim.sources[k];
    const SourceMetrics& mine = trial.sources[k];
    const std::string name = "source " + std::to_string(k + 1);
    if (theirs.found != mine.found) {
      diffs.push_back(name + " found: simulator " + (theirs.found ? "yes" : "no") + ", in process " +
                      (mine.found ? "yes" : "no"));
      continue;
    }
    if (!theirs.found) continue;
    if (!theirs.error_m || !theirs.time_found_s) {
      diffs.push_back("simulator result is not a mission result document: /sources/" + std::to_string(k) +
                      ": a found source without error_m or time_found_s");
      continue;
    }
    if (!Near(*theirs.error_m, mine.error_m)) {
      diffs.push_back(name + " error_m: simulator " + Text(*theirs.error_m) + ", in process " + Text(mine.error_m));
    }
    if (!Near(*theirs.time_found_s, mine.time_found_s)) {
      diffs.push_back(name + " time_found_s: simulator " + Text(*theirs.time_found_s) + ", in process " +
                      Text(mine.time_found_s));
    }
  }
  return diffs;
}

DdsCheckResult CheckAgainstDds(const std::string& sim_path, const std::string& scenario_path,
                               const TrialMetrics& trial, const std::string& work_dir,
                               std::chrono::seconds timeout) {
  std::filesystem::create_directories(work_dir);
  const std::string stem = work_dir + "/dds-check-" + trial.scenario + "-seed" + std::to_string(trial.seed);
  const std::string result_path = stem + ".json";
  const std::string log_path = stem + ".log";
  std::filesystem::remove(result_path);
  std::vector<std::string> args{sim_path, "--scenario", scenario_path, "--seed",
                                std::to_string(trial.seed), "--result", result_path,
                                "--progress-every", "1e9"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const auto start = std::chrono::steady_clock::now();
  const int spawned = posix_spawn(&pid, sim_path.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw Error(ErrorCode::kNotFound, "CheckAgainstDds: cannot start simulator '" + sim_path +
                                          "': " + std::strerror(spawned));
  }
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() - start > timeout) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      throw Error(ErrorCode::kTimeout, "CheckAgainstDds: simulator for " + trial.scenario + " seed " +
                                           std::to_string(trial.seed) + " ran longer than " +
                                           std::to_string(timeout.count()) + " s; killed (log " +
                                           log_path + ")");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  DdsCheckResult check;
  check.scenario = trial.scenario;
  check.seed = trial.seed;
  check.sim_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error(ErrorCode::kInternal, "CheckAgainstDds: simulator for " + trial.scenario + " seed " +
                                          std::to_string(trial.seed) + " failed (status " +
                                          std::to_string(status) + "): " + Tail(log_path, 600));
  }
  std::ifstream in(result_path);
  if (!in) {
    throw Error(ErrorCode::kInternal, "CheckAgainstDds: simulator wrote no result file " + result_path);
  }
  nlohmann::json sim;
  try {
    sim = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorCode::kInternal, "CheckAgainstDds: " + result_path + " is not JSON: " + e.what());
  }
  check.differences = CompareWithSimResult(sim, trial);
  return check;
}

}  // namespace swarmtwin::experiments
