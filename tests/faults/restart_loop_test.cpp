// Restart loop (RELIABILITY.md finding 8): every kind of process SIGKILLed and restarted, over and
// over, against one running mission. Robots and the gateway use shared memory among themselves;
// the twin talks UDP on loopback, its default ($SWARMTWIN_RESTART_TWIN_SHM=1: --shared-memory,
// where a robot restarted at once can be cut off from the twin: RELIABILITY.md finding 8).
// A mission of four robot processes (swarmtwin-sim --robot-id), a twin that
// checkpoints every second and a gateway; cycle i kills and restarts, in turn, a robot process,
// the twin and the gateway. Most restarts are immediate; one in four of each kind waits out the
// participant lease (10 s) first, so that the peers have forgotten the dead process.
//
// Each cycle must end with the restarted process matched and exchanging data both ways:
// - robot: the twin hears the new incarnation (robot_restarts + 1), and the robot receives a
//   pause from the twin and reports PAUSED (then it is resumed);
// - twin: the restarted twin answers STATUS and accepts new samples from the robots;
// - gateway: its /api/status answers with all four robots (its query reached the twin and the
//   reply came back).
// The time from the restart to that point is printed per kind (p50 / p99 / max); the target is
// 2 s. At the end (an abort) the twin holds every cell of the robots' replicas at least as
// certain as they do: a killed incarnation writes no replica, so the replicas are a lower bound.
// Cycles: $SWARMTWIN_RESTART_CYCLES (default 21, seven of each kind; scripts/soak restart: 600).
// Mission pace: $SWARMTWIN_RESTART_RTF (default 5x real time; scripts/soak restart: 0.5). The
// mission must outlast the loop; an abort ends it.
#include "services/scenario/site.hpp"
#include "services/sim/scenario.hpp"
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <optional>
#include <sstream>
#include <thread>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1");
const std::string kGateway = test::kBinaryDir + "/clients/gateway/swarmtwin-gateway";
constexpr int kRobots = 4;
constexpr auto kLease = 10s;         // the participant lease of config/dds/fastdds-loopback.xml
constexpr auto kCycleBound = 30s;    // a cycle that takes longer is a failure, not a slow number

int EnvInt(const char* name, int fallback) {
  const char* env = std::getenv(name);
  return env ? std::max(1, std::atoi(env)) : fallback;
}

// The mission's pace: $SWARMTWIN_RESTART_RTF, default 5.
std::string RealTimeFactor() {
  const char* env = std::getenv("SWARMTWIN_RESTART_RTF");
  return env ? env : "5";
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Polls `done` every 20 ms until it holds or `bound` passes; the time it took, or nullopt.
std::optional<double> TimeUntil(const std::function<bool()>& done, Clock::time_point from,
                                std::chrono::milliseconds bound = kCycleBound) {
  while (Clock::now() - from < bound) {
    if (done()) return Seconds(Clock::now() - from);
    std::this_thread::sleep_for(20ms);
  }
  return std::nullopt;
}

std::string Percentiles(std::vector<double> v) {
  if (v.empty()) return "no cycles";
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))]; };
  char text[128];
  std::snprintf(text, sizeof text, "%zu cycles, p50 %.2f s, p99 %.2f s, max %.2f s", v.size(), at(0.5), at(0.99), v.back());
  return text;
}

class RestartLoop : public test::TwinFixture {
 protected:
  RestartLoop() : TwinFixture("restart-loop", kScenario) {}

