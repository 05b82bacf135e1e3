// A twin sharded by region across hosts of the multi-host test bed (tests/multihost/testbed.sh):
// shard 0 of 2 on host 0, shard 1 of 2 on host 1, a swarm of 24 robots (one lockstep
// swarmtwin-sim, Scenario II, seed 2: a mission of 513 s that finds all three sources; with 24
// robots most seeds end at the coverage threshold before every source is found) and the
// operator CLI on host 2. The CLI sees one mission: its merged status
// covers exactly the cells of the robots' replica (which equals a single twin's map of the run:
// tests/integration/twin_sim_test.cpp), its merged `map export` equals the replica cell by cell,
// every robot is listed and the sources are the swarm's finds. Mid-mission shard 1 is SIGKILLed
// and restarted from its checkpoints: while it is down the CLI's status names the missing shard
// instead of reporting a partial map (its robots are still listed: shard 0 holds them), and
// `swarmtwin watch` (host 2) names it missing once its
// status writer's liveliness runs out across hosts; after the restart watch merges it again,
// shard 0 (which watches it) has logged shard_missing and shard_back once each and its
// shard_not_heard alarm has cleared, and nothing is lost (the robots' transient-local history
// refills what its last checkpoint lacked).
#include "services/sim/scenario.hpp"
#include "tests/multihost/bed.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <cstdlib>
#include <fstream>
#include <map>
#include <utility>
#include <sstream>
#include <string>
#include <vector>

namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-2");
constexpr int kRobots = 24;

using test::bed::On;
using test::bed::ReadFile;

// The lines of `swarmtwin watch --json` output whose shards_missing is `missing` (e.g. "[1]").
std::vector<std::string> WatchLinesMissing(const std::string& output, const std::string& missing) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"shards_missing\":" + missing) != std::string::npos) lines.push_back(line);
  }
  return lines;
}

class ShardedTwin : public test::bed::BedTest {
 protected:
  void SetUp() override { SetUpMission(kScenario, "multihost-shards"); }

  // Shard k of 2 on host k, checkpointing every second into a folder of its own.
  std::unique_ptr<test::ChildProcess> StartShard(int k, const std::string& log) {
    return std::make_unique<test::ChildProcess>(
        On(k, {test::kTwinExecutable, "--scenario", kScenario, "--shard", std::to_string(k) + "/2", "--state-dir",
               dir_ + "/state-" + std::to_string(k), "--checkpoint-period", "1", "--lease", "600"}),
        dir_ + "/" + log);
  }
};
}  // namespace

