// swarmtwin-bench-dds: the DDS benchmarks of BENCHMARKS.md, each printing a table of numbers
// measured by this run (nothing is a constant):
//   ingest   the highest rate the twin and a raw Fast DDS sink sustain (same load generator, same
//            run), and their CPU time per sample
//   ddsperf  Cyclone's ddsperf on loopback: what DDS itself carries on this machine
//   latency  write -> twin status reflects it, p50 / p99, at 1k and 10k samples/s
//   scale    8, 100, 1000 robot ids: does the twin keep up, and its memory
//   sim      simulator speed, Scenario I: in process, over DDS, over DDS with a twin
//   queries  many operator clients polling a twin of 1 and 4 shards: replies filtered to their
//            asker vs delivered to every client (the filter's baseline), same run
// Runs every process inside the namespace it is started in; it refuses to run where a network
// interface other than loopback is up (start it through tests/isolated.sh, as scripts/bench does).
// A benchmark never fails on a number: the exit code is non-zero only if a process could not run.
#include "bench_stats.hpp"
#include "services/common/command_line.hpp"
#include "services/common/error.hpp"
#include "services/dds/request_reply.hpp"
#include "services/sim/scenario.hpp"
#include "services/sim/mission.hpp"
#include "tests/support/process.hpp"

#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace swarmtwin::bench {
namespace {

namespace stest = swarmtwin::test;
namespace sdds = swarmtwin::dds;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string bin_dir{SWARMTWIN_BINARY_DIR};
  std::string source_dir{SWARMTWIN_SOURCE_DIR};
  std::set<std::string> only;
  int reps{3};
  double duration_s{5.0};
  std::string out_json;
  bool allow_host_network{false};
};

struct Paths {
  std::string twin, sim, loadgen, sink, recorder, cli, bench_history, scenario1, work;
};

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

// Interfaces other than loopback that are up in this process's network namespace (/proc/net/dev
// is per namespace; /sys/class/net is not, after unshare without a new sysfs mount). A fresh
// namespace may hold virtual devices such as ifb0, but they are down.
std::vector<std::string> UpNonLoopbackInterfaces() {
  std::vector<std::string> names;
  std::ifstream dev("/proc/net/dev");
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  for (std::string line; std::getline(dev, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    if (name == "lo") continue;
    ifreq request{};
    std::snprintf(request.ifr_name, IFNAMSIZ, "%s", name.c_str());
    const bool up = fd < 0 || ioctl(fd, SIOCGIFFLAGS, &request) != 0 || (request.ifr_flags & IFF_UP) != 0;
    if (up) names.push_back(name);
  }
  if (fd >= 0) close(fd);
  return names;
}

nlohmann::json LastJsonLine(const std::string& output) {
  std::istringstream in(output);
  std::string json_line;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == '{') json_line = line;
  }
  if (json_line.empty()) throw Error(ErrorCode::kInternal, "no JSON result in output:\n" + output);
  return nlohmann::json::parse(json_line);
}

// A receiver process (twin or raw sink) for one run; stopped with SIGTERM when destroyed.
class Receiver {
 public:
  Receiver(const Paths& p, const std::string& kind, const std::string& tag)
      : process_(Argv(p, kind), p.work + "/" + tag + "-" + kind + ".log") {}
  ~Receiver() {
    if (process_.running()) {
      process_.Signal(SIGTERM);
      process_.WaitExit(20s);
    }
  }
  int pid() const { return process_.pid(); }

 private:
  // "twin": over shared memory, as the sink (like for like); "twin-udp": the twin as it starts by
  // default, on UDP only (RELIABILITY.md, "What was found", 8).
  static std::vector<std::string> Argv(const Paths& p, const std::string& kind) {
    if (kind == "sink") return {p.sink, "--mission-id", "1"};
    std::vector<std::string> argv{p.twin, "--scenario", p.scenario1, "--mission-id", "1"};
    if (kind == "twin") argv.push_back("--shared-memory");
    return argv;
  }
  stest::ChildProcess process_;
};

// The loadgen's result; nullopt (after printing why) if it failed or printed no result. A loadgen
// that printed its result but does not exit in time (Fast DDS teardown) is killed and its result used.
std::optional<nlohmann::json> RunLoadgen(const Paths& p, const std::vector<std::string>& extra,
                                         const std::string& tag, std::chrono::milliseconds timeout) {
  std::vector<std::string> argv{p.loadgen, "--scenario", p.scenario1};
  argv.insert(argv.end(), extra.begin(), extra.end());
  stest::ChildProcess loadgen(argv, p.work + "/" + tag + "-loadgen.log");
  const auto code = loadgen.WaitExit(timeout);
  try {
    const nlohmann::json result = LastJsonLine(loadgen.Output());
    if (!code) std::fprintf(stderr, "swarmtwin-bench-dds: %s: loadgen did not exit after its result; killed\n", tag.c_str());
    return result;
  } catch (const std::exception&) {
    std::printf("  %s: swarmtwin-loadgen %s without a result; see %s/%s-loadgen.log\n", tag.c_str(),
                code ? ("exited " + std::to_string(*code)).c_str() : "timed out", p.work.c_str(), tag.c_str());
    return std::nullopt;
  }
}

double Median(std::vector<double> v) { return Percentile(std::move(v), 0.5); }

