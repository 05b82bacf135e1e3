// Repeated crashes of the twin: SIGKILLed at seeded random moments of a mission while the robots
// keep running, restarted from its checkpoints each time; at the end its map, sources and robot
// registry equal those of an uninterrupted run of the same seed. And a SIGKILL that lands while a
// checkpoint is being written (the temporary file is still there): the restart resumes from the
// last complete checkpoint and loses nothing.
//
// What can be equal: with every robot in one swarmtwin-sim process the mission is lockstep, so a
// seed gives the same samples, states and reports bit for bit whatever the twin does (the barrier
// waits for the swarm's own readers only). The twin's map, its confirmed sources and every robot's
// last state (seq, pose, control state, seconds per state, samples sent) are therefore compared
// exactly. Not compared: how many states the twin received (robot/state is keep-last-1, states
// written while it was down are superseded, not replayed) and whether a robot counts as alive
// (that depends on the wall clock). Kills: $SWARMTWIN_FAULTS_KILLS (default 5; scripts/soak 20).
#include "services/sim/scenario.hpp"
#include "services/sim/sim_result.hpp"
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <random>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1-short");
constexpr std::uint64_t kSeed = 11;

int Kills() {
  const char* env = std::getenv("SWARMTWIN_FAULTS_KILLS");
  return env ? std::max(1, std::atoi(env)) : 5;
}

struct TwinPicture {
  msg::MissionStatus status;
  std::string map_ot;
  std::vector<msg::ConfirmedSource> sources;
  std::vector<msg::RobotState> robots;
};

class CrashTest : public test::TwinFixture {
 protected:
  CrashTest() : TwinFixture("crash", kScenario) {}

  std::unique_ptr<test::ChildProcess> StartTwin(const std::string& state, const std::string& log,
                                                double checkpoint_period_s = 0.5) {
    return TwinFixture::StartTwin({"--state-dir", dir_ + "/" + state, "--checkpoint-period",
                                   std::to_string(checkpoint_period_s), "--lease", "600"},
                                  log);
  }

