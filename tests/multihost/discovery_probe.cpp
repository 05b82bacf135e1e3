// swarmtwin-discovery-probe: one process of the discovery benchmark (tests/multihost/discovery_bench.sh).
// Creates P DDS participants with swarmtwin's own participant class (so SWARMTWIN_DDS_PROFILE and
// SWARMTWIN_DISCOVERY choose the profile exactly as for every swarmtwin program), each with the
// endpoints of its role on the robot state topic, with the twin's QoS:
//   robot  a writer per participant (a robot); done when it matched --expect-readers readers
//   twin   a reader per participant (a twin);  done when it matched --expect-writers writers
//   swarm  a writer and a reader per participant (robots that see each other): both counts
// and prints one JSON line when every endpoint is done (or at --timeout):
//   {"role":..,"participants":P,"created_s":..,"matched_s":..,"p50_s":..,"done":D,"rss_kib":..}
// times in seconds since --t0-ns (CLOCK_REALTIME, shared by every process of a run; default: the
// process's start), matched_s null if the timeout came first. It then keeps its participants
// until SIGINT/SIGTERM, so that the others can still match them. Exit status 0, or 3 on timeout.
#include "services/common/command_line.hpp"
#include "services/dds/endpoint.hpp"
#include "services/dds/shutdown.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;

namespace {

double SecondsSince(std::int64_t t0_ns) {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() - t0_ns) * 1e-9;
}

long RssKib() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kib = 0;
      in >> kib;
      return kib;
    }
    in.ignore(4096, '\n');
  }
  return -1;
}

struct Member {
  std::unique_ptr<sdds::Participant> participant;
  std::unique_ptr<sdds::Writer<msg::RobotState>> writer;
  std::unique_ptr<sdds::Reader<msg::RobotState>> reader;
  std::optional<double> done_s;
};

}  // namespace

int main(int argc, char** argv) {
  swarmtwin::ShutdownSignal::Install();
  int participants = 1;
  std::string role = "robot";
  int expect_readers = 1;
  int expect_writers = 0;
  std::int64_t t0_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  double timeout_s = 60;
  std::string name = "probe";
  CLI::App app{"swarmtwin-discovery-probe: P participants that wait until they discovered their peers"};
  app.add_option("--participants", participants, "participants in this process")->check(CLI::Range(1, 1000));
  app.add_option("--role", role, "robot (a writer each), twin (a reader each) or swarm (both)")
      ->check(CLI::IsMember({"robot", "twin", "swarm"}));
  app.add_option("--expect-readers", expect_readers, "readers each writer must match")->check(CLI::Range(0, 100000));
  app.add_option("--expect-writers", expect_writers, "writers each reader must match")->check(CLI::Range(0, 100000));
  app.add_option("--t0-ns", t0_ns, "start of the run, ns since the epoch (CLOCK_REALTIME)");
  app.add_option("--timeout", timeout_s, "seconds after t0 to give up")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--name", name, "participant name prefix (shown by DDS tools)");
  if (const auto code = swarmtwin::ParseCommandLine(app, argc, argv)) return *code;
  try {
    const bool writes = role != "twin";
    const bool reads = role != "robot";
    std::vector<Member> members(static_cast<std::size_t>(participants));
    for (int i = 0; i < participants; ++i) {
      auto& m = members[static_cast<std::size_t>(i)];
      m.participant = std::make_unique<sdds::Participant>(
          sdds::ParticipantOptions{.name = name + "-" + std::to_string(i)});
      if (writes) m.writer = std::make_unique<sdds::Writer<msg::RobotState>>(*m.participant);
      if (reads) m.reader = std::make_unique<sdds::Reader<msg::RobotState>>(*m.participant);
    }
    const double created_s = SecondsSince(t0_ns);
    int done = 0;
    while (done < participants && SecondsSince(t0_ns) < timeout_s && !swarmtwin::ShutdownSignal::requested()) {
      for (auto& m : members) {
        if (m.done_s) continue;
        const bool w = !m.writer || m.writer->matched() >= expect_readers;
        const bool r = !m.reader || m.reader->matched() >= expect_writers;
        if (w && r) {
          m.done_s = SecondsSince(t0_ns);
          ++done;
        }
      }
      if (done < participants) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::vector<double> times;
    for (const auto& m : members) {
      if (m.done_s) times.push_back(*m.done_s);
    }
    std::sort(times.begin(), times.end());
    const bool all = done == participants;
    std::string matched = all ? std::to_string(times.back()) : "null";
    std::string p50 = times.empty() ? "null" : std::to_string(times[times.size() / 2]);
    std::printf(
        "{\"role\":\"%s\",\"participants\":%d,\"created_s\":%.3f,\"matched_s\":%s,\"p50_s\":%s,\"done\":%d,"
        "\"rss_kib\":%ld}\n",
        role.c_str(), participants, created_s, matched.c_str(), p50.c_str(), done, RssKib());
    std::fflush(stdout);
    while (!swarmtwin::ShutdownSignal::WaitFor(std::chrono::milliseconds(200))) {
    }
    return all ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-discovery-probe: %s\n", e.what());
    return 1;
  }
}