// A number of a loadgen result for a table cell; "-" for null (nothing measured).
std::string Cell(const nlohmann::json& value, const char* format = "%.0f") {
  if (value.is_null()) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, value.get<double>());
  return buffer;
}

// ---------------------------------------------------------------------------------------------
// One paced ingest run: the receiver started fresh, the loadgen at `rate` samples/s, and the
// receiver's CPU time over the run.
struct IngestRun {
  double rate{0.0};
  nlohmann::json result;  // the loadgen's; null if it failed
  double cpu_s{0.0};
  // Sustained: every sample counted, at >= 97 % of the target rate, within 0.5 s of the last write.
  bool sustained() const { return KeptUpWith(rate); }
  // The loadgen itself could not offer the rate (it shares the cores with the receiver), and the
  // receiver kept up with all it did offer. (A receiver that falls behind also slows the loadgen
  // down, through the reliable writer's full history: that is the receiver's failure.)
  bool loadgen_limited() const {
    if (result.is_null()) return false;
    const double offered = result["offered_rate"].get<double>();
    return offered < 0.97 * rate && KeptUpWith(offered);
  }
  bool KeptUpWith(double r) const {
    return !result.is_null() && result["complete"].get<bool>() &&
           result["delivered_rate"].get<double>() >= 0.97 * r && result["drain_s"].get<double>() <= 0.5;
  }
  double cpu_us_per_sample() const {
    const double n = result.is_null() ? 0.0 : result["delivered"].get<double>();
    return n > 0.0 ? 1e6 * cpu_s / n : 0.0;
  }
};

IngestRun RunIngest(const Paths& p, const std::string& kind, double rate, double duration_s, const std::string& tag) {
  IngestRun run{.rate = rate};
  Receiver receiver(p, kind, tag);
  const auto cpu0 = ReadProcessCpuSeconds(receiver.pid());
  const auto result = RunLoadgen(
      p, {"--robots", "8", "--batch", "256", "--rate", std::to_string(rate), "--duration",
          std::to_string(duration_s), "--drain-timeout", "5"},
      tag, 60s);
  const auto cpu1 = ReadProcessCpuSeconds(receiver.pid());
  if (result) run.result = *result;
  if (cpu0 && cpu1) run.cpu_s = *cpu1 - *cpu0;
  return run;
}

nlohmann::json RunJson(const std::string& kind, const IngestRun& run) {
  return {{"receiver", kind}, {"rate", run.rate}, {"sustained", run.sustained()},
          {"loadgen_limited", run.loadgen_limited()}, {"cpu_s", run.cpu_s}, {"result", run.result}};
}

void PrintIngestRun(const char* step, const std::string& kind, const IngestRun& run) {
  if (run.result.is_null()) {
    std::printf("  %-9s %-8s %12.0f %12s\n", step, kind.c_str(), run.rate, "(failed)");
    return;
  }
  const nlohmann::json& r = run.result;
  std::printf("  %-9s %-8s %12.0f %12.0f %12.0f %9.2f %10.2f %11s\n", step, kind.c_str(), run.rate,
              r["offered_rate"].get<double>(), r["delivered_rate"].get<double>(), r["drain_s"].get<double>(),
              run.cpu_us_per_sample(),
              run.sustained() ? "yes" : (run.loadgen_limited() ? "no (gen)" : "no"));
  std::fflush(stdout);
}

// The highest paced rate a receiver sustains: rates rising by sqrt(2) from 500k S/s until a run
// fails, then kBisections geometric bisections between the highest sustained and the lowest
// failed rate (3 give a resolution of sqrt(2)^(1/8), ~4 %). Every run goes into `runs`.
struct Ceiling {
  double sustained{0.0};        // highest rate sustained; 0 if none
  bool loadgen_limited{false};  // the lowest failed rate failed for the loadgen, not the receiver
};

// Runs of the ceiling search are short: ~20 of them per receiver and repetition.
constexpr double kCeilingRunS = 2.0;

Ceiling FindCeiling(const Paths& p, const std::string& kind, int rep, nlohmann::json& runs) {
  constexpr double kStart = 500e3;
  constexpr double kMax = 16e6;
  constexpr int kBisections = 3;
  Ceiling ceiling;
  double failed = 0.0;
  int step = 0;
  const auto attempt = [&](double rate) {
    const std::string label = "r" + std::to_string(rep) + "." + std::to_string(++step);
    const IngestRun run = RunIngest(p, kind, rate, kCeilingRunS, "ingest-" + label + "-" + kind);
    PrintIngestRun(label.c_str(), kind, run);
    runs.push_back(RunJson(kind, run));
    return run;
  };
  for (double rate = kStart; rate <= kMax; rate *= std::sqrt(2.0)) {
    const IngestRun run = attempt(rate);
    if (!run.sustained()) {
      failed = rate;
      ceiling.loadgen_limited = run.loadgen_limited();
      break;
    }
    ceiling.sustained = rate;
  }
  if (failed == 0.0 || ceiling.sustained == 0.0) return ceiling;
  for (int i = 0; i < kBisections; ++i) {
    const double rate = std::sqrt(ceiling.sustained * failed);
    const IngestRun run = attempt(rate);
    if (run.sustained()) {
      ceiling.sustained = rate;
    } else {
      failed = rate;
      ceiling.loadgen_limited = run.loadgen_limited();
    }
  }
  return ceiling;
}

