// swarmtwin-loadgen: a load generator for the twin's ingest benchmarks (BENCHMARKS.md). It plays
// many robots at once: one DataWriter per topic (as swarmtwin-sim does) publishes, round robin over
// the robot ids, VibrationSampleBatch messages of valid samples (seeded random walks in 5 cm steps
// on the scenario's surface, clear of obstacles, amplitudes from the scenario's field) at a target
// rate or as fast as it can, for a bounded time, plus one RobotState per robot and second. Any
// receiver that answers the STATUS query with samples_accepted (swarmtwin-twin, swarmtwin-raw-sink)
// is measured the same way: a monitor thread queries the status every --monitor-ms, and optional
// latency probes time a write until the receiver's count includes it (by query, and by the
// receiver's status topic where it publishes one). Several load generators may feed one twin
// (one per host of the multi-host bed): each is then told the total they send together
// (--expect-total), is done when the twin's count reaches it, and sends no probes (a count that
// others raise too cannot time a write). Prints one JSON object on stdout.
#include "bench_stats.hpp"
#include "services/common/command_line.hpp"
#include "services/common/error.hpp"
#include "services/dds/endpoint.hpp"
#include "services/dds/request_reply.hpp"
#include "services/sim/scenario.hpp"
#include "services/wire/robot_wire.hpp"
#include "services/world/inchworm_body.hpp"
#include "services/sim/mission.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>

namespace swarmtwin::bench {
namespace {

using Clock = std::chrono::steady_clock;
namespace sdds = swarmtwin::dds;

struct Options {
  std::string scenario_path;
  int robots{8};
  std::uint32_t robot_id_base{1};
  double rate{0.0};  // samples/s over all robots; 0: as fast as possible
  double duration_s{5.0};
  int batch{256};
  std::uint32_t mission_id{1};
  std::uint64_t seed{1};
  double wait_s{30.0};
  int monitor_ms{20};
  double drain_timeout_s{30.0};
  int probe_ms{0};  // 0: no latency probes
  double state_hz{1.0};
  std::uint64_t samples_per_robot{0};  // 0: publish for duration_s; else exactly this many each
  double ack_timeout_s{0.0};           // > 0: before exiting, wait this long for every reader's acks
  int readers{1};                      // sample readers to match before the first write (every shard)
  std::uint64_t expect_total{0};       // > 0: done when the receiver's own count reaches this
};

// Positions each robot cycles through: a 1024-step walk is 51 m of track, plenty to spread
// samples over the patch, and small enough (64 kB per robot) for 1000 robots.
constexpr std::size_t kRingSteps = 1024;
constexpr double kStepM = 0.05;       // the paper's inchworm step
constexpr double kMaxTurnRad = 0.8;   // and its steering limit
constexpr double kClearanceM = 0.02;  // BodyParams::clearance_m

std::vector<msg::VibrationSample> Walk(const Surface& surface, const VibrationField& field,
                                       std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, surface.u_length_m());
  std::uniform_real_distribution<double> v(0.0, surface.v_length_m());
  std::uniform_real_distribution<double> turn(-kMaxTurnRad, kMaxTurnRad);
  std::uniform_real_distribution<double> heading0(-std::numbers::pi, std::numbers::pi);
  Uv uv(u(rng), v(rng));
  while (!BodyFits(surface, uv, kClearanceM)) uv = Uv(u(rng), v(rng));
  double heading = heading0(rng);
  std::vector<msg::VibrationSample> ring;
  for (std::size_t i = 0; i < kRingSteps; ++i) {
    msg::VibrationSample s;
    const Eigen::Vector3d p_W = surface.PointAt(uv);
    s.p_W().x(p_W.x());
    s.p_W().y(p_W.y());
    s.p_W().z(p_W.z());
    s.uv().u_m(uv.x());
    s.uv().v_m(uv.y());
    s.amplitude_mps2(field.AmplitudeAt(uv));
    ring.push_back(s);
    heading += turn(rng);
    for (int attempt = 0; attempt < 16; ++attempt) {
      const Uv next = surface.Normalize(uv + kStepM * Uv(std::cos(heading), std::sin(heading)));
      if (BodyFits(surface, next, kClearanceM)) {
        uv = next;
        break;
      }
      heading += std::numbers::pi / 2.0 + turn(rng);
    }
  }
  return ring;
}

struct Probe {
  Clock::time_point written;
  std::uint64_t target{0};  // accepted count that includes the probed batch
};

// Pending probes resolved by a growing counter; thread-safe.
class ProbeSet {
 public:
  void Add(const Probe& p) {
    std::lock_guard lock(mutex_);
    pending_.push_back(p);
  }
  void Resolve(std::uint64_t accepted, Clock::time_point at) {
    std::lock_guard lock(mutex_);
    while (!pending_.empty() && pending_.front().target <= accepted) {
      latencies_ms_.push_back(std::chrono::duration<double, std::milli>(at - pending_.front().written).count());
      pending_.pop_front();
    }
  }
  bool pending() const {
    std::lock_guard lock(mutex_);
    return !pending_.empty();
  }
  nlohmann::json Json() const {
    std::lock_guard lock(mutex_);
    return {{"count", latencies_ms_.size()},
            {"unresolved", pending_.size()},
            {"p50", Percentile(latencies_ms_, 0.50)},
            {"p90", Percentile(latencies_ms_, 0.90)},
            {"p99", Percentile(latencies_ms_, 0.99)},
            {"max", Percentile(latencies_ms_, 1.0)}};
  }

