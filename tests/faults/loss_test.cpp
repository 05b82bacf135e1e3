// Packet loss between robots and the twin (then a whole mission of the simulated swarm): Fast DDS's own loss-injecting transport
// (SWARMTWIN_DDS_TEST_LOSS, services/dds/loss_injection.hpp) at 10 % and 30 % of every RTPS message
// kind, and random kernel drops (nftables in this test's private network namespace). Eight robots
// of the load generator publish a fixed set of samples; the twin must accept every one of them and
// end with the map of a loss-free run, cell by cell. Each run prints one row of the throughput
// table (RELIABILITY.md). Size: $SWARMTWIN_FAULTS_SAMPLES_PER_ROBOT (default 25000; scripts/soak
// runs 100000).
#include "services/scenario/site.hpp"
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1");
constexpr int kRobots = 8;
constexpr int kBatch = 250;

// $SWARMTWIN_FAULTS_LOSS_MODE=periodic: Fast DDS's every-k-th-message counters instead of random
// drops (services/dds/loss_injection.hpp); scripts/soak measures what that does.
std::string WithMode(const std::string& loss) {
  const char* mode = std::getenv("SWARMTWIN_FAULTS_LOSS_MODE");
  return mode != nullptr && std::string(mode) == "periodic" ? loss + ",periodic=1" : loss;
}

std::uint64_t SamplesPerRobot() {
  const char* env = std::getenv("SWARMTWIN_FAULTS_SAMPLES_PER_ROBOT");
  const std::uint64_t n = env ? std::strtoull(env, nullptr, 10) : 25000;
  return n / kBatch * kBatch;
}

struct LossRun {
  std::string label;
  std::uint64_t sent{0};
  std::uint64_t accepted{0};
  std::uint64_t gaps{0};
  double delivered_s{0};  // from the load generator's first write to the twin's last accepted sample
  std::string map_ot;
};

class LossTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // This process's queries go over UDP too (no shared memory), without loss of their own.
    setenv("SWARMTWIN_DDS_TEST_LOSS", "0", 1);
  }

  // One run: a fresh twin and the load generator, both with `loss` in SWARMTWIN_DDS_TEST_LOSS.
  LossRun Run(const std::string& label, const std::string& loss) {
    const std::string dir = test::MakeTempDir("loss");
    const std::map<std::string, std::string> env{{"SWARMTWIN_DDS_TEST_LOSS", loss}};
    test::ChildProcess twin(test::WithEnv(env, {test::kTwinExecutable, "--scenario", kScenario,
                                                "--lease", "600"}),
                            dir + "/twin.log");
    const std::uint64_t per_robot = SamplesPerRobot();
    const std::uint64_t expected = static_cast<std::uint64_t>(kRobots) * per_robot;
    // The load generator's own status queries travel through the loss too: the delivery is timed
    // here, by a loss-free client, and the generator waits for the acknowledgments before exiting
    // (its history is what repairs the losses).
    test::ChildProcess loadgen(
        test::WithEnv(env, {test::kLoadgenExecutable, "--scenario", kScenario, "--robots", std::to_string(kRobots),
                            "--batch", std::to_string(kBatch), "--samples-per-robot", std::to_string(per_robot),
                            "--seed", "7", "--wait", "30", "--monitor-ms", "1000", "--drain-timeout", "0",
                            "--ack-timeout", "300"}),
        dir + "/loadgen.log");
    sdds::Participant participant;
    auto client = std::make_unique<sdds::QueryClient>(participant);
    EXPECT_TRUE(test::WaitUntil(
        [&] { return loadgen.Output().find("swarmtwin-loadgen: publishing") != std::string::npos; }, 60s))
        << loadgen.Output();
    const auto first_at = Clock::now();
    const auto status = test::WaitForStatus(
        participant, client, [&](const auto& s) { return s.samples_accepted() >= expected; }, 300s, 20s,
        "the twin to accept all " + std::to_string(expected) + " samples (" + label + ")");
    const double delivered_s = std::chrono::duration<double>(Clock::now() - first_at).count();
    EXPECT_EQ(loadgen.WaitExit(60s), 0) << loadgen.Output();
    std::uint64_t sent = 0;
    std::istringstream lines(loadgen.Output());
    for (std::string line; std::getline(lines, line);) {
      if (line.starts_with("{")) sent = nlohmann::json::parse(line).at("sent_samples").get<std::uint64_t>();
    }
    LossRun run{label,
                sent,
                status.samples_accepted(),
                status.sample_gaps(),
                delivered_s,
                test::ExportMap(*client, 30s)};
    twin.Signal(SIGTERM);
    EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
    std::printf("| %-28s | %9llu | %9llu | %4llu | %11.2f | %10.0f |\n", label.c_str(),
                static_cast<unsigned long long>(run.sent), static_cast<unsigned long long>(run.accepted),
                static_cast<unsigned long long>(run.gaps), run.delivered_s,
                static_cast<double>(run.accepted) / std::max(run.delivered_s, 1e-9));
    std::fflush(stdout);
    EXPECT_EQ(run.sent, static_cast<std::uint64_t>(kRobots) * per_robot);
    return run;
  }

  // The loss-free run over the same UDP-only transport, once per test program.
  const LossRun& Baseline() {
    static const LossRun baseline = [this] {
      std::printf("| loss                         | sent      | accepted  | gaps | delivered s | samples/s  |\n");
      return Run("none (UDP only)", "0");
    }();
    return baseline;
  }

  void ExpectSameMapAsBaseline(const LossRun& run) {
    const auto site = swarmtwin::LoadMissionSiteFile(kScenario);
    const auto surface = swarmtwin::BuildSurface(site);
    const auto expected = test::MapFromOt(*surface, site.coverage, Baseline().map_ot);
    const auto got = test::MapFromOt(*surface, site.coverage, run.map_ot);
    EXPECT_GT(expected.covered_cells(), 0u);
    EXPECT_EQ(test::DifferingCells(got, expected, 0.0), 0u)
        << run.label << ": the map differs from the loss-free run's";
  }
};
}  // namespace

TEST_F(LossTest, TwinAcceptsEverySampleAndEndsWithTheLossFreeMapAt10PercentLoss) {
  const LossRun& baseline = Baseline();
  EXPECT_EQ(baseline.accepted, baseline.sent);
  const LossRun run = Run("10 % (test transport)", WithMode("10"));
  EXPECT_EQ(run.accepted, run.sent);
  EXPECT_EQ(run.gaps, 0u);
  ExpectSameMapAsBaseline(run);
}

TEST_F(LossTest, TwinAcceptsEverySampleAndEndsWithTheLossFreeMapAt30PercentLoss) {
  const LossRun run = Run("30 % (test transport)", WithMode("30"));
  EXPECT_EQ(run.accepted, run.sent);
  EXPECT_EQ(run.gaps, 0u);
  ExpectSameMapAsBaseline(run);
}

TEST_F(LossTest, RandomKernelDropsOfTenPercentLoseNothing) {
  // Every UDP datagram arriving on lo, both directions of every participant, with probability 0.1.
  test::Nft(
      "table inet swarmtwin_loss {\n"
      "  chain input { type filter hook input priority 0; policy accept;\n"
      "    iif lo meta l4proto udp numgen random mod 100 < 10 counter drop\n"
      "  }\n"
      "}");
  const LossRun run = Run("10 % (nftables, random)", "0");
  const auto [code, counters] = test::RunCommand({"/usr/sbin/nft", "list", "table", "inet", "swarmtwin_loss"}, 10s);
  test::Nft("delete table inet swarmtwin_loss");
  std::printf("nftables: %s\n", counters.c_str());
  EXPECT_NE(counters.find("counter packets"), std::string::npos);
  EXPECT_EQ(counters.find("counter packets 0 "), std::string::npos) << "the rule dropped nothing";
  EXPECT_EQ(run.accepted, run.sent);
  ExpectSameMapAsBaseline(run);
}