nlohmann::json Ingest(const Paths& p, const Options& o) {
  std::printf("\n== a. ingest throughput: the highest rate the twin and a raw Fast DDS sink each sustain "
              "(loadgen: 8 robots, batches of 256, paced, %.0f s per run; %d repetitions) ==\n", kCeilingRunS, o.reps);
  std::printf("  sustained = every sample counted, at >= 97 %% of the rate, within 0.5 s of the last write; "
              "\"no (gen)\": the load generator itself fell short of the rate\n");
  std::printf("  CPU = the receiver's CPU time (all threads) per sample taken\n");
  std::printf("  load average before: %s\n", LoadAverage().c_str());
  std::printf("  %-9s %-8s %12s %12s %12s %9s %10s %11s\n", "run", "recv", "rate [S/s]", "offered", "taken",
              "drain [s]", "CPU [us/S]", "sustained");
  nlohmann::json runs = nlohmann::json::array();
  std::vector<double> sink_ceilings, twin_ceilings, udp_ceilings, ratios;
  std::vector<std::string> verdicts;
  for (int rep = 1; rep <= o.reps; ++rep) {
    const Ceiling sink = FindCeiling(p, "sink", rep, runs);
    const Ceiling twin = FindCeiling(p, "twin", rep, runs);
    const Ceiling udp = FindCeiling(p, "twin-udp", rep, runs);
    sink_ceilings.push_back(sink.sustained);
    twin_ceilings.push_back(twin.sustained);
    udp_ceilings.push_back(udp.sustained);
    if (sink.sustained > 0.0) ratios.push_back(twin.sustained / sink.sustained);
    std::printf("  rep %d: sink sustains %.0f S/s%s, twin %.0f S/s%s, twin/sink %.2f\n", rep, sink.sustained,
                sink.loadgen_limited ? " (the load generator's limit: the sink's own is higher)" : "",
                twin.sustained, twin.loadgen_limited ? " (the load generator's limit)" : "",
                sink.sustained > 0.0 ? twin.sustained / sink.sustained : 0.0);
    std::printf("  rep %d: twin on UDP only (its default) sustains %.0f S/s%s, %.2f of the twin over shared memory\n",
                rep, udp.sustained, udp.loadgen_limited ? " (the load generator's limit)" : "",
                twin.sustained > 0.0 ? udp.sustained / twin.sustained : 0.0);
    std::fflush(stdout);
  }

  // CPU per sample at one rate both sustain: the cost ratio does not depend on who else uses the
  // cores, which the ceilings above do.
  const double common = 0.5 * std::min(Median(sink_ceilings), Median(twin_ceilings));
  std::map<std::string, std::vector<double>> cpu;
  nlohmann::json cost_runs = nlohmann::json::array();
  if (common > 0.0) {
    for (int rep = 1; rep <= o.reps; ++rep) {
      for (const std::string kind : {"sink", "twin", "twin-udp"}) {
        const std::string label = "c" + std::to_string(rep);
        const IngestRun run = RunIngest(p, kind, common, o.duration_s, "ingest-" + label + "-" + kind);
        PrintIngestRun(label.c_str(), kind, run);
        cost_runs.push_back(RunJson(kind, run));
        if (run.sustained()) cpu[kind].push_back(run.cpu_us_per_sample());
      }
    }
  }
  const double sink_cost = Median(cpu["sink"]);
  const double twin_cost = Median(cpu["twin"]);
  const double udp_cost = Median(cpu["twin-udp"]);
  // Queries while ingesting: the loadgen's STATUS query every 20 ms during the runs above (one
  // persistent QueryClient, as the gateway and a dashboard use), pooled over the repetitions.
  // A failure is a query without a reply within 5 s.
  nlohmann::json query_under_load = nlohmann::json::object();
  for (const std::string kind : {"sink", "twin", "twin-udp"}) {
    std::vector<double> p50, p99, max;
    std::uint64_t count = 0, failures = 0;
    for (const auto& run : cost_runs) {
      if (run["receiver"] != kind || run["result"].is_null()) continue;
      const auto& q = run["result"]["query_rtt_ms"];
      p50.push_back(q["p50"].get<double>());
      p99.push_back(q["p99"].get<double>());
      max.push_back(q["max"].get<double>());
      count += q["count"].get<std::uint64_t>();
      failures += q["failures"].get<std::uint64_t>();
    }
    std::printf("  STATUS query round trip while the %s ingests %.0f S/s: p50 %.2f ms, p99 %.2f ms, max %.1f ms "
                "(medians over repetitions; %llu queries, %llu unanswered within 5 s)\n",
                kind.c_str(), common, Median(p50), Median(p99), max.empty() ? 0.0 : *std::max_element(max.begin(), max.end()),
                static_cast<unsigned long long>(count), static_cast<unsigned long long>(failures));
    query_under_load[kind] = {{"p50_ms", Median(p50)}, {"p99_ms", Median(p99)}, {"queries", count}, {"failures", failures}};
  }
  std::printf("  median ceiling: sink %.0f S/s, twin %.0f S/s; twin/sink %.2f (target >= 0.9); "
              "twin vs 100k S/s target: %.1fx\n",
              Median(sink_ceilings), Median(twin_ceilings), Median(ratios), Median(twin_ceilings) / 1e5);
  std::printf("  CPU per sample at %.0f S/s: sink %.3f us, twin %.3f us; sink/twin %.2f (the share of the sink's "
              "rate the twin would reach on cores of its own)\n",
              common, sink_cost, twin_cost, twin_cost > 0.0 ? sink_cost / twin_cost : 0.0);
  std::printf("  twin on UDP only (its default): median ceiling %.0f S/s, %.2f of the twin over shared memory; "
              "CPU per sample %.3f us (%.2fx the twin over shared memory)\n",
              Median(udp_ceilings), Median(twin_ceilings) > 0.0 ? Median(udp_ceilings) / Median(twin_ceilings) : 0.0,
              udp_cost, twin_cost > 0.0 ? udp_cost / twin_cost : 0.0);
  std::printf("  load average after: %s\n", LoadAverage().c_str());
  return {{"runs", runs},
          {"twin_udp_ceilings", udp_ceilings},
          {"twin_udp_cpu_us_per_sample", udp_cost},
          {"cost_runs", cost_runs},
          {"sink_ceilings", sink_ceilings},
          {"twin_ceilings", twin_ceilings},
          {"median_ratio", Median(ratios)},
          {"cost_rate", common},
          {"sink_cpu_us_per_sample", sink_cost},
          {"twin_cpu_us_per_sample", twin_cost},
          {"query_under_load", query_under_load}};
}