  std::unique_ptr<test::ChildProcess> StartSim(const std::string& name, double real_time_factor) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kSimExecutable, "--scenario", kScenario, "--seed", std::to_string(kSeed),
                                 "--wait-for-twin", "30", "--real-time-factor", std::to_string(real_time_factor),
                                 "--linger", "120", "--result", dir_ + "/" + name + ".json",
                                 "--replica-out", dir_ + "/" + name + ".ot"},
        dir_ + "/" + name + ".log");
  }

  static std::size_t CompleteCheckpoints(const std::string& dir) {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".ckpt") ++n;
    }
    return n;
  }

  static bool Finished(test::ChildProcess& sim) {
    return sim.Output().find("finished at") != std::string::npos;
  }

  // The twin's picture once it has every sample the replica holds and the sources settled.
  TwinPicture Picture(const std::string& replica, std::uint64_t expected_accepted = 0) {
    sdds::QueryClient client(participant_);
    const auto replica_map = test::MapFromOt(*surface_, scenario_.config.coverage, test::ReadFileBytes(replica));
    TwinPicture p;
    p.status = test::WaitForStatus(
        client,
        [&](const msg::MissionStatus& s) {
          return s.covered_cells() == replica_map.covered_cells() &&
                 (expected_accepted == 0 || s.samples_accepted() >= expected_accepted);
        },
        60s, "the twin to hold the replica's " + std::to_string(replica_map.covered_cells()) + " covered cells");
    std::this_thread::sleep_for(1s);  // the last reports and states
    p.status = test::QueryStatus(client);
    p.map_ot = test::ExportMap(client, 30s);
    for (const auto& r : test::Ask(client, msg::QUERY_KIND_SOURCES)) {
      p.sources.insert(p.sources.end(), r.sources().begin(), r.sources().end());
    }
    for (const auto& r : test::Ask(client, msg::QUERY_KIND_ROBOTS)) {
      p.robots.insert(p.robots.end(), r.robots().begin(), r.robots().end());
    }
    EXPECT_EQ(test::DifferingCells(test::MapFromOt(*surface_, scenario_.config.coverage, p.map_ot), replica_map, 1e-6), 0u);
    return p;
  }

  // The uninterrupted run of the seed, as fast as the simulator goes.
  TwinPicture Reference() {
    auto twin = StartTwin("state-reference", "twin-reference.log");
    auto sim = StartSim("reference", 0.0);
    EXPECT_TRUE(test::WaitUntil([&] { return Finished(*sim); }, 120s)) << sim->Output();
    EXPECT_TRUE(test::WaitUntil([&] { return !test::ReadFileBytes(dir_ + "/reference.ot").empty(); }, 10s));
    TwinPicture p = Picture(dir_ + "/reference.ot");
    sim->Signal(SIGTERM);
    twin->Signal(SIGTERM);
    EXPECT_EQ(twin->WaitExit(20s), 0);
    reference_end_s_ = swarmtwin::LoadSimResultFile(dir_ + "/reference.json").end_time_s;
    return p;
  }

  void ExpectSame(const TwinPicture& got, const TwinPicture& want) {
    const auto got_map = test::MapFromOt(*surface_, scenario_.config.coverage, got.map_ot);
    const auto want_map = test::MapFromOt(*surface_, scenario_.config.coverage, want.map_ot);
    EXPECT_EQ(test::DifferingCells(got_map, want_map, 0.0), 0u) << "maps differ";
    EXPECT_EQ(got.status.samples_accepted(), want.status.samples_accepted());
    EXPECT_EQ(got.status.phase(), want.status.phase());
    ASSERT_EQ(got.sources.size(), want.sources.size());
    for (std::size_t i = 0; i < got.sources.size(); ++i) {
      const auto& a = got.sources[i];
      const auto& b = want.sources[i];
      EXPECT_EQ(a.source_id(), b.source_id());
      EXPECT_EQ(a.uv().u_m(), b.uv().u_m()) << "source " << b.source_id();
      EXPECT_EQ(a.uv().v_m(), b.uv().v_m()) << "source " << b.source_id();
      EXPECT_EQ(a.peak_mps2(), b.peak_mps2()) << "source " << b.source_id();
      EXPECT_EQ(a.uncertainty_m(), b.uncertainty_m()) << "source " << b.source_id();
      EXPECT_EQ(a.confirmed_by(), b.confirmed_by()) << "source " << b.source_id();
      EXPECT_EQ(a.time_found_s(), b.time_found_s()) << "source " << b.source_id();
    }
    ASSERT_EQ(got.robots.size(), want.robots.size());
    for (std::size_t i = 0; i < got.robots.size(); ++i) {
      const auto& a = got.robots[i];
      const auto& b = want.robots[i];
      EXPECT_EQ(a.robot_id(), b.robot_id());
      EXPECT_EQ(a.seq(), b.seq()) << "robot " << b.robot_id();
      EXPECT_EQ(a.uv().u_m(), b.uv().u_m()) << "robot " << b.robot_id();
      EXPECT_EQ(a.uv().v_m(), b.uv().v_m()) << "robot " << b.robot_id();
      EXPECT_EQ(a.state(), b.state()) << "robot " << b.robot_id();
      EXPECT_EQ(a.seconds_in_state(), b.seconds_in_state()) << "robot " << b.robot_id();
      EXPECT_EQ(a.samples_sent(), b.samples_sent()) << "robot " << b.robot_id();
    }
  }

  sdds::Participant participant_;
  double reference_end_s_{0.0};
};
}  // namespace