// A whole mission of the simulated swarm (all robots in one lockstep process) with the twin and
// the swarm at 30 % loss: the swarm's mission is the loss-free one (its robots deliver to each
// other in process), and the twin ends with its map, its accepted count and its sources.
TEST_F(LossTest, MissionAtThirtyPercentLossEndsWithTheLossFreeTwin) {
  const std::string scenario = test::ScenarioPath("scenario-1-short");
  const auto site = swarmtwin::LoadMissionSiteFile(scenario);
  const auto surface = swarmtwin::BuildSurface(site);
  struct Outcome {
    std::string replica;
    std::string map;
    std::uint64_t accepted{0};
    std::uint32_t sources{0};
    double caught_up_s{0};
  };
  const auto mission = [&](const std::string& loss) {
    const std::string dir = test::MakeTempDir("loss-mission");
    const std::map<std::string, std::string> env{{"SWARMTWIN_DDS_TEST_LOSS", loss}};
    test::ChildProcess twin(test::WithEnv(env, {test::kTwinExecutable, "--scenario", scenario, "--lease", "600"}),
                            dir + "/twin.log");
    test::ChildProcess sim(test::WithEnv(env, {test::kSimExecutable, "--scenario", scenario, "--seed", "4",
                                               "--wait-for-twin", "60", "--linger", "120", "--replica-out",
                                               dir + "/replica.ot"}),
                           dir + "/sim.log");
    EXPECT_TRUE(test::WaitUntil([&] { return sim.Output().find("finished at") != std::string::npos; }, 180s))
        << sim.Output();
    const auto finished_at = Clock::now();
    EXPECT_TRUE(test::WaitUntil([&] { return !test::ReadFileBytes(dir + "/replica.ot").empty(); }, 30s));
    Outcome out;
    out.replica = test::ReadFileBytes(dir + "/replica.ot");
    const auto replica = test::MapFromOt(*surface, site.coverage, out.replica);
    sdds::Participant participant;
    auto client = std::make_unique<sdds::QueryClient>(participant);
    const auto status = test::WaitForStatus(
        participant, client, [&](const auto& st) { return st.covered_cells() == replica.covered_cells(); },
        120s, 20s, "the twin to hold the replica's covered cells (" + loss + " % loss)");
    out.caught_up_s = std::chrono::duration<double>(Clock::now() - finished_at).count();
    std::this_thread::sleep_for(2s);  // the last states and reports
    const auto end = test::QueryStatus(*client, 10s);
    out.accepted = end.samples_accepted();
    out.sources = end.sources_confirmed();
    out.map = test::ExportMap(*client, 30s);
    EXPECT_EQ(test::DifferingCells(test::MapFromOt(*surface, site.coverage, out.map), replica, 1e-6), 0u);
    sim.Signal(SIGTERM);
    twin.Signal(SIGTERM);
    EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
    (void)status;
    return out;
  };
  const Outcome clean = mission("0");
  const Outcome lossy = mission(WithMode("30"));
  EXPECT_EQ(lossy.replica, clean.replica) << "the swarm's mission changed under loss";
  EXPECT_EQ(test::DifferingCells(test::MapFromOt(*surface, site.coverage, lossy.map),
                                 test::MapFromOt(*surface, site.coverage, clean.map), 0.0),
            0u);
  EXPECT_EQ(lossy.accepted, clean.accepted);
  EXPECT_EQ(lossy.sources, clean.sources);
  std::printf("| mission at 30 %% loss (Scenario I-short, 4 robots) | %llu samples, %u sources, as without loss | twin caught up %.2f s after the swarm finished (%.2f s without loss) |\n",
              static_cast<unsigned long long>(lossy.accepted), lossy.sources, lossy.caught_up_s, clean.caught_up_s);
}
