#include "twin/service/checkpointer.hpp"

#include "services/geometry/surface.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace swarmtwin::twin {
namespace {

using namespace std::chrono_literals;
using Clock = Checkpointer::Clock;

class CheckpointerTest : public ::testing::Test {
 protected:
  CheckpointerTest()
      : dir_(std::filesystem::temp_directory_path() /
             ("swarmtwin-checkpointer-" + std::to_string(::getpid()) + "-" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())),
        surface_(4.0, 4.0, 4.0),
        model_(surface_, TwinModelParams{}) {
    std::filesystem::remove_all(dir_);
  }
  ~CheckpointerTest() override { std::filesystem::remove_all(dir_); }

  // The folder replaced by a file: every write into it fails (ENOTDIR), also for root.
  void BreakTheFolder() {
    std::filesystem::remove_all(dir_);
    std::ofstream(dir_) << "not a folder";
  }
  void MendTheFolder() {
    std::filesystem::remove(dir_);
    std::filesystem::create_directories(dir_);
  }

  std::filesystem::path dir_;
  CylinderSurface surface_;
  TwinModel model_;
};

TEST_F(CheckpointerTest, AFailedWriteIsCountedAndRetriedWithBackOffNotThrown) {
  const auto t0 = Clock::now();
  Checkpointer checkpointer(dir_, {.period = 10s, .first_retry = 1s, .max_retry = 4s}, t0);
  BreakTheFolder();
  EXPECT_TRUE(checkpointer.Due(t0 + 10s, 1));
  EXPECT_FALSE(checkpointer.Write(model_.Snapshot(), 1, t0 + 10s));
  PersistenceHealth health = checkpointer.health();
  EXPECT_EQ(health.checkpoint_failures, 1u);
  EXPECT_NE(health.last_error.find(dir_.string()), std::string::npos) << health.last_error;
  // Back-off: 1 s, then 2 s, then capped at 4 s.
  EXPECT_FALSE(checkpointer.Due(t0 + 10s + 999ms, 1));
  EXPECT_TRUE(checkpointer.Due(t0 + 11s, 1));
  EXPECT_FALSE(checkpointer.Write(model_.Snapshot(), 1, t0 + 11s));
  EXPECT_FALSE(checkpointer.Due(t0 + 12s + 999ms, 1));
  EXPECT_TRUE(checkpointer.Due(t0 + 13s, 1));
  EXPECT_FALSE(checkpointer.Write(model_.Snapshot(), 1, t0 + 13s));
  EXPECT_FALSE(checkpointer.Write(model_.Snapshot(), 1, t0 + 17s));
  EXPECT_FALSE(checkpointer.Due(t0 + 20s + 999ms, 1));  // 4 s, not 8 s
  EXPECT_TRUE(checkpointer.Due(t0 + 21s, 1));
  EXPECT_EQ(checkpointer.health().checkpoint_failures, 4u);
}

TEST_F(CheckpointerTest, TheErrorClearsOnceAWriteSucceedsAgain) {
  const auto t0 = Clock::now();
  Checkpointer checkpointer(dir_, {.period = 10s}, t0);
  BreakTheFolder();
  EXPECT_FALSE(checkpointer.Write(model_.Snapshot(), 1, t0));
  MendTheFolder();
  EXPECT_TRUE(checkpointer.Write(model_.Snapshot(), 1, t0 + 1s));
  const PersistenceHealth health = checkpointer.health();
  EXPECT_EQ(health.checkpoint_failures, 1u);
  EXPECT_EQ(health.checkpoints_written, 1u);
  EXPECT_EQ(health.last_error, "");
  EXPECT_EQ(checkpointer.store().List().size(), 1u);
  // Nothing changed since: not due even after the period.
  EXPECT_FALSE(checkpointer.Due(t0 + 1h, 1));
  EXPECT_TRUE(checkpointer.Due(t0 + 1h, 2));
}

}  // namespace
}  // namespace swarmtwin::twin
