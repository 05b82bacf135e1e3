// Overload: the load generator, unpaced (as fast as it can write, at or above the twin's ingest
// ceiling of BENCHMARKS.md), for 10 s. The twin's memory stays within the bound its ingest queue
// sets, it accepts every sample it was sent, and its latency is back to normal within a measured
// time. The bound: the sample reader keeps at most 256 unread batches per robot (twin_service.cpp),
// 8 robots x 256 batches x 256 samples x ~80 bytes (VibrationSample in memory) = 42 MB of queue,
// on top of the twin's resident size at rest; the test allows 64 MB of growth. A second test
// throttles the twin to a third of its speed (SIGSTOP 200 ms / SIGCONT 100 ms), so that the same
// unpaced publisher is about three times above what it can take. It writes exactly what the
// writers' histories hold (4096 batches of 256 per robot), so the backlog waits in them and
// nothing may be lost: every sample is accepted, with no gap, and the queue still bounds the
// twin's memory. What a history can no longer hold is partition_test's "past the history" case.
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <sstream>
#include <thread>

#include <signal.h>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
using namespace std::chrono_literals;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1");

// A paced run with latency probes: samples in batches of 10 at 10k samples/s for 3 s.
// Robot ids from id_base: a robot id's seqs must not start again (its samples would be duplicates).
nlohmann::json ProbeLatency(const std::string& dir, const std::string& name, int id_base) {
  return test::RunLoadgen({"--scenario", kScenario, "--robots", "8", "--batch", "10", "--rate", "10000",
                           "--duration", "3", "--probe-ms", "20", "--wait", "30", "--robot-id-base", std::to_string(id_base)},
                          {}, 120s, dir + "/" + name + ".log");
}
}  // namespace


TEST(OverloadTest, UnpacedPublisherForTenSecondsKeepsMemoryBoundedLosesNothingAndLatencyRecovers) {
  const std::string dir = test::MakeTempDir("overload");
  test::ChildProcess twin({test::kTwinExecutable, "--scenario", kScenario, "--lease", "600"}, dir + "/twin.log");
  const auto before = ProbeLatency(dir, "before", 100);
  const std::uint64_t rest_kb = test::ProcStatusKb(twin.pid(), "VmRSS");
  std::atomic<bool> sampling{true};
  std::uint64_t peak_kb = rest_kb;
  std::thread sampler([&] {
    while (sampling) {
      peak_kb = std::max(peak_kb, test::ProcStatusKb(twin.pid(), "VmRSS"));
      std::this_thread::sleep_for(50ms);
    }
  });
  const auto overload = test::RunLoadgen({"--scenario", kScenario, "--robots", "8", "--batch", "256", "--rate", "0",
                                          "--duration", "10", "--wait", "30", "--monitor-ms", "100",
                                          "--drain-timeout", "120", "--robot-id-base", "1"},
                                         {}, 300s, dir + "/overload.log");
  sampling = false;
  sampler.join();
  const auto after = ProbeLatency(dir, "after", 200);
  const std::uint64_t after_kb = test::ProcStatusKb(twin.pid(), "VmRSS");

  EXPECT_TRUE(overload.at("complete").get<bool>()) << overload.dump();
  EXPECT_EQ(overload.at("delivered").get<std::uint64_t>(), overload.at("sent_samples").get<std::uint64_t>());
  EXPECT_TRUE(after.at("complete").get<bool>()) << after.dump();
  EXPECT_LT(peak_kb - rest_kb, 64u * 1024u) << "the twin grew by " << (peak_kb - rest_kb) << " kB";
  const double p99_before = before.at("latency_query_ms").at("p99").get<double>();
  const double p99_after = after.at("latency_query_ms").at("p99").get<double>();
  EXPECT_LT(p99_after, 3.0 * p99_before + 10.0) << "latency did not recover: " << after.dump();
  std::printf("| overload: unpaced 8 robots x batches of 256 for 10 s | offered %.0f S/s, delivered %.0f S/s | sent %llu, accepted %llu | drain %.2f s after publishing | RSS rest %llu kB, peak %llu kB (+%llu kB), after %llu kB | probe p50/p99 before %.2f/%.2f ms, after %.2f/%.2f ms |\n",
              overload.at("offered_rate").get<double>(), overload.at("delivered_rate").get<double>(),
              static_cast<unsigned long long>(overload.at("sent_samples").get<std::uint64_t>()),
              static_cast<unsigned long long>(overload.at("delivered").get<std::uint64_t>()),
              overload.at("drain_s").get<double>(), static_cast<unsigned long long>(rest_kb),
              static_cast<unsigned long long>(peak_kb), static_cast<unsigned long long>(peak_kb - rest_kb),
              static_cast<unsigned long long>(after_kb), before.at("latency_query_ms").at("p50").get<double>(),
              p99_before, after.at("latency_query_ms").at("p50").get<double>(), p99_after);
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(30s), 0) << twin.Output();
}

