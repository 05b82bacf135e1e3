// The recorder's files: a channel per (topic, writer) with its metadata, rotation by size and by
// duration into files that each stand alone, and loss on a full disk counted, not fatal.
#include "clients/recorder/recording.hpp"

#include "services/mcap/reader.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

namespace swarmtwin::recorder {
namespace {

namespace fs = std::filesystem;
constexpr std::uint64_t kS = 1'000'000'000ull;

class RecordingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("recording_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  RecordingOptions Options() const {
    RecordingOptions o;
    o.path = dir_ / "mission.mcap";
    o.chunk_bytes = 512;
    o.idl_text = "module m { struct A { long x; }; };";
    o.header = {{"mission_id", "7"}};
    return o;
  }
  static void Record(Recording& r, std::uint64_t i, std::string_view guid = "01.02|0.0.1.3") {
    const std::uint8_t cdr[8] = {0, 1, 0, 0, static_cast<std::uint8_t>(i), 0, 0, 0};
    r.Record({.topic = "swarmtwin/robot/state", .type_name = "m::A", .writer_guid = guid, .sequence = i,
              .receive_time_ns = 100 * kS + i * kS / 10, .source_time_ns = 99 * kS, .cdr = cdr});
  }
  static std::uint64_t MessagesIn(const fs::path& path) {
    const mcap::File file(path);
    const mcap::Reader reader(file.bytes(), path.string());
    std::uint64_t n = 0;
    reader.ForEachMessage([&](const mcap::MessageView&, const mcap::Position&) { return ++n, true; });
    return n;
  }
  fs::path dir_;
};

TEST_F(RecordingTest, EachWriterGetsAChannelWithItsGuidAndTheFileItsMetadata) {
  {
    Recording recording(Options());
    Record(recording, 1, "01.02|0.0.1.3");
    Record(recording, 2, "01.03|0.0.1.3");
    Record(recording, 3, "01.02|0.0.1.3");
    recording.Close("done");
    EXPECT_EQ(recording.counts().messages, 3u);
  }
  const mcap::File file(dir_ / "mission.mcap");
  const mcap::Reader reader(file.bytes(), "mission.mcap");
  ASSERT_TRUE(reader.complete());
  ASSERT_EQ(reader.channels().size(), 2u);
  EXPECT_EQ(reader.schemas().size(), 1u);
  EXPECT_EQ(reader.channels().begin()->second.metadata.at("writer_guid"), "01.02|0.0.1.3");
  ASSERT_EQ(reader.metadata().size(), 2u);
  EXPECT_EQ(reader.metadata()[0].name, "swarmtwin");
  EXPECT_EQ(reader.metadata()[0].values.at("mission_id"), "7");
  EXPECT_EQ(reader.metadata()[1].name, "recording");
  EXPECT_EQ(reader.metadata()[1].values.at("reason"), "done");
  reader.ForEachMessage([](const mcap::MessageView& m, const mcap::Position&) {
    EXPECT_EQ(m.publish_time_ns, 99 * kS);
    return true;
  });
}

TEST_F(RecordingTest, RotationBySizeWritesStandAloneParts) {
  auto options = Options();
  options.max_bytes = 2000;
  std::vector<fs::path> files;
  {
    Recording recording(options);
    for (std::uint64_t i = 0; i < 400; ++i) Record(recording, i);
    recording.Close("done");
    files = recording.files();
    EXPECT_EQ(recording.counts().lost, 0u);
  }
  ASSERT_GT(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "mission.mcap");
  EXPECT_EQ(files[1].filename(), "mission-001.mcap");
  std::uint64_t total = 0;
  for (const auto& f : files) total += MessagesIn(f);  // each part opens alone: schemas and channels in it
  EXPECT_EQ(total, 400u);
}

TEST_F(RecordingTest, RotationByDurationStartsANewFileAfterIt) {
  auto options = Options();
  options.max_duration = std::chrono::seconds(10);
  Recording recording(options);
  for (std::uint64_t i = 0; i < 250; ++i) Record(recording, i);  // 25 s of receive time
  recording.Close("done");
  EXPECT_EQ(recording.files().size(), 3u);
}

TEST_F(RecordingTest, AFullDiskLosesCountedMessagesAndTheRecordingGoesOn) {
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto handler = std::signal(SIGXFSZ, SIG_IGN);
  RecordingCounts counts;
  {
    Recording recording(Options());
    rlimit limit = old;
    limit.rlim_cur = 3000;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
    for (std::uint64_t i = 0; i < 300; ++i) Record(recording, i);
    EXPECT_FALSE(recording.last_error().empty());
    // Space again: the next chunks are written.
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
    const auto before = recording.counts().messages;
    for (std::uint64_t i = 300; i < 400; ++i) Record(recording, i);
    recording.Close("done");
    counts = recording.counts();
    EXPECT_GT(counts.messages, before);
    EXPECT_TRUE(recording.last_error().empty()) << recording.last_error();
  }
  std::signal(SIGXFSZ, handler);
  EXPECT_GT(counts.lost, 0u);
  EXPECT_EQ(counts.messages + counts.lost, 400u);
  EXPECT_EQ(MessagesIn(dir_ / "mission.mcap"), counts.messages);
}

}  // namespace
}  // namespace swarmtwin::recorder
