// Robots of another vendor under packet loss: Cyclone DDS robots (swarmtwin-cyclone robot) write
// to the Fast DDS twin while nftables drops 10 % of every datagram on lo at random (Cyclone has no
// loss-injecting transport). A program of its own since the test's participant once found no
// twin after the many participants of fault_loss_test (the test transport's 4 discovery slots,
// RELIABILITY.md finding 4; fixed).
#include "services/scenario/site.hpp"
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
using namespace std::chrono_literals;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1");

class CycloneLossTest : public ::testing::Test {
 protected:
  // The twin and this process's queries over UDP only (no shared memory), without loss of their own.
  static void SetUpTestSuite() { setenv("SWARMTWIN_DDS_TEST_LOSS", "0", 1); }
};
}  // namespace

// The twin accepts every sample and ends with the loss-free map.
TEST_F(CycloneLossTest, CycloneRobotsThroughRandomKernelDropsLoseNothing) {
  constexpr int kCycloneRobots = 4;
  constexpr int kSamples = 2000;
  const auto site = swarmtwin::LoadMissionSiteFile(kScenario);
  const auto surface = swarmtwin::BuildSurface(site);
  const auto run = [&](bool lossy) {
    const std::string dir = test::MakeTempDir("loss-cyclone");
    if (lossy) {
      test::Nft(
          "table inet swarmtwin_loss {\n"
          "  chain input { type filter hook input priority 0; policy accept;\n"
          "    iif lo meta l4proto udp numgen random mod 100 < 10 counter drop\n"
          "  }\n"
          "}");
    }
    test::ChildProcess twin({test::kTwinExecutable, "--scenario", kScenario, "--lease", "600"}, dir + "/twin.log");
    std::vector<std::unique_ptr<test::ChildProcess>> robots;
    for (int i = 0; i < kCycloneRobots; ++i) {
      const double v = 0.5 + 1.0 * i;
      robots.push_back(std::make_unique<test::ChildProcess>(
          std::vector<std::string>{SWARMTWIN_CYCLONE_CLIENT, "robot", "--id", std::to_string(41 + i), "--mission", "1",
                                   "--samples", std::to_string(kSamples), "--batch", "100", "--quiet",
                                   "--timeout", "60", "--uv", "0.3," + std::to_string(v),
                                   "3.7," + std::to_string(v + 0.4)},
          dir + "/robot-" + std::to_string(i) + ".log"));
    }
    for (auto& robot : robots) EXPECT_EQ(robot->WaitExit(300s), 0) << robot->Output();
    sdds::Participant participant;
    sdds::QueryClient client(participant);
    const std::uint64_t expected = static_cast<std::uint64_t>(kCycloneRobots) * kSamples;
    const auto status = test::WaitForStatus(
        client, [&](const auto& st) { return st.samples_accepted() >= expected; }, 60s,
        "the twin to accept the Cyclone robots' " + std::to_string(expected) + " samples");
    EXPECT_EQ(status.samples_accepted(), expected);
    EXPECT_EQ(status.samples_rejected(), 0u);
    const std::string map = test::ExportMap(client, 30s);
    std::string counters;
    if (lossy) {
      counters = test::RunCommand({"/usr/sbin/nft", "list", "table", "inet", "swarmtwin_loss"}, 10s).second;
      test::Nft("delete table inet swarmtwin_loss");
    }
    twin.Signal(SIGTERM);
    EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
    return std::make_pair(map, counters);
  };
  const auto clean = run(false);
  const auto lossy = run(true);
  EXPECT_EQ(lossy.second.find("counter packets 0 "), std::string::npos) << "the rule dropped nothing";
  std::printf("| Cyclone robots, 10 %% nftables | %d x %d samples, all accepted | %s |\n", kCycloneRobots, kSamples,
              lossy.second.substr(lossy.second.find("counter"),
                                 lossy.second.find(" drop", lossy.second.find("counter")) - lossy.second.find("counter")).c_str());
  EXPECT_EQ(test::DifferingCells(test::MapFromOt(*surface, site.coverage, lossy.first),
                                 test::MapFromOt(*surface, site.coverage, clean.first), 0.0),
            0u);
}