TEST(OverloadTest, TwinThrottledToAThirdStaysBoundedAndAcceptsEverySampleTheWritersHeld) {
  // The writers' history (QosOf(kSamples): kSampleHistoryPerRobot batches per robot) times the batch.
  constexpr std::uint64_t kSamplesPerRobot = 4096u * 256u;
  const std::string dir = test::MakeTempDir("overload-throttled");
  test::ChildProcess twin({test::kTwinExecutable, "--scenario", kScenario, "--lease", "600"}, dir + "/twin.log");
  sdds::Participant participant;
  sdds::QueryClient client(participant);
  test::QueryStatus(client, 30s);
  const std::uint64_t rest_kb = test::ProcStatusKb(twin.pid(), "VmRSS");
  std::atomic<bool> throttling{true};
  std::uint64_t peak_kb = rest_kb;
  std::thread throttle([&] {
    while (throttling) {
      ::kill(twin.pid(), SIGSTOP);
      std::this_thread::sleep_for(200ms);
      ::kill(twin.pid(), SIGCONT);
      peak_kb = std::max(peak_kb, test::ProcStatusKb(twin.pid(), "VmRSS"));
      std::this_thread::sleep_for(100ms);
    }
    ::kill(twin.pid(), SIGCONT);
  });
  // The load generator stays until the twin acknowledged every sample: its writers' histories are
  // where the backlog waits, and they go with the process.
  test::ChildProcess loadgen({test::kLoadgenExecutable, "--scenario", kScenario, "--robots", "8", "--batch", "256",
                              "--rate", "0", "--samples-per-robot", std::to_string(kSamplesPerRobot),
                              "--duration", "60", "--wait", "30", "--monitor-ms", "200", "--drain-timeout", "0",
                              "--ack-timeout", "120"},
                             dir + "/loadgen.log");
  const auto code = loadgen.WaitExit(240s);
  throttling = false;
  throttle.join();
  ASSERT_EQ(code, 0) << loadgen.Output();
  nlohmann::json result;
  std::istringstream lines(loadgen.Output());
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("{")) result = nlohmann::json::parse(line);
  }
  ASSERT_FALSE(result.is_null()) << loadgen.Output();
  const std::uint64_t sent = result.at("sent_samples").get<std::uint64_t>();
  EXPECT_EQ(sent, 8u * kSamplesPerRobot);
  EXPECT_TRUE(result.at("acknowledged").get<bool>()) << result.dump();
  // Unthrottled: the twin takes what still waits in its queue.
  const auto end = test::WaitForStatus(
      client, [&](const auto& s) { return s.samples_accepted() >= sent || s.sample_gaps() > 0; }, 60s,
      "the twin to accept all " + std::to_string(sent) + " samples");
  EXPECT_EQ(end.samples_accepted(), sent);
  EXPECT_EQ(end.sample_gaps(), 0u);
  EXPECT_EQ(end.samples_rejected(), 0u);
  EXPECT_LT(peak_kb - rest_kb, 64u * 1024u) << "the twin grew by " << (peak_kb - rest_kb) << " kB";
  // It was overloaded: when publishing ended, a backlog was still waiting.
  const double backlog = result.at("backlog_at_publish_end").get<double>();
  EXPECT_GT(backlog, 0.0) << "the throttled twin kept up; the test overloaded nothing: " << result.dump();
  std::printf("| overload of the throttled twin: unpaced 8 robots x 256, %llu samples (the writers' histories) | offered %.0f S/s for %.2f s, backlog at the end of publishing %.0f | accepted %llu, gap events %llu | RSS rest %llu kB, peak %llu kB (+%llu kB) |\n",
              static_cast<unsigned long long>(sent), result.at("offered_rate").get<double>(),
              result.at("publish_s").get<double>(), backlog,
              static_cast<unsigned long long>(end.samples_accepted()),
              static_cast<unsigned long long>(end.sample_gaps()), static_cast<unsigned long long>(rest_kb),
              static_cast<unsigned long long>(peak_kb), static_cast<unsigned long long>(peak_kb - rest_kb));
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(30s), 0) << twin.Output();
}