TEST_F(CrashTest, TwinKilledRepeatedlyAtRandomMomentsEndsWithTheUninterruptedPicture) {
  const TwinPicture reference = Reference();
  ASSERT_GT(reference_end_s_, 0.0);
  const int kills = Kills();
  // The mission takes about 2 s of wall time per kill.
  const double wall_s = 2.0 * kills + 4.0;
  const double real_time_factor = reference_end_s_ / wall_s;
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> moment(0.3, wall_s - 1.0);
  std::uniform_real_distribution<double> downtime(0.0, 1.0);
  std::vector<double> kill_at;
  for (int i = 0; i < kills; ++i) kill_at.push_back(moment(rng));
  std::sort(kill_at.begin(), kill_at.end());

  auto twin = StartTwin("state", "twin-0.log", 0.2);
  auto sim = StartSim("crashed", real_time_factor);
  ASSERT_TRUE(test::WaitUntil([&] { return sim->Output().find("scenario") != std::string::npos; }, 30s));
  const auto t0 = Clock::now();
  int resumed = 0;
  std::printf("kills at wall s:");
  for (int i = 0; i < kills; ++i) {
    std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(kill_at[static_cast<std::size_t>(i)])));
    twin->Signal(SIGKILL);
    ASSERT_EQ(twin->WaitExit(10s), 128 + SIGKILL);
    if (i > 0 && twin->Output().find("resumed from") != std::string::npos) ++resumed;
    std::this_thread::sleep_for(std::chrono::duration<double>(downtime(rng)));
    std::printf(" %.2f", std::chrono::duration<double>(Clock::now() - t0).count());
    twin = StartTwin("state", "twin-" + std::to_string(i + 1) + ".log", 0.2);
  }
  std::printf("\n");
  ASSERT_TRUE(test::WaitUntil([&] { return Finished(*sim); }, 300s)) << sim->Output();
  const double mission_wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(test::WaitUntil([&] { return !test::ReadFileBytes(dir_ + "/crashed.ot").empty(); }, 10s));
  // The simulator is lockstep: the same seed gave the same mission.
  EXPECT_EQ(test::ReadFileBytes(dir_ + "/crashed.ot"), test::ReadFileBytes(dir_ + "/reference.ot"));
  const TwinPicture crashed = Picture(dir_ + "/crashed.ot", reference.status.samples_accepted());
  ExpectSame(crashed, reference);
  EXPECT_NE(twin->Output().find("resumed from"), std::string::npos) << twin->Output();
  if (twin->Output().find("resumed from") != std::string::npos) ++resumed;
  std::printf("| twin SIGKILLed %d times | mission %.0f s of mission time in %.1f s wall | %d of %d restarts resumed from a checkpoint | samples %llu | sources %zu |\n",
              kills, reference_end_s_, mission_wall_s, resumed, kills,
              static_cast<unsigned long long>(crashed.status.samples_accepted()), crashed.sources.size());
  sim->Signal(SIGTERM);
  twin->Signal(SIGTERM);
  EXPECT_EQ(twin->WaitExit(20s), 0) << twin->Output();
}

TEST_F(CrashTest, KillDuringACheckpointWriteResumesFromTheLastCompleteOne) {
  const TwinPicture reference = Reference();
  const std::string state = dir_ + "/state-midwrite";
  // Robots keep changing the model, so a checkpoint is due every 0.1 s.
  auto sim = StartSim("midwrite", reference_end_s_ / 15.0);
  std::unique_ptr<test::ChildProcess> twin;
  int attempts = 0;
  std::string temp_seen;
  const auto deadline = Clock::now() + 12s;
  while (temp_seen.empty() && Clock::now() < deadline) {
    ++attempts;
    twin = StartTwin("state-midwrite", "twin-midwrite-" + std::to_string(attempts) + ".log", 0.1);
    // A complete checkpoint first, so that the kill has one to fall back on.
    ASSERT_TRUE(test::WaitUntil([&] { return CompleteCheckpoints(state) > 0; }, 20s)) << twin->Output();
    const auto until = Clock::now() + 3s;
    while (Clock::now() < until) {
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(state, ec)) {
        const std::string name = entry.path().filename();
        if (name.ends_with(".ckpt.tmp")) {
          twin->Signal(SIGKILL);
          temp_seen = name;
          break;
        }
      }
      if (!temp_seen.empty()) break;
    }
    if (temp_seen.empty()) {
      twin->Signal(SIGKILL);
      twin->WaitExit(10s);
      continue;
    }
    twin->WaitExit(10s);
    // Landed mid-write only if the temporary file outlived the process.
    if (!std::filesystem::exists(state + "/" + temp_seen)) temp_seen.clear();
  }
  ASSERT_FALSE(temp_seen.empty()) << "no SIGKILL landed during a checkpoint write in " << attempts << " attempts";
  std::printf("| SIGKILL mid-write | after %d attempts | left behind %s (%zu bytes) |\n", attempts,
              temp_seen.c_str(), static_cast<std::size_t>(std::filesystem::file_size(state + "/" + temp_seen)));
  twin = StartTwin("state-midwrite", "twin-midwrite-restart.log", 0.1);
  ASSERT_TRUE(test::WaitUntil([&] { return Finished(*sim); }, 300s)) << sim->Output();
  ASSERT_TRUE(test::WaitUntil([&] { return !test::ReadFileBytes(dir_ + "/midwrite.ot").empty(); }, 10s));
  const TwinPicture after = Picture(dir_ + "/midwrite.ot", reference.status.samples_accepted());
  ExpectSame(after, reference);
  const std::string log = twin->Output();
  EXPECT_NE(log.find("resumed from"), std::string::npos) << log;
  EXPECT_EQ(log.find("checkpoint skipped"), std::string::npos) << log;
  // The next successful save removed the temporary file.
  EXPECT_FALSE(std::filesystem::exists(state + "/" + temp_seen));
  sim->Signal(SIGTERM);
  twin->Signal(SIGTERM);
  EXPECT_EQ(twin->WaitExit(20s), 0) << twin->Output();
}