 private:
  mutable std::mutex mutex_;
  std::deque<Probe> pending_;
  std::vector<double> latencies_ms_;
};

struct MonitorPoint {
  double t_s{0.0};           // since the first write
  std::uint64_t sent{0};     // samples written when the reply arrived
  std::uint64_t accepted{0}; // receiver's count minus its count at the start
};

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

int Run(const Options& o) {
  const Scenario scenario = LoadScenarioFile(o.scenario_path);
  const auto surface = BuildSurface(scenario.site);
  const auto field = BuildField(scenario, *surface);
  std::vector<std::vector<msg::VibrationSample>> rings;
  for (int r = 0; r < o.robots; ++r) {
    std::mt19937_64 rng(DeriveSeed(o.seed, static_cast<std::uint64_t>(r + 1), 77));
    rings.push_back(Walk(*surface, *field, rng));
  }

  const Clock::time_point created = Clock::now();
  sdds::Participant participant(sdds::ParticipantOptions{.name = "swarmtwin-loadgen"});
  sdds::Writer<msg::VibrationSampleBatch> sample_writer(participant);
  sdds::Writer<msg::RobotState> state_writer(participant);
  // With DDS Security a robot's identity may not query: the queries and the status go through a
  // participant of the PKI's operator-1.
  std::unique_ptr<sdds::Participant> operator_participant;
  if (participant.secure()) {
    operator_participant = std::make_unique<sdds::Participant>(
        sdds::ParticipantOptions{.name = "swarmtwin-loadgen operator", .identity = "operator-1"});
  }
  sdds::Participant& queries = operator_participant ? *operator_participant : participant;
  sdds::QueryClient client(queries);
  ProbeSet query_probes;
  ProbeSet status_probes;
  std::atomic<std::uint64_t> accepted0{0};
  std::atomic<bool> started{false};
  // Of a twin sharded by region, a sample is in the merged view once every shard counted it:
  // the smallest count of the latest status of each shard.
  std::mutex shard_mutex;
  std::map<std::uint16_t, std::uint64_t> shard_accepted;
  sdds::Reader<msg::MissionStatus> status_reader(queries, [&](const msg::MissionStatus& s, const auto&) {
    if (!started || s.mission_id() != o.mission_id) return;
    std::lock_guard lock(shard_mutex);
    shard_accepted[s.shard_index()] = s.samples_accepted();
    if (shard_accepted.size() < std::max<std::size_t>(1, s.shard_count())) return;
    std::uint64_t total = std::numeric_limits<std::uint64_t>::max();
    for (const auto& [shard, accepted] : shard_accepted) total = std::min(total, accepted);
    status_probes.Resolve(total >= accepted0 ? total - accepted0 : 0, Clock::now());
  });

  const auto wait = std::chrono::milliseconds(static_cast<std::int64_t>(o.wait_s * 1000));
  if (!sample_writer.WaitForMatch(static_cast<std::size_t>(o.readers), wait)) {
    throw Error(ErrorCode::kTimeout, "fewer than " + std::to_string(o.readers) +
                                         " readers of swarmtwin/robot/samples matched within " +
                                         std::to_string(o.wait_s) + " s");
  }
  const double match_s = Seconds(Clock::now() - created);  // discovery: participant -> every reader
  // Samples taken by the twin; of a twin sharded by region, by every shard (each takes every
  // sample), so by the slowest.
  const auto status = [&](std::chrono::milliseconds timeout) {
    msg::QueryRequest request;
    request.kind(msg::QUERY_KIND_STATUS);
    std::uint64_t taken = std::numeric_limits<std::uint64_t>::max();
    for (const auto& replies : client.RequestAllShards(request, timeout)) {
      if (replies.front().error_code() != 0) {
        throw Error(ErrorCode::kInternal, "STATUS query failed: " + replies.front().error_msg().to_string());
      }
      taken = std::min(taken, replies.front().status().samples_accepted());
    }
    return taken;
  };
  // With --expect-total the count is absolute: the others' samples are in it too.
  accepted0 = o.expect_total > 0 ? 0 : status(wait);
  started = true;

  std::atomic<std::uint64_t> sent{0};
  std::atomic<bool> publishing{true};
  std::atomic<bool> stop_monitor{false};
  std::mutex monitor_mutex;
  std::condition_variable monitor_cv;
  std::vector<MonitorPoint> points;
  std::vector<double> rtt_ms;
  std::uint64_t query_failures = 0;  // no reply within 5 s, or an error reply: not in rtt_ms
  std::uint64_t last_accepted = 0;
  std::fprintf(stderr, "swarmtwin-loadgen: publishing\n");
  std::fflush(stderr);
  const Clock::time_point t0 = Clock::now();
  Clock::time_point last_change = t0;
  const auto period = std::chrono::milliseconds(o.monitor_ms);

  std::thread monitor([&] {
    while (!stop_monitor) {
      {
        std::unique_lock lock(monitor_mutex);
        monitor_cv.wait_for(lock, period, [&] { return stop_monitor.load() || query_probes.pending(); });
      }
      if (stop_monitor) break;
      const auto request_at = Clock::now();
      std::uint64_t total = 0;
      try {
        total = status(std::chrono::seconds(5));
      } catch (const Error& e) {
        std::fprintf(stderr, "swarmtwin-loadgen: %s\n", e.what());
        std::lock_guard lock(monitor_mutex);
        ++query_failures;
        continue;
      }
      const auto reply_at = Clock::now();
      const std::uint64_t accepted = total >= accepted0 ? total - accepted0 : 0;
      query_probes.Resolve(accepted, reply_at);
      std::lock_guard lock(monitor_mutex);
      rtt_ms.push_back(std::chrono::duration<double, std::milli>(reply_at - request_at).count());
      // Samples written by the time the reply arrived: the backlog is an upper bound (samples
      // written while the query was in flight count as not yet taken).
      points.push_back({Seconds(reply_at - t0), sent.load(), accepted});
      if (accepted != last_accepted || points.size() == 1) {
        last_accepted = accepted;
        last_change = reply_at;
      }
      monitor_cv.notify_all();
    }
  });

  // Publish.
  const wire::WireContext ctx{surface.get(), o.mission_id};
  std::vector<std::uint64_t> sample_seq(static_cast<std::size_t>(o.robots), 0);
  std::vector<std::uint64_t> batch_seq(static_cast<std::size_t>(o.robots), 0);
  std::vector<std::uint64_t> state_seq(static_cast<std::size_t>(o.robots), 0);
  std::vector<std::uint64_t> robot_sent(static_cast<std::size_t>(o.robots), 0);
  msg::VibrationSampleBatch batch;
  batch.mission_id(o.mission_id);
  batch.samples().resize(static_cast<std::size_t>(o.batch));
  const auto deadline =
      o.samples_per_robot > 0
          ? Clock::time_point::max()
          : t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  const std::uint64_t batch_limit =
      o.samples_per_robot > 0 ? o.samples_per_robot / static_cast<std::uint64_t>(o.batch) *
                                    static_cast<std::uint64_t>(o.robots)
                              : std::numeric_limits<std::uint64_t>::max();
  const auto probe_period = std::chrono::milliseconds(o.probe_ms);
  auto next_probe = t0;
  auto next_states = t0;
  std::uint64_t batches = 0;
  std::uint64_t states = 0;
  for (std::uint64_t k = 0; k < batch_limit; ++k) {
    if (o.rate > 0.0) {
      const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(static_cast<double>(k) * o.batch / o.rate));
      if (due >= deadline) break;
      std::this_thread::sleep_until(due);
    }
    auto now = Clock::now();
    if (now >= deadline) break;
    const double time_s = Seconds(now - t0);
    if (now >= next_states) {
      for (int r = 0; r < o.robots; ++r) {
        PeerState state;
        state.robot_id = RobotId(o.robot_id_base + static_cast<std::uint32_t>(r));
        state.seq = state_seq[static_cast<std::size_t>(r)]++;
        state.mission_time_s = time_s;
        const auto& here = rings[static_cast<std::size_t>(r)][sample_seq[static_cast<std::size_t>(r)] % kRingSteps];
        state.uv_S = Uv(here.uv().u_m(), here.uv().v_m());
        state.seconds_in_state[0] = time_s;
        state_writer.Write(wire::ToMsg(state, robot_sent[static_cast<std::size_t>(r)], ctx));
        ++states;
      }
      next_states += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.state_hz));
    }
    const auto r = static_cast<std::size_t>(k % static_cast<std::uint64_t>(o.robots));
    batch.robot_id(o.robot_id_base + static_cast<std::uint32_t>(r));
    batch.batch_seq(batch_seq[r]++);
    for (auto& s : batch.samples()) {
      const std::uint64_t seq = sample_seq[r]++;
      s = rings[r][seq % kRingSteps];
      s.seq(seq);
      s.mission_time_s(time_s);
    }
    const auto written = Clock::now();
    sample_writer.Write(batch);
    robot_sent[r] += static_cast<std::uint64_t>(o.batch);
    const std::uint64_t total_sent = sent += static_cast<std::uint64_t>(o.batch);
    ++batches;
    if (o.probe_ms > 0 && written >= next_probe) {
      query_probes.Add({written, total_sent});
      status_probes.Add({written, total_sent});
      next_probe += probe_period;
      monitor_cv.notify_all();
    }
  }
  const auto publish_end = Clock::now();
  publishing = false;

  const auto target = [&] { return o.expect_total > 0 ? o.expect_total : sent.load(); };
  // Drain: until the receiver counted every sample, or its count stalled for kStall (samples were
  // lost), or the drain timeout.
  constexpr auto kStall = std::chrono::seconds(3);
  const auto drain_deadline = publish_end + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(o.drain_timeout_s));
  {
    std::unique_lock lock(monitor_mutex);
    monitor_cv.wait_until(lock, drain_deadline, [&] {
      return last_accepted >= target() || Clock::now() - std::max(last_change, publish_end) > kStall;
    });
  }
  stop_monitor = true;
  monitor_cv.notify_all();
  monitor.join();
  // The writer's history is gone with the process: wait until the readers have everything.
  const bool acknowledged =
      o.ack_timeout_s > 0.0 &&
      sample_writer.WaitForAcknowledgments(std::chrono::milliseconds(static_cast<std::int64_t>(o.ack_timeout_s * 1000)));
  // Let the status topic's last update arrive for the probes (the twin publishes within 2 ms).
  for (int i = 0; i < 20 && status_probes.pending(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));

  const double publish_s = Seconds(publish_end - t0);
  const std::uint64_t total_sent = sent;
  double max_backlog = 0.0;
  double backlog_at_end = 0.0;
  double first_half = 0.0;
  double second_half = 0.0;
  int first_n = 0;
  int second_n = 0;
  for (const MonitorPoint& p : points) {
    const double backlog = static_cast<double>(p.sent) - static_cast<double>(p.accepted);
    if (p.t_s <= publish_s) {
      max_backlog = std::max(max_backlog, backlog);
      backlog_at_end = backlog;
      if (p.t_s < publish_s / 2.0) {
        first_half += backlog;
        ++first_n;
      } else {
        second_half += backlog;
        ++second_n;
      }
    }
  }
  const double delivered_s = Seconds(last_change - t0);
  nlohmann::json out = {
      {"robots", o.robots},
      {"batch", o.batch},
      {"target_rate", o.rate},
      {"duration_s", o.duration_s},
      {"sent_samples", total_sent},
      {"sent_batches", batches},
      {"sent_states", states},
      {"publish_s", publish_s},
      {"offered_rate", static_cast<double>(total_sent) / publish_s},
      {"accepted_start", accepted0.load()},
      {"delivered", last_accepted},
      {"delivered_s", delivered_s},
      {"delivered_rate", delivered_s > 0.0 ? static_cast<double>(last_accepted) / delivered_s : 0.0},
      {"complete", last_accepted >= (o.expect_total > 0 ? o.expect_total : total_sent)},
      {"match_s", match_s},
      {"acknowledged", acknowledged},
      {"drain_s", std::max(0.0, delivered_s - publish_s)},
      {"max_backlog", max_backlog},
      {"backlog_at_publish_end", backlog_at_end},
      // null when the receiver answered no status query in that half (it was too busy).
      {"backlog_first_half_mean", first_n > 0 ? nlohmann::json(first_half / first_n) : nlohmann::json(nullptr)},
      {"backlog_second_half_mean", second_n > 0 ? nlohmann::json(second_half / second_n) : nlohmann::json(nullptr)},
      {"monitor_points", points.size()},
      {"query_rtt_ms", {{"p50", Percentile(rtt_ms, 0.5)}, {"p99", Percentile(rtt_ms, 0.99)},
                        {"max", rtt_ms.empty() ? 0.0 : *std::max_element(rtt_ms.begin(), rtt_ms.end())},
                        {"count", rtt_ms.size()}, {"failures", query_failures}}},
      {"latency_query_ms", query_probes.Json()},
      {"latency_status_topic_ms", status_probes.Json()}};
  std::printf("%s\n", out.dump().c_str());
  std::fflush(stdout);
  // Tearing down the writers and the participant after a heavy run sometimes blocked for minutes
  // (seen in about one run in ten of scripts/bench; not diagnosed): the result is out, so a
  // watchdog ends the process if the teardown takes longer than 5 s.
  std::thread([] {
    std::this_thread::sleep_for(std::chrono::seconds(5));
    std::fprintf(stderr, "swarmtwin-loadgen: DDS teardown took longer than 5 s; exiting without it\n");
    std::_Exit(0);
  }).detach();
  return 0;
}

}  // namespace
}  // namespace swarmtwin::bench

