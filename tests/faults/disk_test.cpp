// Disk faults under the twin's state folder: a tiny tmpfs that fills up, the folder remounted
// read-only mid-mission, and truncated or bit-flipped checkpoints found at restart. The twin keeps
// serving and ingesting from memory, its status names the persistence error, the last good
// checkpoints are never replaced by partial ones, and a restart skips every damaged checkpoint
// with a log line naming the defect, resuming from the newest good one (or, when none is left,
// from the robots' transient-local history). The test runs in a private mount namespace
// (tests/isolated.sh), so its tmpfs mounts are its own.
#include "services/sim/scenario.hpp"
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"
#include "twin/model/checkpoint.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {
const std::string kScenario = test::ScenarioPath("scenario-1-short");

void Mount(const std::vector<std::string>& argv) {
  std::vector<std::string> full{"/usr/bin/mount"};
  full.insert(full.end(), argv.begin(), argv.end());
  const auto [code, output] = test::RunCommand(full, 10s);
  if (code != 0) throw std::runtime_error("mount failed: " + output);
}

// Every checkpoint file of the folder and its bytes.
std::map<std::string, std::string> Checkpoints(const std::string& dir) {
  std::map<std::string, std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".ckpt") files[entry.path().filename()] = test::ReadFileBytes(entry.path());
  }
  return files;
}

std::vector<std::string> TempFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().filename().string().ends_with(".tmp")) files.push_back(entry.path().filename());
  }
  return files;
}

void ExpectEveryCheckpointValid(const std::map<std::string, std::string>& files) {
  for (const auto& [name, bytes] : files) {
    const std::span<const std::uint8_t> span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    EXPECT_NO_THROW(swarmtwin::DecodeCheckpoint(span, name)) << name;
  }
}

class DiskTest : public test::TwinFixture {
 protected:
  DiskTest() : TwinFixture("disk", kScenario) {}
  void SetUp() override {
    TwinFixture::SetUp();
    state_ = dir_ + "/state";
    fs::create_directories(state_);
  }

  std::unique_ptr<test::ChildProcess> StartTwin(const std::string& log, double period_s = 0.2) {
    return TwinFixture::StartTwin(
        {"--state-dir", state_, "--checkpoint-period", std::to_string(period_s), "--lease", "600"}, log);
  }

  std::unique_ptr<test::ChildProcess> StartSim(double real_time_factor) {
    return std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kSimExecutable, "--scenario", kScenario, "--seed", "5", "--wait-for-twin",
                                 "30", "--real-time-factor", std::to_string(real_time_factor), "--linger",
                                 "120", "--replica-out", dir_ + "/replica.ot"},
        dir_ + "/sim.log");
  }

  swarmtwin::CoverageMap Replica() const {
    return test::MapFromOt(*surface_, scenario_.config.coverage, test::ReadFileBytes(dir_ + "/replica.ot"));
  }

  // Waits for the mission's end and for the twin to hold the replica's map, cell by cell.
  void ExpectTwinHoldsTheReplica(test::ChildProcess& sim) {
    ASSERT_TRUE(test::WaitUntil([&] { return sim.Output().find("finished at") != std::string::npos; }, 300s))
        << sim.Output();
    ASSERT_TRUE(test::WaitUntil([&] { return !test::ReadFileBytes(dir_ + "/replica.ot").empty(); }, 10s));
    const auto replica = Replica();
    sdds::QueryClient client(participant_);
    test::WaitForStatus(client, [&](const auto& s) { return s.covered_cells() == replica.covered_cells(); }, 60s,
                        "the twin to hold the replica's covered cells");
    const auto map = test::MapFromOt(*surface_, scenario_.config.coverage, test::ExportMap(client, 30s));
    EXPECT_EQ(test::DifferingCells(map, replica, 1e-6), 0u);
  }

  std::string state_;
  sdds::Participant participant_;
};
}  // namespace

