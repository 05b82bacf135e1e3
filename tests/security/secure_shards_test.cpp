// A twin sharded by region under DDS Security: both shards authenticate as the mission's twin
// (one certificate, two participants), the swarm's robots as themselves, and the operator's CLI
// and the gateway (operator-1) merge the two shards into one mission, over encrypted traffic only,
// and each shard watches the next one's status.
// The merged picture equals the robots' replica cell by cell, from the CLI's `map export` and
// from the gateway's /api/map.ot, and both name two shards and none missing.
#include "services/scenario/site.hpp"
#include "services/sim/scenario.hpp"
#include "tests/security/pki.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>

namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1-short");
const std::string kCli = test::kBinaryDir + "/clients/cli/swarmtwin";
const std::string kGateway = test::kBinaryDir + "/clients/gateway/swarmtwin-gateway";

/// GET url into `file` (python3's urllib: the test needs no HTTP library of its own); the status.
int HttpGet(const std::string& url, const std::string& file) {
  const auto [code, output] = test::RunCommand(
      {"/usr/bin/python3", "-c",
       "import sys, urllib.request\n"
       "with urllib.request.urlopen(sys.argv[1], timeout=20) as r: open(sys.argv[2], 'wb').write(r.read())",
       url, file},
      30s);
  if (code != 0) ADD_FAILURE() << "GET " << url << ": " << output;
  return code;
}
}  // namespace

TEST(SecureShards, TwoSecureShardsAreOneMissionToTheCliAndTheGatewayAndEqualTheReplica) {
  const std::string dir = test::MakeTempDir("secure-shards");
  const std::string pki = dir + "/pki";
  test::MakePki(pki, {"--robots", "1-4"});
  std::vector<std::unique_ptr<test::ChildProcess>> shards;
  for (const char* k : {"0", "1"}) {
    shards.push_back(std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kTwinExecutable, "--scenario", kScenario, "--shard", std::string(k) + "/2",
                                 "--security", pki, "--lease", "60"},
        dir + "/shard-" + k + ".log"));
  }
  // The gateway takes its PKI and identity from the environment, as every participant does
  // (services/dds/security.hpp).
  test::ChildProcess gateway({"/usr/bin/env", "SWARMTWIN_SECURITY_DIR=" + pki, "SWARMTWIN_SECURITY_IDENTITY=operator-1",
                              kGateway, "--scenario", kScenario, "--listen", "127.0.0.1:0"},
                             dir + "/gateway.log");
  test::ChildProcess sim({test::kSimExecutable, "--scenario", kScenario, "--seed", "3", "--security", pki,
                          "--wait-for-twin", "60", "--twin-shards", "2", "--replica-out", dir + "/replica.ot", "--result", dir + "/result.json"},
                         dir + "/sim.log");
  ASSERT_EQ(sim.WaitExit(240s), 0) << sim.Output() << "\n--- shard 0:\n" << shards[0]->Output();
  const auto scenario = swarmtwin::LoadScenarioFile(kScenario);
  const auto surface = swarmtwin::BuildSurface(scenario.site);
  const auto replica = test::MapFromOt(*surface, scenario.config.coverage, test::ReadFile(dir + "/replica.ot"));
  ASSERT_GT(replica.covered_cells(), 0u);

  // The CLI, as operator-1: one mission of two shards, COMPLETE, with the replica's cells.
  const auto cli = [&](std::vector<std::string> args) {
    args.insert(args.begin(), kCli);
    args.insert(args.end(), {"--security", pki, "--identity", "operator-1"});
    return test::RunCommand(args, 60s);
  };
  nlohmann::json status;
  std::string last;
  EXPECT_TRUE(test::WaitUntil(
      [&] {
        const auto [code, output] = cli({"status", "--json", "--timeout", "10"});
        last = output;
        status = code == 0 ? nlohmann::json::parse(output, nullptr, false) : nlohmann::json();
        return status.is_object() && status.value("phase", "") == "COMPLETE" &&
               status.value("covered_cells", 0u) == replica.covered_cells();
      },
      60s))
      << "last CLI output: " << last << "\nreplica covers " << replica.covered_cells() << " cells";
  ASSERT_TRUE(status.is_object()) << last;
  EXPECT_EQ(status.at("shard_count"), 2) << status.dump();
  EXPECT_TRUE(status.value("shards_missing", nlohmann::json::array()).empty()) << status.dump();
  EXPECT_EQ(status.at("samples_rejected"), 0) << status.dump();
  const std::string cli_ot = dir + "/cli-merged.ot";
  const auto [export_code, export_output] = cli({"map", "export", cli_ot, "--timeout", "20"});
  ASSERT_EQ(export_code, 0) << export_output;
  EXPECT_EQ(test::DifferingCells(test::MapFromOt(*surface, scenario.config.coverage, test::ReadFile(cli_ot)), replica,
                                 1e-6),
            0u);

  // The gateway, as operator-1: the same merged status and map.
  const std::string base = test::WaitForGatewayUrl(dir + "/gateway.log", 20s);
  ASSERT_FALSE(base.empty()) << test::ReadFile(dir + "/gateway.log");
  ASSERT_EQ(HttpGet(base + "api/status", dir + "/gateway-status.json"), 0);
  const auto gateway_status = nlohmann::json::parse(test::ReadFile(dir + "/gateway-status.json"), nullptr, false);
  ASSERT_TRUE(gateway_status.is_object()) << test::ReadFile(dir + "/gateway-status.json");
  EXPECT_EQ(gateway_status.value("shard_count", 0), 2) << gateway_status.dump();
  EXPECT_EQ(gateway_status.value("covered_cells", 0u), replica.covered_cells()) << gateway_status.dump();
  EXPECT_EQ(gateway_status.value("phase", ""), "COMPLETE") << gateway_status.dump();
  ASSERT_EQ(HttpGet(base + "api/map.ot", dir + "/gateway-merged.ot"), 0);
  EXPECT_EQ(test::DifferingCells(
                test::MapFromOt(*surface, scenario.config.coverage, test::ReadFile(dir + "/gateway-merged.ot")), replica,
                1e-6),
            0u);

  // Each shard may read the status topic, so each watches the next (the shard_not_heard alarm).
  for (const auto& shard : shards) {
    EXPECT_EQ(shard->Output().find("not watching the other shards"), std::string::npos) << shard->Output();
  }
  for (auto* process : {&gateway, shards[0].get(), shards[1].get()}) {
    process->Signal(SIGTERM);
    EXPECT_EQ(process->WaitExit(20s), 0) << process->Output();
  }
}