  std::unique_ptr<test::ChildProcess> StartTwin(const std::string& log) {
    std::vector<std::string> flags{"--state-dir", dir_ + "/state", "--checkpoint-period", "1", "--lease", "600"};
    if (std::getenv("SWARMTWIN_RESTART_TWIN_SHM")) flags.push_back("--shared-memory");
    return TwinFixture::StartTwin(flags, log);
  }
  std::unique_ptr<test::ChildProcess> StartRobot(int id, const std::string& log) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kSimExecutable, "--scenario", kScenario, "--robot-id", std::to_string(id),
                                 "--wait-for-twin", "30", "--real-time-factor", RealTimeFactor(), "--linger", "10",
                                 "--time-limit", "100000", "--replica-out",
                                 dir_ + "/robot-" + std::to_string(id) + "-" + log + ".ot"},
        dir_ + "/robot-" + std::to_string(id) + "-" + log + ".log");
  }
  std::unique_ptr<test::ChildProcess> StartGateway(const std::string& listen, const std::string& log) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{kGateway, "--scenario", kScenario, "--listen", listen}, dir_ + "/" + log);
  }

  // The gateway's /api/status (python3's urllib; the test needs no HTTP library), or null.
  nlohmann::json GatewayStatus() {
    const auto [code, output] = test::RunCommand(
        {"/usr/bin/python3", "-c",
         "import sys, urllib.request\n"
         "with urllib.request.urlopen(sys.argv[1], timeout=2) as r: sys.stdout.write(r.read().decode())",
         url_ + "api/status"},
        5s);
    return code == 0 ? nlohmann::json::parse(output, nullptr, false) : nlohmann::json();
  }

  std::vector<msg::RobotState> Robots(sdds::QueryClient& client) {
    std::vector<msg::RobotState> robots;
    try {
      for (const auto& reply : test::Ask(client, msg::QUERY_KIND_ROBOTS, 2s)) {
        robots.insert(robots.end(), reply.robots().begin(), reply.robots().end());
      }
    } catch (const std::exception&) {
    }
    return robots;
  }

  bool Command(sdds::QueryClient& client, msg::CommandKind kind) {
    msg::QueryRequest request;
    request.kind(msg::QUERY_KIND_COMMAND);
    request.command(kind);
    try {
      const auto replies = client.Request(request, 5s);
      return !replies.empty() && replies.front().error_code() == 0;
    } catch (const std::exception&) {
      return false;
    }
  }

  std::string url_;
};
}  // namespace