int main(int argc, char** argv) {
  swarmtwin::bench::Options o;
  CLI::App app{"swarmtwin-loadgen: publishes vibration sample batches of many robots and measures the receiver"};
  app.add_option("--scenario", o.scenario_path, "scenario JSON (surface, obstacles, field)")->required()->check(CLI::ExistingFile);
  app.add_option("--robots", o.robots, "robot ids to play")->check(CLI::Range(1, 16384))->capture_default_str();
  app.add_option("--robot-id-base", o.robot_id_base, "first robot id")->capture_default_str();
  app.add_option("--rate", o.rate, "samples/s over all robots (0: as fast as possible)")->check(CLI::Range(0.0, 1e9))->capture_default_str();
  app.add_option("--duration", o.duration_s, "seconds of publishing")->check(CLI::Range(0.1, 600.0))->capture_default_str();
  app.add_option("--batch", o.batch, "samples per VibrationSampleBatch")->check(CLI::Range(1, 256))->capture_default_str();
  app.add_option("--mission-id", o.mission_id, "mission id on every message")->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the robots' walks")->capture_default_str();
  app.add_option("--wait", o.wait_s, "seconds to wait for the receiver")->check(CLI::Range(1.0, 600.0))->capture_default_str();
  app.add_option("--monitor-ms", o.monitor_ms, "period of the status queries")->check(CLI::Range(1, 10000))->capture_default_str();
  app.add_option("--drain-timeout", o.drain_timeout_s, "seconds to wait for the receiver to count everything")
      ->check(CLI::Range(0.0, 600.0))->capture_default_str();
  app.add_option("--probe-ms", o.probe_ms, "latency probe period (0: no probes)")->check(CLI::Range(0, 10000))->capture_default_str();
  app.add_option("--state-hz", o.state_hz, "RobotState messages per robot and second")->check(CLI::Range(0.01, 1000.0))->capture_default_str();
  app.add_option("--samples-per-robot", o.samples_per_robot,
                 "publish exactly this many samples per robot (a multiple of --batch), whatever the duration")
      ->capture_default_str();
  app.add_option("--ack-timeout", o.ack_timeout_s,
                 "before exiting, wait up to this many seconds until every reader acknowledged every sample (0: no wait)")
      ->check(CLI::Range(0.0, 600.0))->capture_default_str();
  app.add_option("--readers", o.readers,
                 "sample readers to match before the first write (a twin of M shards: M)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  app.add_option("--expect-total", o.expect_total,
                 "done when the receiver's count reaches this (several load generators, one twin); no probes")
      ->capture_default_str();
  if (const auto code = swarmtwin::ParseCommandLine(app, argc, argv)) return *code;
  if (o.expect_total > 0 && o.probe_ms > 0) {
    std::fprintf(stderr, "swarmtwin-loadgen: --probe-ms cannot time writes with --expect-total (others raise the count)\n");
    return swarmtwin::kExitBadArguments;
  }
  if (o.samples_per_robot % static_cast<std::uint64_t>(o.batch) != 0) {
    std::fprintf(stderr, "swarmtwin-loadgen: --samples-per-robot %llu is not a multiple of --batch %d\n",
                 static_cast<unsigned long long>(o.samples_per_robot), o.batch);
    return swarmtwin::kExitBadArguments;
  }
  try {
    return swarmtwin::bench::Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-loadgen: %s\n", e.what());
    return 1;
  }
}