// ---------------------------------------------------------------------------------------------
nlohmann::json Ddsperf(const Paths& p, const Options& o) {
  const std::string ddsperf = "/usr/bin/ddsperf";
  std::printf("\n== a'. reference: Cyclone DDS ddsperf, reliable, loopback UDP, %.0f s per size ==\n", o.duration_s);
  if (!std::filesystem::exists(ddsperf)) {
    std::printf("  %s not found (package cyclonedds-tools): skipped\n", ddsperf.c_str());
    return nullptr;
  }
  setenv("CYCLONEDDS_URI", ("file://" + p.scenario1.substr(0, p.scenario1.find("/config/")) +
                            "/config/dds/cyclonedds-loopback.xml").c_str(), 1);
  // 16404 bytes is one full VibrationSampleBatch (256 samples of 64 bytes and its 20-byte header);
  // 64 bytes is one sample.
  std::printf("  %-12s %16s %18s %14s\n", "size [B]", "messages [k/s]", "samples eq. [S/s]", "lost");
  const std::regex line(R"(size (\d+) total (\d+) lost (\d+) delta (\d+) lost (\d+) rate ([0-9.]+) kS/s)");
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [size, samples_per_message] : std::vector<std::pair<int, int>>{{16404, 256}, {64, 1}}) {
    const std::string tag = "ddsperf-" + std::to_string(size);
    const std::string duration = std::to_string(static_cast<int>(o.duration_s) + 1);
    stest::ChildProcess sub({ddsperf, "-D", duration, "sub"}, p.work + "/" + tag + "-sub.log");
    const auto [code, pub_output] = stest::RunCommand(
        {ddsperf, "-D", std::to_string(static_cast<int>(o.duration_s)), "-Qminmatch:1", "-Qinitwait:10", "pub",
         "size", std::to_string(size)},
        std::chrono::seconds(static_cast<int>(o.duration_s) + 20));
    sub.WaitExit(std::chrono::seconds(static_cast<int>(o.duration_s) + 20));
    std::vector<double> rates;
    std::uint64_t lost = 0;
    const std::string text = sub.Output();
    for (auto it = std::sregex_iterator(text.begin(), text.end(), line); it != std::sregex_iterator(); ++it) {
      rates.push_back(std::stod((*it)[6]));
      lost = std::stoull((*it)[3]);
    }
    if (!rates.empty()) rates.erase(rates.begin());  // the first second includes discovery
    if (code != 0 || rates.empty()) {
      std::printf("  %-12d ddsperf gave no rate (pub exit %d); see %s/%s-sub.log\n", size, code, p.work.c_str(), tag.c_str());
      continue;
    }
    const double kmsg = Median(rates);
    std::printf("  %-12d %16.1f %18.0f %14llu\n", size, kmsg, kmsg * 1000.0 * samples_per_message,
                static_cast<unsigned long long>(lost));
    out.push_back({{"size", size}, {"median_kmsg_per_s", kmsg}, {"per_second_kmsg", rates}, {"lost", lost}});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
nlohmann::json Latency(const Paths& p, const Options& o) {
  std::printf("\n== b. latency: write -> receiver's samples_accepted includes it (8 robots, batches of 10, "
              "a probe every 10 ms, %.0f s) ==\n", o.duration_s);
  std::printf("  by query: the next STATUS reply that counts the probed batch (includes the reply's way back);\n"
              "  by topic: the twin's swarmtwin/twin/status sample that counts it (published at most 2 ms after a change)\n");
  std::printf("  %-10s %-9s %8s %12s %12s %12s %12s %12s\n", "rate [S/s]", "receiver", "probes", "query p50",
              "query p99", "topic p50", "topic p99", "RTT p50");
  nlohmann::json out = nlohmann::json::array();
  for (const int rate : {1000, 10000}) {
    for (const std::string kind : {"sink", "twin"}) {
      const std::string tag = "latency-" + std::to_string(rate) + "-" + kind;
      Receiver receiver(p, kind, tag);
      const auto result = RunLoadgen(
          p, {"--robots", "8", "--batch", "10", "--rate", std::to_string(rate), "--duration",
              std::to_string(o.duration_s), "--probe-ms", "10", "--monitor-ms", "100", "--drain-timeout", "10"},
          tag, 60s);
      if (!result) continue;
      const nlohmann::json& r = *result;
      const auto& q = r["latency_query_ms"];
      const auto& t = r["latency_status_topic_ms"];
      const bool topic = t["count"].get<int>() > 0;
      char topic50[32] = "-", topic99[32] = "-";
      if (topic) {
        std::snprintf(topic50, sizeof topic50, "%.2f ms", t["p50"].get<double>());
        std::snprintf(topic99, sizeof topic99, "%.2f ms", t["p99"].get<double>());
      }
      std::printf("  %-10d %-9s %8d %9.3f ms %9.3f ms %12s %12s %9.3f ms\n", rate, kind.c_str(), q["count"].get<int>(),
                  q["p50"].get<double>(), q["p99"].get<double>(), topic50, topic99,
                  r["query_rtt_ms"]["p50"].get<double>());
      std::fflush(stdout);
      out.push_back({{"rate", rate}, {"receiver", kind}, {"result", r}});
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
nlohmann::json Scale(const Paths& p, const Options& o) {
  const double duration = std::max(o.duration_s, 6.0);
  std::printf("\n== c. scale: robot ids at 20000 samples/s in batches of 10, %.0f s, twin vs raw sink ==\n", duration);
  std::printf("  backlog = samples written - samples the receiver counted, from status queries every 100 ms\n");
  std::printf("  %-7s %-9s %12s %12s %12s %12s %10s %10s %10s\n", "robots", "receiver", "taken [S/s]",
              "backlog 1st", "backlog 2nd", "at end", "drain [s]", "RSS [MiB]", "HWM [MiB]");
  nlohmann::json out = nlohmann::json::array();
  for (const int robots : {8, 100, 1000}) {
    for (const std::string kind : {"sink", "twin"}) {
      const std::string tag = "scale-" + std::to_string(robots) + "-" + kind;
      Receiver receiver(p, kind, tag);
      const auto result = RunLoadgen(
          p, {"--robots", std::to_string(robots), "--batch", "10", "--rate", "20000", "--duration",
              std::to_string(duration), "--monitor-ms", "100", "--drain-timeout", "20"},
          tag, 60s);
      if (!result) continue;
      const nlohmann::json& r = *result;
      const auto memory = ReadProcessMemory(receiver.pid()).value_or(ProcessMemory{});
      std::printf("  %-7d %-9s %12.0f %12s %12s %12.0f %10.2f %10.1f %10.1f\n", robots, kind.c_str(),
                  r["delivered_rate"].get<double>(), Cell(r["backlog_first_half_mean"]).c_str(),
                  Cell(r["backlog_second_half_mean"]).c_str(), r["backlog_at_publish_end"].get<double>(),
                  r["drain_s"].get<double>(), memory.vm_rss_mib, memory.vm_hwm_mib);
      std::fflush(stdout);
      out.push_back({{"robots", robots}, {"receiver", kind}, {"result", r},
                     {"vm_rss_mib", memory.vm_rss_mib}, {"vm_hwm_mib", memory.vm_hwm_mib}});
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
std::optional<double> SimFactor(const std::string& output) {
  const std::regex factor(R"(finished at t = ([0-9.]+) s .*, ([0-9.]+) s wall, ([0-9.]+)x real time)");
  std::smatch m;
  if (!std::regex_search(output, m, factor)) return std::nullopt;
  return std::stod(m[3]);
}

nlohmann::json SimSpeed(const Paths& p, const Options& o) {
  std::printf("\n== d. simulator speed: Scenario I, 8 robots, seed 1, simulated s per wall s (%d repetitions) ==\n", o.reps);
  const Scenario scenario = LoadScenarioFile(p.scenario1);
  std::vector<double> in_process, dds, dds_twin;
  for (int rep = 1; rep <= o.reps; ++rep) {
    {
      const auto surface = BuildSurface(scenario.site);
      const auto field = BuildField(scenario, *surface);
      const auto start = Clock::now();
      Mission mission(*surface, *field, scenario.config);
      const MissionResult result = mission.Run();
      in_process.push_back(result.end_time_s / std::chrono::duration<double>(Clock::now() - start).count());
    }
    for (const bool with_twin : {false, true}) {
      const std::string tag = "sim-" + std::to_string(rep) + (with_twin ? "-twin" : "-alone");
      std::optional<Receiver> twin;
      std::vector<std::string> argv{p.sim, "--scenario", p.scenario1, "--seed", "1", "--progress-every", "1e9"};
      if (with_twin) {
        twin.emplace(p, "twin", tag);
        argv.insert(argv.end(), {"--wait-for-twin", "30"});
      }
      const auto [code, output] = stest::RunCommand(argv, 300s);
      const auto factor = SimFactor(output);
      if (code != 0 || !factor) throw Error(ErrorCode::kInternal, "swarmtwin-sim (" + tag + ") failed: " + output);
      (with_twin ? dds_twin : dds).push_back(*factor);
    }
  }
  const double base = Median(in_process);
  std::printf("  %-32s %12s %12s %12s %14s\n", "mode", "median [x]", "min [x]", "max [x]", "vs in process");
  const auto row = [&](const char* name, const std::vector<double>& v) {
    std::printf("  %-32s %12.0f %12.0f %12.0f %14.2f\n", name, Median(v), *std::min_element(v.begin(), v.end()),
                *std::max_element(v.begin(), v.end()), Median(v) / base);
  };
  row("in process (no DDS)", in_process);
  row("over DDS, no twin", dds);
  row("over DDS, with twin (target 500x)", dds_twin);
  std::fflush(stdout);
  return {{"in_process", in_process}, {"dds", dds}, {"dds_with_twin", dds_twin}};
}

// ---------------------------------------------------------------------------------------------
// Query clients of one process (each its own participant, as separate operator programs are)
// polling STATUS of every shard of a twin.
struct QueryRun {
  std::vector<double> rtt_ms;
  std::uint64_t failed{0};         // no complete reply within 5 s
  std::uint64_t others_replies{0};  // replies that reached a client but were another's
  double twin_cpu_s{0.0};          // all shards' CPU time during the polling
};

QueryRun RunQueries(const Paths& p, int shards, int clients, sdds::ReplyDelivery delivery, double duration_s,
                    const std::string& tag) {
  std::vector<std::unique_ptr<stest::ChildProcess>> twins;
  for (int k = 0; k < shards; ++k) {
    twins.push_back(std::make_unique<stest::ChildProcess>(
        std::vector<std::string>{p.twin, "--scenario", p.scenario1, "--mission-id", "1", "--shard",
                                 std::to_string(k) + "/" + std::to_string(shards)},
        p.work + "/" + tag + "-shard" + std::to_string(k) + ".log"));
  }
  std::vector<std::unique_ptr<sdds::Participant>> participants;
  std::vector<std::unique_ptr<sdds::QueryClient>> pollers;
  for (int c = 0; c < clients; ++c) {
    participants.push_back(std::make_unique<sdds::Participant>(sdds::ParticipantOptions{.name = "swarmtwin-bench query client"}));
    pollers.push_back(std::make_unique<sdds::QueryClient>(*participants.back(), 0, delivery));
  }
  msg::QueryRequest status;
  status.kind(msg::QUERY_KIND_STATUS);
  // Ready: every client has every shard's reply.
  for (auto& client : pollers) {
    const bool ready = stest::WaitUntil([&] {
      try {
        return client->RequestAllShards(status, 2s).size() == static_cast<std::size_t>(shards);
      } catch (const Error&) {
        return false;
      }
    }, 60s);
    if (!ready) throw Error(ErrorCode::kTimeout, tag + ": a query client got no reply of all " + std::to_string(shards) + " shards in 60 s");
  }
  const auto twin_cpu = [&] {
    double sum = 0.0;
    for (const auto& twin : twins) sum += ReadProcessCpuSeconds(twin->pid()).value_or(0.0);
    return sum;
  };
  std::vector<std::uint64_t> ignored0;
  for (const auto& client : pollers) ignored0.push_back(client->ignored_replies());
  const double cpu0 = twin_cpu();
  std::mutex mutex;
  QueryRun run;
  const auto end = Clock::now() + std::chrono::milliseconds(static_cast<std::int64_t>(duration_s * 1000));
  std::vector<std::thread> threads;
  for (auto& client : pollers) {
    threads.emplace_back([&, poller = client.get()] {
      for (auto next = Clock::now(); next < end; next += 20ms) {
        std::this_thread::sleep_until(next);
        const auto start = Clock::now();
        try {
          poller->RequestAllShards(status, 5s);
          std::lock_guard lock(mutex);
          run.rtt_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        } catch (const Error&) {
          std::lock_guard lock(mutex);
          ++run.failed;
        }
        next = std::max(next, Clock::now() - 20ms);  // a slow reply delays the next query, never a burst
      }
    });
  }
  for (auto& thread : threads) thread.join();
  run.twin_cpu_s = twin_cpu() - cpu0;
  for (std::size_t c = 0; c < pollers.size(); ++c) run.others_replies += pollers[c]->ignored_replies() - ignored0[c];
  for (auto& twin : twins) {
    twin->Signal(SIGTERM);
    twin->WaitExit(20s);
  }
  return run;
}

nlohmann::json Queries(const Paths& p, const Options& o) {
  std::printf("\n== f. queries: N clients, each asking every shard for STATUS every 20 ms (one at a time), %.0f s;\n"
              "     replies taken by their asker only (each client's reader filters them as they arrive) vs by every client, same run ==\n",
              o.duration_s);
  std::printf("  %-7s %-8s %-9s %9s %12s %12s %8s %16s %14s\n", "shards", "clients", "replies", "queries",
              "RTT p50", "RTT p99", "failed", "others'/query", "twin CPU [s]");
  nlohmann::json out = nlohmann::json::array();
  for (const int shards : {1, 4}) {
    for (const int clients : {4, 16, 32}) {
      for (const auto delivery : {sdds::ReplyDelivery::kEveryReply, sdds::ReplyDelivery::kToAsker}) {
        const std::string mode = delivery == sdds::ReplyDelivery::kToAsker ? "asker" : "every";
        const std::string tag = "queries-" + std::to_string(shards) + "-" + std::to_string(clients) + "-" + mode;
        const QueryRun r = RunQueries(p, shards, clients, delivery, o.duration_s, tag);
        const double queries = static_cast<double>(r.rtt_ms.size());
        std::printf("  %-7d %-8d %-9s %9zu %9.2f ms %9.2f ms %8llu %16.1f %14.2f\n", shards, clients, mode.c_str(),
                    r.rtt_ms.size(), Percentile(r.rtt_ms, 0.5), Percentile(r.rtt_ms, 0.99),
                    static_cast<unsigned long long>(r.failed), queries > 0 ? r.others_replies / queries : 0.0,
                    r.twin_cpu_s);
        std::fflush(stdout);
        out.push_back({{"shards", shards}, {"clients", clients}, {"replies", mode}, {"queries", r.rtt_ms.size()},
                       {"rtt_p50_ms", Percentile(r.rtt_ms, 0.5)}, {"rtt_p99_ms", Percentile(r.rtt_ms, 0.99)},
                       {"failed", r.failed}, {"others_replies", r.others_replies}, {"twin_cpu_s", r.twin_cpu_s}});
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// h. Mission history: the recorder beside the raw sink under the ingest benchmark's load, then the
// recording read back (swarmtwin-bench-history) and replayed over DDS into a fresh twin.
std::optional<std::uint64_t> PeakRssKib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6));
  }
  return std::nullopt;
}

nlohmann::json History(const Paths& p, const Options& o) {
  // The rate of a.'s CPU comparison, for long enough to make a 10^7-sample mission.
  constexpr double kRate = 1189207;
  constexpr double kSamples = 1e7;
  const double duration_s = kSamples / kRate;
  std::printf("\n== h. mission history: swarmtwin-recorder beside the raw sink, loadgen 8 robots x 256-sample batches "
              "at %.0f S/s for %.1f s (%.0e samples); read back; replayed over DDS; %d repetitions ==\n",
              kRate, duration_s, kSamples, o.reps);
  std::printf("  %-4s %10s %10s %6s %11s %11s %8s %8s %12s %9s %12s %10s %10s\n", "rep", "sent", "recorded", "lost",
              "rec [us/S]", "sink [us/S]", "RSS MiB", "B/S disk", "offline S/s", "seek [s]", "DDS replay", "at T [s]",
              "at T file");
  nlohmann::json runs = nlohmann::json::array();
  for (int rep = 1; rep <= o.reps; ++rep) {
    const std::string tag = "history-r" + std::to_string(rep);
    const std::string file = p.work + "/" + tag + ".mcap";
    nlohmann::json run{{"rep", rep}};
    {
      Receiver sink(p, "sink", tag);
      stest::ChildProcess recorder({p.recorder, "--out", file, "--mission-id", "1"}, p.work + "/" + tag + "-recorder.log");
      stest::WaitUntil([&] { return recorder.Output().find("recording") != std::string::npos; }, 10s);
      std::this_thread::sleep_for(1s);  // its readers match the loadgen's writers as the sink's do
      const auto rec0 = ReadProcessCpuSeconds(recorder.pid());
      const auto sink0 = ReadProcessCpuSeconds(sink.pid());
      const auto result = RunLoadgen(p, {"--robots", "8", "--batch", "256", "--rate", std::to_string(kRate),
                                         "--duration", std::to_string(duration_s), "--drain-timeout", "10"},
                                     tag, 120s);
      std::this_thread::sleep_for(2s);  // the recorder's queue drains, its last chunk closes
      const auto rec1 = ReadProcessCpuSeconds(recorder.pid());
      const auto sink1 = ReadProcessCpuSeconds(sink.pid());
      run["recorder_peak_rss_kib"] = PeakRssKib(recorder.pid()).value_or(0);
      recorder.Signal(SIGTERM);
      recorder.WaitExit(60s);
      run["recorder_summary"] = recorder.Output();
      if (result) run["loadgen"] = *result;
      if (rec0 && rec1) run["recorder_cpu_s"] = *rec1 - *rec0;
      if (sink0 && sink1) run["sink_cpu_s"] = *sink1 - *sink0;
    }
    const auto [code, output] = stest::RunCommand(
        {p.bench_history, file, "--scenario", p.scenario1, "--seek-interval", "1", "--points", "5"}, 600s);
    try {
      run["read_back"] = LastJsonLine(output);
    } catch (const std::exception&) {
      std::printf("  %s: swarmtwin-bench-history exited %d: %s\n", tag.c_str(), code, output.c_str());
      runs.push_back(run);
      continue;
    }
    {
      Receiver twin(p, "twin-udp", tag + "-replay");
      const auto [replay_code, replay_output] =
          stest::RunCommand({p.cli, "replay", file, "--max-rate", "--json", "--timeout", "60"}, 600s);
      try {
        run["dds_replay"] = LastJsonLine(replay_output);
      } catch (const std::exception&) {
        std::printf("  %s: swarmtwin replay exited %d: %s\n", tag.c_str(), replay_code, replay_output.c_str());
      }
    }
    const auto& back = run["read_back"];
    const double sent = run.contains("loadgen") ? run["loadgen"]["sent_samples"].get<double>() : 0.0;
    const double recorded = back["samples"].get<double>();
    const double sink_delivered = run.contains("loadgen") ? run["loadgen"]["delivered"].get<double>() : 0.0;
    double at_max = 0.0;
    double at_file_max = 0.0;
    for (const auto& a : back["at"]) {
      at_max = std::max(at_max, a["s"].get<double>());
      at_file_max = std::max(at_file_max, a["from_seek_file_s"].get<double>());
    }
    const double replay_s = run.contains("dds_replay") ? run["dds_replay"]["seconds"].get<double>() : 0.0;
    std::printf("  %-4d %10.0f %10.0f %6.0f %11.3f %11.3f %8.1f %8.2f %12.0f %9.2f %12.0f %10.3f %10.3f\n", rep, sent,
                recorded, sent - recorded,
                recorded > 0 ? 1e6 * run.value("recorder_cpu_s", 0.0) / recorded : 0.0,
                sink_delivered > 0 ? 1e6 * run.value("sink_cpu_s", 0.0) / sink_delivered : 0.0,
                run["recorder_peak_rss_kib"].get<double>() / 1024.0, back["bytes_per_sample"].get<double>(),
                back["replay_samples_per_s"].get<double>(), back["seek_build_s"].get<double>(),
                replay_s > 0 ? recorded / replay_s : 0.0, at_max, at_file_max);
    std::filesystem::remove(file);
    std::filesystem::remove(file + ".seek");
    runs.push_back(run);
  }
  std::printf("  (rec, sink: CPU per sample of the recorder and of the raw sink in the same run; B/S disk: file bytes per\n"
              "   recorded sample; offline: MissionHistory::Replay; seek: building the seek points, 1 s apart; DDS replay:\n"
              "   swarmtwin replay --max-rate into a fresh twin, samples/s until every reader acknowledged; at T: the\n"
              "   slowest of 5 MissionHistory::At(T) across the mission, seek points in memory / loaded from the file)\n");
  return runs;
}

int Run(const Options& o) {
  const auto interfaces = UpNonLoopbackInterfaces();
  if (!interfaces.empty() && !o.allow_host_network) {
    std::fprintf(stderr,
                 "swarmtwin-bench-dds: network interface %s is up besides lo: run me inside a private network "
                 "namespace (tests/isolated.sh), as scripts/bench does\n",
                 interfaces.front().c_str());
    return 2;
  }
  Paths p;
  p.twin = o.bin_dir + "/twin/service/swarmtwin-twin";
  p.sim = o.bin_dir + "/services/sim/swarmtwin-sim";
  p.loadgen = o.bin_dir + "/tests/bench/swarmtwin-loadgen";
  p.sink = o.bin_dir + "/tests/bench/swarmtwin-raw-sink";
  p.recorder = o.bin_dir + "/clients/recorder/swarmtwin-recorder";
  p.cli = o.bin_dir + "/clients/cli/swarmtwin";
  p.bench_history = o.bin_dir + "/tests/bench/swarmtwin-bench-history";
  p.scenario1 = o.source_dir + "/config/scenarios/scenario-1.json";
  p.work = stest::MakeTempDir("swarmtwin-bench");
  for (const std::string& exe : {p.twin, p.sim, p.loadgen, p.sink, p.recorder, p.cli, p.bench_history}) {
    if (!std::filesystem::exists(exe)) {
      std::fprintf(stderr, "swarmtwin-bench-dds: %s is not built\n", exe.c_str());
      return 2;
    }
  }
  std::printf("swarmtwin-bench-dds: %u hardware threads, load average %s, logs in %s\n",
              std::thread::hardware_concurrency(), LoadAverage().c_str(), p.work.c_str());
  const auto want = [&](const char* name) { return o.only.empty() || o.only.count(name) > 0; };
  nlohmann::json out;
  if (want("ingest")) out["ingest"] = Ingest(p, o);
  if (want("ddsperf")) out["ddsperf"] = Ddsperf(p, o);
  if (want("latency")) out["latency"] = Latency(p, o);
  if (want("scale")) out["scale"] = Scale(p, o);
  if (want("sim")) out["sim"] = SimSpeed(p, o);
  if (want("queries")) out["queries"] = Queries(p, o);
  if (want("history")) out["history"] = History(p, o);
  if (!o.out_json.empty()) std::ofstream(o.out_json) << out.dump(1) << "\n";
  return 0;
}

}  // namespace
}  // namespace swarmtwin::bench

int main(int argc, char** argv) {
  swarmtwin::bench::Options o;
  CLI::App app{"swarmtwin-bench-dds: DDS benchmarks (ingest, ddsperf, latency, scale, sim, queries, history); prints tables"};
  std::vector<std::string> only;
  app.add_option("--only", only, "benchmarks to run: ingest ddsperf latency scale sim queries history (default: all)")
      ->check(CLI::IsMember({"ingest", "ddsperf", "latency", "scale", "sim", "queries", "history"}));
  app.add_option("--reps", o.reps, "repetitions of ingest and sim")->check(CLI::Range(1, 20))->capture_default_str();
  app.add_option("--duration", o.duration_s, "seconds of load per run")->check(CLI::Range(1.0, 60.0))->capture_default_str();
  app.add_option("--bin-dir", o.bin_dir, "build folder")->capture_default_str();
  app.add_option("--json", o.out_json, "also write every measurement to this JSON file");
  app.add_flag("--allow-host-network", o.allow_host_network,
               "run even though a non-loopback interface exists (the profiles are loopback-only)");
  if (const auto code = swarmtwin::ParseCommandLine(app, argc, argv)) return *code;
  o.only.insert(only.begin(), only.end());
  try {
    return swarmtwin::bench::Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-bench-dds: %s\n", e.what());
    return 1;
  }
}