TEST_F(ShardedTwin, TwoShardsOnTwoHostsAreOneMissionToTheCliAndAShardKilledMidMissionLosesNoCell) {
  auto shard0 = StartShard(0, "shard-0.log");
  auto shard1 = StartShard(1, "shard-1.log");
  auto sim = std::make_unique<test::ChildProcess>(
      On(2, {test::kSimExecutable, "--scenario", kScenario, "--robots", std::to_string(kRobots), "--wait-for-twin",
             "30", "--twin-shards", "2", "--seed", "2", "--real-time-factor", "20", "--linger", "60", "--replica-out", dir_ + "/replica.ot",
             "--result",
             dir_ + "/result.json"}),
      dir_ + "/sim.log");

  // Mid-mission: merged coverage past 30 % and shard 1 has checkpointed; then shard 1 dies.
  nlohmann::json status;
  const auto checkpointed = [&] {
    if (!std::filesystem::exists(dir_ + "/state-1")) return false;
    for (const auto& entry : std::filesystem::directory_iterator(dir_ + "/state-1")) {
      if (entry.path().extension() == ".ckpt") return true;
    }
    return false;
  };
  ASSERT_TRUE(test::WaitUntil(
      [&] {
        status = CliJson({"status", "--timeout", "5"});
        return status.is_object() && status.at("coverage_fraction").get<double>() > 0.3 && checkpointed();
      },
      90s))
      << last_cli_ << "\n--- sim:\n" << sim->Output();
  EXPECT_EQ(status.at("shard_count"), 2) << status.dump();
  auto watch = std::make_unique<test::ChildProcess>(On(2, {test::bed::kCli, "watch", "--json"}), dir_ + "/watch.log");
  ASSERT_TRUE(test::WaitUntil([&] { return !WatchLinesMissing(watch->Output(), "[]").empty(); }, 20s))
      << watch->Output();
  shard1->Signal(SIGKILL);
  ASSERT_TRUE(shard1->WaitExit(10s).has_value());
  const auto killed_at = std::chrono::steady_clock::now();
  const auto [down_code, down_output] = Cli({"status", "--timeout", "5"});
  EXPECT_EQ(down_code, 3) << down_output;
  EXPECT_NE(down_output.find("shards not complete: 1 of 2"), std::string::npos) << down_output;
  // Robots, which every shard holds alike, are answered by the shard that is up.
  const nlohmann::json robots_while_down = CliJson({"robots", "--timeout", "5"});
  ASSERT_TRUE(robots_while_down.is_array()) << last_cli_;
  EXPECT_EQ(robots_while_down.size(), static_cast<std::size_t>(kRobots)) << last_cli_;
  // The status writers' lease is 4 s (services/dds/qos.cpp); the bound leaves room for a loaded bed.
  ASSERT_TRUE(test::WaitUntil([&] { return !WatchLinesMissing(watch->Output(), "[1]").empty(); }, 20s))
      << watch->Output();
  std::printf("watch named shard 1 missing %.1f s after the SIGKILL\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count());
  shard1 = StartShard(1, "shard-1-restarted.log");
  // Merged again: a line with no shard missing after the first that named shard 1.
  ASSERT_TRUE(test::WaitUntil(
      [&] {
        const std::string out = watch->Output();
        const auto gone = out.find("\"shards_missing\":[1]");
        return gone != std::string::npos && out.find("\"shards_missing\":[]", gone) != std::string::npos;
      },
      30s))
      << watch->Output();

  // The swarm lingers after its mission (its writers' history serves late readers) until stopped.
  ASSERT_TRUE(test::WaitUntil([&] { return sim->Output().find("finished at") != std::string::npos; }, 240s))
      << sim->Output() << "\n--- shard 1:\n" << shard1->Output();
  // The result, then the replica, are written after that line: wait until the replica reads whole.
  std::optional<swarmtwin::CoverageMap> read;
  ASSERT_TRUE(test::WaitUntil(
      [&] {
        try {
          read = test::MapFromOt(*surface_, scenario_.config.coverage, ReadFile(dir_ + "/replica.ot"));
          return true;
        } catch (const std::exception&) {
          return false;
        }
      },
      10s));
  const swarmtwin::CoverageMap& replica = *read;
  EXPECT_GE(replica.covered_fraction(), 0.8);
  status = WaitForStatusOf(replica);
  ASSERT_TRUE(status.is_object());
  EXPECT_EQ(status.at("total_cells").get<std::size_t>(), replica.cell_count());
  EXPECT_NEAR(status.at("coverage_fraction").get<double>(), replica.covered_fraction(), 1e-9);
  EXPECT_EQ(status.at("samples_rejected"), 0) << status.dump();
  EXPECT_NE(shard1->Output().find("resumed from"), std::string::npos) << "shard 1 did not restore a checkpoint:\n"
                                                                << shard1->Output();

  // The merged export: one .ot file of every cell, equal to the replica cell by cell.
  const std::string ot = dir_ + "/merged.ot";
  const auto [code, output] = Cli({"map", "export", ot});
  ASSERT_EQ(code, 0) << output;
  EXPECT_EQ(test::DifferingCells(test::MapFromOt(*surface_, scenario_.config.coverage, ReadFile(ot)), replica, 1e-6),
            0u);

  // Shard 0 watched shard 1: one shard_missing, then one shard_back, and its alarm cleared.
  const nlohmann::json events = CliJson({"events"});
  ASSERT_TRUE(events.is_array()) << last_cli_;
  std::vector<std::string> shard_events;
  for (const auto& e : events) {
    const std::string kind = e.at("kind");
    if (kind.rfind("shard_", 0) != 0) continue;
    EXPECT_EQ(e.at("shard"), 0) << e.dump();
    EXPECT_EQ(e.at("subject"), 1) << e.dump();
    shard_events.push_back(kind);
  }
  EXPECT_EQ(shard_events, (std::vector<std::string>{"shard_missing", "shard_back"})) << events.dump();
  // Every shard sees every robot and source; each is reported by one shard only (robot R by
  // shard R mod 2, the sources and the phase by shard 0), so the merged view lists each once.
  std::map<std::pair<std::string, std::uint64_t>, int> reported;
  std::size_t sources_confirmed = 0;
  for (const auto& e : events) {
    const std::string kind = e.at("kind");
    const std::uint64_t subject = e.at("subject");
    if (kind.rfind("robot_", 0) == 0) {
      EXPECT_EQ(e.at("shard"), subject % 2) << e.dump();
    }
    if (kind == "source_confirmed" || kind == "phase") {
      EXPECT_EQ(e.at("shard"), 0) << e.dump();
    }
    if (kind == "robot_joined" || kind == "source_confirmed") {
      const int times = ++reported[std::make_pair(kind, subject)];
      EXPECT_EQ(times, 1) << "reported twice: " << e.dump();
    }
    if (kind == "source_confirmed") ++sources_confirmed;
  }
  EXPECT_GT(sources_confirmed, 0u) << events.dump();
  const nlohmann::json alarms = CliJson({"alarms"});
  ASSERT_TRUE(alarms.is_array()) << last_cli_;
  std::size_t shard_alarms = 0;
  for (const auto& a : alarms) {
    if (a.at("kind") != "shard_not_heard") continue;
    ++shard_alarms;
    EXPECT_EQ(a.at("subject"), 1) << a.dump();
    EXPECT_EQ(a.at("severity"), "critical") << a.dump();
    EXPECT_FALSE(a.at("active").get<bool>()) << a.dump();
    EXPECT_LT(a.at("alarm_id").get<std::uint64_t>(), 1'000'000'000u) << "raised by shard 0: " << a.dump();
  }
  EXPECT_EQ(shard_alarms, 1u) << alarms.dump();

  const nlohmann::json robots = CliJson({"robots"});
  ASSERT_TRUE(robots.is_array()) << last_cli_;
  EXPECT_EQ(robots.size(), static_cast<std::size_t>(kRobots));

  // Every source the swarm found, once, where it declared it; and it found all of them.
  const nlohmann::json result = nlohmann::json::parse(ReadFile(dir_ + "/result.json"));
  EXPECT_EQ(ExpectSourcesAreTheSwarmsFinds(dir_ + "/result.json"), result.at("sources").size()) << result.dump();

  watch->Signal(SIGTERM);
  EXPECT_TRUE(watch->WaitExit(10s).has_value());
  sim->Signal(SIGTERM);
  EXPECT_TRUE(sim->WaitExit(20s).has_value());
  for (auto* shard : {shard0.get(), shard1.get()}) {
    shard->Signal(SIGTERM);
    EXPECT_EQ(shard->WaitExit(20s), 0) << shard->Output();
  }
}