TEST_F(DiskTest, FullAndReadOnlyDiskKeepTheTwinServingAndTheLastGoodCheckpointsIntact) {
  Mount({"-t", "tmpfs", "-o", "size=512k", "tmpfs", state_});
  auto twin = StartTwin("twin.log");
  auto sim = StartSim(30.0);  // well over a minute of wall time: the faults happen mid-mission
  sdds::QueryClient client(participant_);
  ASSERT_TRUE(test::WaitUntil([&] { return Checkpoints(state_).size() >= 2; }, 60s)) << twin->Output();

  struct Phase {
    std::string name;
    std::function<void()> inject;
    std::function<void()> heal;
    std::string error_text;
  };
  const std::string filler = state_ + "/filler";
  const std::vector<Phase> phases{
      {"disk full",
       [&] {
         std::ofstream out(filler, std::ios::binary);
         const std::string block(4096, 'x');
         while (out.write(block.data(), block.size())) {
         }
       },
       [&] { fs::remove(filler); }, "No space left on device"},
      {"read-only", [&] { Mount({"-o", "remount,ro", state_}); }, [&] { Mount({"-o", "remount,rw", state_}); },
       "Read-only file system"},
  };
  std::uint64_t failures_before = 0;
  for (const Phase& phase : phases) {
    const auto before = Checkpoints(state_);
    const auto accepted_before = test::QueryStatus(client).samples_accepted();
    phase.inject();
    const auto injected_at = Clock::now();
    const auto failing = test::WaitForStatus(
        client, [&](const auto& s) { return s.checkpoint_failures() > failures_before; }, 30s,
        "a checkpoint failure (" + phase.name + ")");
    const double detect_s = std::chrono::duration<double>(Clock::now() - injected_at).count();
    EXPECT_NE(failing.persistence_error().to_string().find(phase.error_text), std::string::npos)
        << phase.name << ": " << failing.persistence_error().to_string();
    // Serving from memory: queries answered, samples still accepted.
    const auto later = test::WaitForStatus(
        client, [&](const auto& s) { return s.samples_accepted() > accepted_before + 8; }, 30s,
        "samples accepted during " + phase.name);
    std::this_thread::sleep_for(2s);  // several failed attempts (back-off 1 s, 2 s)
    // The good checkpoints are untouched, nothing partial is left.
    const auto during = Checkpoints(state_);
    for (const auto& [name, bytes] : during) {
      if (before.count(name)) {
        EXPECT_EQ(bytes, before.at(name)) << name << " changed during " << phase.name;
      }
    }
    EXPECT_FALSE(during.empty());
    ExpectEveryCheckpointValid(during);
    EXPECT_TRUE(TempFiles(state_).empty()) << phase.name << " left a temporary file";
    const auto at_heal = test::QueryStatus(client);
    const double fault_s = std::chrono::duration<double>(Clock::now() - injected_at).count();
    phase.heal();
    const auto healed_at = Clock::now();
    const auto healed = test::WaitForStatus(
        client, [&](const auto& s) { return s.persistence_error().to_string().empty(); }, 90s,
        "checkpoints to succeed again after " + phase.name);
    const double recover_s = std::chrono::duration<double>(Clock::now() - healed_at).count();
    failures_before = healed.checkpoint_failures();
    std::printf("| %s | for %.1f s | detected in %.2f s | %llu failures so far | %llu samples accepted meanwhile | writes again %.2f s after the heal |\n",
                phase.name.c_str(), fault_s, detect_s, static_cast<unsigned long long>(healed.checkpoint_failures()),
                static_cast<unsigned long long>(at_heal.samples_accepted() - accepted_before), recover_s);
    (void)later;
  }
  EXPECT_NE(twin->Output().find("checkpoints are written again"), std::string::npos) << twin->Output();
  ExpectTwinHoldsTheReplica(*sim);
  ExpectEveryCheckpointValid(Checkpoints(state_));
  twin->Signal(SIGTERM);
  EXPECT_EQ(twin->WaitExit(20s), 0) << twin->Output();
}

TEST_F(DiskTest, DamagedCheckpointsAreSkippedWithTheirDefectAndTheNewestGoodOneIsUsed) {
  auto twin = StartTwin("twin-1.log", 0.3);
  auto sim = StartSim(200.0);
  ASSERT_TRUE(test::WaitUntil([&] { return sim->Output().find("finished at") != std::string::npos; }, 300s))
      << sim->Output();
  twin->Signal(SIGKILL);
  ASSERT_EQ(twin->WaitExit(10s), 128 + SIGKILL);
  auto files = Checkpoints(state_);
  ASSERT_EQ(files.size(), 3u);  // CheckpointStoreParams::keep
  std::vector<std::string> names;
  for (const auto& [name, bytes] : files) names.push_back(state_ + "/" + name);  // oldest first
  // The newest truncated, the one before it with one bit flipped in the payload.
  fs::resize_file(names[2], fs::file_size(names[2]) / 2);
  {
    std::fstream f(names[1], std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(40);
    char c = 0;
    f.read(&c, 1);
    c = static_cast<char>(c ^ 0x10);
    f.seekp(40);
    f.write(&c, 1);
  }
  twin = StartTwin("twin-2.log", 0.3);
  ASSERT_TRUE(test::WaitUntil([&] { return twin->Output().find("resumed from") != std::string::npos; }, 20s))
      << twin->Output();
  std::string log = twin->Output();
  EXPECT_NE(log.find("checkpoint skipped: " + names[2] + ": truncated"), std::string::npos) << log;
  EXPECT_NE(log.find("checkpoint skipped: " + names[1] + ": checksum mismatch"), std::string::npos) << log;
  EXPECT_NE(log.find("resumed from " + names[0]), std::string::npos) << log;
  ExpectTwinHoldsTheReplica(*sim);

  // Every checkpoint damaged: the twin starts empty, says so, and the robots' history refills it.
  twin->Signal(SIGKILL);
  ASSERT_EQ(twin->WaitExit(10s), 128 + SIGKILL);
  for (const auto& [name, bytes] : Checkpoints(state_)) fs::resize_file(state_ + "/" + name, 10);
  twin = StartTwin("twin-3.log", 0.3);
  ASSERT_TRUE(test::WaitUntil([&] { return twin->Output().find("no valid checkpoint") != std::string::npos; }, 20s))
      << twin->Output();
  log = twin->Output();
  EXPECT_NE(log.find("starting empty"), std::string::npos) << log;
  EXPECT_EQ(log.find("resumed from"), std::string::npos) << log;
  ExpectTwinHoldsTheReplica(*sim);
  sim->Signal(SIGTERM);
  twin->Signal(SIGTERM);
  EXPECT_EQ(twin->WaitExit(20s), 0) << twin->Output();
}
