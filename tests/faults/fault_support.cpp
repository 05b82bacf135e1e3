#include "tests/faults/fault_support.hpp"

#include "tests/support/twin_client.hpp"
#include "services/common/error.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace swarmtwin::test {

std::vector<std::string> WithEnv(const std::map<std::string, std::string>& env,
                                 std::vector<std::string> argv) {
  std::vector<std::string> out{"/usr/bin/env"};
  for (const auto& [key, value] : env) out.push_back(key + "=" + value);
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

nlohmann::json RunLoadgen(const std::vector<std::string>& args,
                          const std::map<std::string, std::string>& env,
                          std::chrono::milliseconds timeout, const std::string& log_file) {
  std::vector<std::string> argv{kLoadgenExecutable};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess loadgen(WithEnv(env, argv), log_file);
  const auto code = loadgen.WaitExit(timeout);
  const std::string output = loadgen.Output();
  if (!code || *code != 0) {
    throw std::runtime_error("swarmtwin-loadgen " +
                             (code ? "exited with " + std::to_string(*code) : std::string("timed out")) +
                             ":\n" + output);
  }
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.starts_with("{")) return nlohmann::json::parse(line);
  }
  throw std::runtime_error("swarmtwin-loadgen printed no JSON result:\n" + output);
}

void Nft(const std::string& script) {
  const std::string file = MakeTempDir("nft") + "/rules.nft";
  std::ofstream(file) << script << "\n";
  const auto [code, output] = RunCommand({"/usr/sbin/nft", "-f", file}, std::chrono::seconds(10));
  if (code != 0) throw std::runtime_error("nft -f " + file + " failed (" + std::to_string(code) + "): " + output + "\n" + script);
}

std::uint64_t ProcStatusKb(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with(field + ":")) return std::stoull(line.substr(field.size() + 1));
  }
  return 0;
}

std::vector<unsigned> UdpPortsOf(pid_t pid) {
  std::set<std::string> inodes;
  const std::string fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  if (DIR* dir = ::opendir(fd_dir.c_str())) {
    while (const dirent* entry = ::readdir(dir)) {
      char target[256];
      const std::string link = fd_dir + "/" + entry->d_name;
      const ssize_t n = ::readlink(link.c_str(), target, sizeof(target) - 1);
      if (n <= 0) continue;
      const std::string t(target, static_cast<std::size_t>(n));
      if (t.starts_with("socket:[")) inodes.insert(t.substr(8, t.size() - 9));
    }
    ::closedir(dir);
  }
  std::vector<unsigned> ports;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
    fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
    if (inodes.count(inode) == 0) continue;
    ports.push_back(static_cast<unsigned>(std::stoul(local.substr(local.find(':') + 1), nullptr, 16)));
  }
  return ports;
}

namespace {

// Queries every 10 ms until condition holds; on_silence(silent_for) may replace the client and
// returns a note for the timeout's message.
msg::MissionStatus WaitForStatusWith(const std::function<dds::QueryClient&()>& client,
                                     const std::function<bool(const msg::MissionStatus&)>& condition,
                                     std::chrono::milliseconds timeout, const std::string& what,
                                     const std::function<std::string(std::chrono::steady_clock::duration)>& on_silence) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto last_reply = std::chrono::steady_clock::now();
  msg::MissionStatus last;
  std::string error = "no reply yet";
  std::string note;
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      last = QueryStatus(client(), std::chrono::seconds(2));
      last_reply = std::chrono::steady_clock::now();
      error.clear();
      if (condition(last)) return last;
    } catch (const std::exception& e) {
      error = e.what();
      note = on_silence(std::chrono::steady_clock::now() - last_reply);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  throw std::runtime_error("timed out waiting for " + what + "; last status: accepted " +
                           std::to_string(last.samples_accepted()) + ", covered cells " +
                           std::to_string(last.covered_cells()) + ", robots alive " +
                           std::to_string(last.robots_alive()) + ", lost " +
                           std::to_string(last.robots_lost()) + (error.empty() ? "" : "; " + error) + note);
}

}  // namespace

msg::MissionStatus WaitForStatus(dds::QueryClient& client,
                                 const std::function<bool(const msg::MissionStatus&)>& condition,
                                 std::chrono::milliseconds timeout, const std::string& what) {
  return WaitForStatusWith([&]() -> dds::QueryClient& { return client; }, condition, timeout, what,
                           [](auto) { return std::string(); });
}

msg::MissionStatus WaitForSettledStatus(dds::QueryClient& client, std::chrono::milliseconds quiet,
                                        std::chrono::milliseconds timeout, const std::string& what) {
  std::optional<std::array<std::uint64_t, 3>> counts;
  auto moved_at = std::chrono::steady_clock::now();
  return WaitForStatus(
      client,
      [&](const msg::MissionStatus& s) {
        const std::array<std::uint64_t, 3> now{s.samples_accepted(), s.samples_duplicate(), s.sample_gaps()};
        if (counts != now) {
          counts = now;
          moved_at = std::chrono::steady_clock::now();
        }
        return std::chrono::steady_clock::now() - moved_at >= quiet;
      },
      timeout, what + " (sample counts unchanged for " + std::to_string(quiet.count()) + " ms)");
}

msg::MissionStatus WaitForStatus(dds::Participant& participant, std::unique_ptr<dds::QueryClient>& client,
                                 const std::function<bool(const msg::MissionStatus&)>& condition,
                                 std::chrono::milliseconds timeout, std::chrono::milliseconds silence,
                                 const std::string& what) {
  int fresh = 0;
  auto replaced_at = std::chrono::steady_clock::now();
  return WaitForStatusWith(
      [&]() -> dds::QueryClient& { return *client; }, condition, timeout, what,
      [&](std::chrono::steady_clock::duration silent_for) {
        const auto now = std::chrono::steady_clock::now();
        if (silent_for >= silence && now - replaced_at >= silence) {
          client = std::make_unique<dds::QueryClient>(participant);
          replaced_at = now;
          ++fresh;
          std::fprintf(stderr, "no STATUS reply for %.0f s: query client replaced (%d so far)\n",
                       std::chrono::duration<double>(silent_for).count(), fresh);
        }
        return fresh == 0 ? std::string() : "; " + std::to_string(fresh) + " fresh query client(s) tried";
      });
}

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace swarmtwin::test