TEST_F(RestartLoop, EveryKindOfProcessRestartedAfterSigkillRejoinsAndTheTwinHoldsTheReplicas) {
  const int cycles = EnvInt("SWARMTWIN_RESTART_CYCLES", 21);
  auto twin = StartTwin("twin.log");
  std::vector<std::unique_ptr<test::ChildProcess>> robots;
  std::vector<int> incarnation(kRobots + 1, 0);
  for (int id = 1; id <= kRobots; ++id) robots.push_back(StartRobot(id, "0"));
  auto gateway = StartGateway("127.0.0.1:0", "gateway-0.log");
  // Its port, which every restart takes again: the system chose it for the first one.
  url_ = test::WaitForGatewayUrl(dir_ + "/gateway-0.log", 20s);
  ASSERT_FALSE(url_.empty()) << gateway->Output();
  const std::string port = url_.substr(std::string("http://127.0.0.1:").size(),
                                       url_.size() - std::string("http://127.0.0.1:").size() - 1);
  sdds::Participant participant;
  sdds::QueryClient client(participant);
  test::WaitForStatus(
      client, [](const auto& s) { return s.robots_alive() == kRobots && s.samples_accepted() > 0; }, 60s,
      "all robots alive");

  std::map<std::string, std::vector<double>> times;
  std::map<std::string, int> failures;
  for (int i = 0; i < cycles; ++i) {
    const int kind = i % 3;
    const bool after_lease = (i / 3) % 4 == 1;
    const std::string name = kind == 0 ? "robot" : kind == 1 ? "twin" : "gateway";
    const std::string label = name + " cycle " + std::to_string(i) + (after_lease ? " (after the lease)" : "");
    std::optional<double> took;
    if (kind == 0) {
      const int id = 1 + (i / 3) % kRobots;
      const auto before = test::QueryStatus(client, 10s);
      robots[id - 1]->Signal(SIGKILL);
      ASSERT_TRUE(robots[id - 1]->WaitExit(10s).has_value());
      if (after_lease) std::this_thread::sleep_for(kLease + 1s);
      const auto started = Clock::now();
      robots[id - 1] = StartRobot(id, std::to_string(++incarnation[id]));
      const auto heard = TimeUntil(
          [&] {
            try {
              return test::QueryStatus(client, 2s).robot_restarts() > before.robot_restarts();
            } catch (const std::exception&) {
              return false;
            }
          },
          started);
      // Inbound: the twin's pause reaches the new incarnation, whose state then says PAUSED.
      const auto state_of = [&](msg::ControlState want) {
        for (const auto& r : Robots(client)) {
          if (r.robot_id() == static_cast<std::uint32_t>(id) && r.state() == want) return true;
        }
        return false;
      };
      const auto paused = heard && Command(client, msg::COMMAND_KIND_PAUSE)
                              ? TimeUntil([&] { return state_of(msg::CONTROL_STATE_PAUSED); }, started)
                              : std::nullopt;
      EXPECT_TRUE(Command(client, msg::COMMAND_KIND_RESUME)) << label;
      if (heard && paused) {
        took = *paused;
        times["robot heard by the twin" + std::string(after_lease ? ", after the lease" : ", immediate")].push_back(*heard);
      }
      if (!heard) ADD_FAILURE() << label << ": the twin never heard the restarted robot " << id << "\n"
                                << robots[id - 1]->Output();
      else if (!paused) ADD_FAILURE() << label << ": the restarted robot " << id << " never reported PAUSED\n"
                                      << robots[id - 1]->Output();
    } else if (kind == 1) {
      twin->Signal(SIGKILL);
      ASSERT_TRUE(twin->WaitExit(10s).has_value());
      if (after_lease) std::this_thread::sleep_for(kLease + 1s);
      const auto started = Clock::now();
      twin = StartTwin("twin-" + std::to_string(i) + ".log");
      std::optional<std::uint64_t> first;
      took = TimeUntil(
          [&] {
            try {
              const auto s = test::QueryStatus(client, 2s);
              if (!first) first = s.samples_accepted();
              return s.samples_accepted() > *first;
            } catch (const std::exception&) {
              return false;
            }
          },
          started);
      if (!took) ADD_FAILURE() << label << ": the restarted twin " << (first ? "accepted no new sample" : "never answered")
                               << "\n" << twin->Output();
    } else {
      gateway->Signal(SIGKILL);
      ASSERT_TRUE(gateway->WaitExit(10s).has_value());
      if (after_lease) std::this_thread::sleep_for(kLease + 1s);
      const auto started = Clock::now();
      gateway = StartGateway("127.0.0.1:" + port, "gateway-" + std::to_string(i) + ".log");
      took = TimeUntil(
          [&] {
            const auto s = GatewayStatus();
            return s.is_object() && s.value("robots_alive", 0) == kRobots;
          },
          started);
      if (!took) ADD_FAILURE() << label << ": the restarted gateway's /api/status never showed the " << kRobots
                               << " robots\n" << gateway->Output();
    }
    if (took) times[name + (after_lease ? ", after the lease" : ", immediate")].push_back(*took);
    else ++failures[name];
    std::fprintf(stderr, "restart loop: %s: %s\n", label.c_str(), took ? (std::to_string(*took) + " s").c_str() : "FAILED");
  }
  for (const auto& [kind, seconds] : times) {
    std::printf("| restart loop, %s | %s |\n", kind.c_str(), Percentiles(seconds).c_str());
  }
  for (const auto& [kind, count] : failures) std::printf("| restart loop, %s | %d cycles failed |\n", kind.c_str(), count);

  // The end: an abort ends the mission; the robots write their replicas and exit, and the twin
  // holds every cell of them.
  ASSERT_TRUE(test::WaitUntil([&] { return Command(client, msg::COMMAND_KIND_ABORT); }, 30s));
  for (auto& robot : robots) EXPECT_EQ(robot->WaitExit(120s), 0) << robot->Output();
  const swarmtwin::Scenario& scenario = scenario_;
  const std::unique_ptr<swarmtwin::Surface>& surface = surface_;
  std::optional<swarmtwin::CoverageMap> merged;
  for (int id = 1; id <= kRobots; ++id) {
    for (int k = 0; k <= incarnation[id]; ++k) {
      const std::string ot = test::ReadFileBytes(dir_ + "/robot-" + std::to_string(id) + "-" + std::to_string(k) + ".ot");
      if (ot.empty()) continue;  // killed before it wrote its replica
      if (!merged) merged = test::MapFromOt(*surface, scenario.config.coverage, ot);
      else {
        std::istringstream in(ot);
        merged->RaiseFromOt(in);
      }
    }
  }
  ASSERT_TRUE(merged.has_value());
  // A killed incarnation wrote no replica, so the last incarnations' replicas are a lower bound:
  // every cell they hold the twin must hold with at least that certainty.
  const auto end = test::WaitForSettledStatus(client, 2s, 60s, "the twin to take the robots' last samples");
  const auto map = test::MapFromOt(*surface, scenario.config.coverage, test::ExportMap(client, 30s));
  std::size_t below = 0;
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    if (map.certainty(i) + 1e-6 < merged->certainty(i)) ++below;
  }
  EXPECT_EQ(below, 0u) << "cells of the robots' replicas the twin holds with less certainty";
  EXPECT_EQ(end.samples_rejected(), 0u);
  gateway->Signal(SIGTERM);
  twin->Signal(SIGTERM);
  EXPECT_EQ(twin->WaitExit(30s), 0) << twin->Output();
}
