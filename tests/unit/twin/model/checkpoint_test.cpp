#include "twin/model/checkpoint.hpp"

#include "services/common/error.hpp"
#include "tests/fuzz/fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace swarmtwin {
namespace {

using std::chrono::seconds;
using ::testing::HasSubstr;

const MissionId kMission{7};
const SteadyTime kT0 = SteadyTime{} + std::chrono::hours(1);

TwinModelParams Params(MissionId mission = kMission) {
  TwinModelParams params;
  params.mission_id = mission;
  return params;
}

std::vector<std::uint8_t> ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

class CheckpointTest : public ::testing::Test {
 protected:
  CheckpointTest() : surface_(4.0, 4.0, 4.0) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = std::filesystem::temp_directory_path() /
                 ("swarmtwin_checkpoint_test_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(directory_);
  }
  ~CheckpointTest() override { std::filesystem::remove_all(directory_); }

  SampleRecord Sample(std::uint32_t robot, std::uint64_t seq, Uv uv_S) const {
    SampleRecord s;
    s.robot_id = RobotId(robot);
    s.mission_id = kMission;
    s.seq = seq;
    s.mission_time_s = static_cast<double>(seq);
    s.uv_S = uv_S;
    s.p_W = surface_.PointAt(uv_S);
    s.amplitude_mps2 = 2e-4;
    return s;
  }

  std::vector<SampleRecord> Samples(std::size_t count, std::uint64_t seed,
                                    std::uint64_t first_seq = 0) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> along(0.0, 4.0);
    std::vector<SampleRecord> samples;
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t robot = 1 + static_cast<std::uint32_t>(i % 2);
      samples.push_back(Sample(robot, first_seq + i / 2, Uv(along(rng), along(rng))));
    }
    return samples;
  }

  // A model with something in every part of the state.
  void Populate(TwinModel& model) const {
    std::vector<SampleRecord> samples = Samples(400, 21);
    samples.erase(samples.begin() + 100);  // a hole in robot 1's sequence
    for (const SampleRecord& s : samples) model.IngestSample(s, kT0);
    model.IngestSample(samples[5], kT0);  // a duplicate
    SampleRecord bad = samples[7];
    bad.amplitude_mps2 = -1.0;
    model.IngestSample(bad, kT0);  // a rejection
    for (std::uint32_t robot = 1; robot <= 3; ++robot) {
      RobotStateRecord state;
      state.robot_id = RobotId(robot);
      state.mission_id = kMission;
      state.seq = 4;
      state.mission_time_s = 150.0;
      state.uv_S = Uv(1.0, 0.5 * robot);
      state.p_W = surface_.PointAt(state.uv_S);
      state.heading_rad = 0.25 * robot;
      state.control_state = ControlState::kPso;
      state.niche_partner = RobotId(robot % 3 + 1);
      state.seconds_in_state[0] = 100.0;
      state.seconds_in_state[1] = 50.0 + robot;
      model.IngestState(state, kT0);
    }
    SourceReportRecord report;
    report.mission_id = kMission;
    report.robot_id = RobotId(1);
    report.seq = 0;
    report.confirmed = true;
    report.mission_time_s = 120.0;
    report.uv_S = Uv(2.0, 3.0);
    report.p_W = surface_.PointAt(report.uv_S);
    report.peak_mps2 = 5e-4;
    report.niche_members = {RobotId(1), RobotId(2)};
    model.IngestReport(report, kT0);
    report.robot_id = RobotId(3);
    report.confirmed = false;
    report.niche_members.clear();
    report.uv_S = Uv(0.5, 3.5);
    report.p_W = surface_.PointAt(report.uv_S);
    model.IngestReport(report, kT0);  // pending
    model.Apply(MissionCommandRecord{{MissionCommandKind::kPause}, kMission});
  }

  static void ExpectSameState(const TwinModel& a, const TwinModel& b) {
    ASSERT_EQ(a.map().cell_count(), b.map().cell_count());
    for (std::size_t i = 0; i < a.map().cell_count(); ++i) {
      ASSERT_EQ(a.map().certainty(i), b.map().certainty(i)) << "cell " << i;
    }
    const MissionStatus sa = a.status();
    const MissionStatus sb = b.status();
    EXPECT_EQ(sa.phase, sb.phase);
    EXPECT_EQ(sa.covered_cells, sb.covered_cells);
    EXPECT_EQ(sa.elapsed_s, sb.elapsed_s);
    EXPECT_EQ(sa.time_complete_s, sb.time_complete_s);
    EXPECT_EQ(sa.sources_confirmed, sb.sources_confirmed);
    EXPECT_EQ(sa.pending_reports, sb.pending_reports);
    EXPECT_EQ(sa.robots_total, sb.robots_total);
    EXPECT_EQ(sa.seconds_by_state, sb.seconds_by_state);
    EXPECT_EQ(sa.ingest.samples_accepted, sb.ingest.samples_accepted);
    EXPECT_EQ(sa.ingest.samples_duplicate, sb.ingest.samples_duplicate);
    EXPECT_EQ(sa.ingest.samples_missing, sb.ingest.samples_missing);
    EXPECT_EQ(sa.ingest.sample_gaps, sb.ingest.sample_gaps);
    EXPECT_EQ(sa.ingest.rejected_by_reason, sb.ingest.rejected_by_reason);
    ASSERT_EQ(a.sources().size(), b.sources().size());
    for (std::size_t i = 0; i < a.sources().size(); ++i) {
      EXPECT_EQ(a.sources()[i].id, b.sources()[i].id);
      EXPECT_EQ(a.sources()[i].uv_S, b.sources()[i].uv_S);
      EXPECT_EQ(a.sources()[i].uncertainty_m, b.sources()[i].uncertainty_m);
      EXPECT_EQ(a.sources()[i].confirmed_by, b.sources()[i].confirmed_by);
      EXPECT_EQ(a.sources()[i].time_found_s, b.sources()[i].time_found_s);
    }
    const std::vector<RobotView> ra = a.robots();
    const std::vector<RobotView> rb = b.robots();
    ASSERT_EQ(ra.size(), rb.size());
    for (std::size_t i = 0; i < ra.size(); ++i) {
      EXPECT_EQ(ra[i].state.robot_id, rb[i].state.robot_id);
      EXPECT_EQ(ra[i].state.seq, rb[i].state.seq);
      EXPECT_EQ(ra[i].state.uv_S, rb[i].state.uv_S);
      EXPECT_EQ(ra[i].state.p_W, rb[i].state.p_W);
      EXPECT_EQ(ra[i].state.heading_rad, rb[i].state.heading_rad);
      EXPECT_EQ(ra[i].state.niche_partner, rb[i].state.niche_partner);
      EXPECT_EQ(ra[i].state.seconds_in_state, rb[i].state.seconds_in_state);
    }
  }

  CylinderSurface surface_;
  std::filesystem::path directory_;
};

TEST(Crc32Test, MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  const std::vector<std::uint8_t> bytes(text.begin(), text.end());
  EXPECT_EQ(Crc32(bytes), 0xCBF43926U);
}

TEST_F(CheckpointTest, RoundTripEqualsTheOriginalCellByCell) {
  TwinModel original(surface_, Params());
  Populate(original);
  const std::vector<std::uint8_t> bytes = EncodeCheckpoint(original.Snapshot());
  TwinModel restored(surface_, Params());
  restored.Restore(DecodeCheckpoint(bytes, "memory"));
  ExpectSameState(original, restored);
  EXPECT_EQ(restored.phase(), MissionPhase::kPaused);
  EXPECT_EQ(restored.status().robots_lost, 3U);  // until heard again
  EXPECT_GT(restored.version(), original.version());
  EXPECT_EQ(restored.TilesChangedSince(original.version()).size(), 9U);  // all republished
  // Encoding is deterministic: the restored model encodes to the same state again.
  TwinModel again(surface_, Params());
  again.Restore(DecodeCheckpoint(EncodeCheckpoint(restored.Snapshot()), "memory"));
  ExpectSameState(restored, again);
}

TEST_F(CheckpointTest, ReplayAfterRestoreGivesTheSameMapAndCountsDuplicates) {
  const std::vector<SampleRecord> first = Samples(300, 4);
  const std::vector<SampleRecord> second = Samples(300, 9, 150);
  TwinModel reference(surface_, Params());
  for (const SampleRecord& s : first) reference.IngestSample(s, kT0);
  for (const SampleRecord& s : second) reference.IngestSample(s, kT0);

  TwinModel before_crash(surface_, Params());
  for (const SampleRecord& s : first) before_crash.IngestSample(s, kT0);
  const std::vector<std::uint8_t> bytes = EncodeCheckpoint(before_crash.Snapshot());
  TwinModel after_restart(surface_, Params());
  after_restart.Restore(DecodeCheckpoint(bytes, "memory"));
  // DDS history replays everything after the restart: old and new samples.
  for (const SampleRecord& s : first) after_restart.IngestSample(s, kT0);
  for (const SampleRecord& s : second) after_restart.IngestSample(s, kT0);

  for (std::size_t i = 0; i < reference.map().cell_count(); ++i) {
    ASSERT_EQ(reference.map().certainty(i), after_restart.map().certainty(i)) << "cell " << i;
  }
  EXPECT_EQ(after_restart.counters().samples_duplicate, first.size());
  EXPECT_EQ(after_restart.counters().samples_accepted, reference.counters().samples_accepted);
}

TEST_F(CheckpointTest, TruncatedBytesAreRejectedWithAMessage) {
  TwinModel model(surface_, Params());
  Populate(model);
  std::vector<std::uint8_t> bytes = EncodeCheckpoint(model.Snapshot());
  bytes.resize(bytes.size() / 2);
  try {
    DecodeCheckpoint(bytes, "ckpt-a");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_THAT(e.what(), HasSubstr("ckpt-a: truncated: the header gives"));
  }
  bytes.resize(10);
  try {
    DecodeCheckpoint(bytes, "ckpt-b");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ckpt-b: truncated: 10 bytes"));
  }
}

TEST_F(CheckpointTest, FlippedBitIsRejectedByTheChecksum) {
  TwinModel model(surface_, Params());
  Populate(model);
  std::vector<std::uint8_t> bytes = EncodeCheckpoint(model.Snapshot());
  bytes[bytes.size() / 2] ^= 0x10;
  try {
    DecodeCheckpoint(bytes, "ckpt");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ckpt: checksum mismatch: stored crc32"));
  }
}

TEST_F(CheckpointTest, ForeignFileAndOtherVersionAreRejected) {
  std::vector<std::uint8_t> foreign(64, 'x');
  try {
    DecodeCheckpoint(foreign, "notes.txt");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("notes.txt: not a swarmtwin checkpoint"));
  }
  TwinModel model(surface_, Params());
  std::vector<std::uint8_t> bytes = EncodeCheckpoint(model.Snapshot());
  bytes[8] = 9;  // format version, little-endian low byte
  try {
    DecodeCheckpoint(bytes, "ckpt");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ckpt: format version 9 is not supported; expected " + std::to_string(kCheckpointFormatVersion)));
  }
}

TEST_F(CheckpointTest, StoreKeepsTheNewestCheckpoints) {
  CheckpointStore store(directory_, CheckpointStoreParams{.keep = 3});
  TwinModel model(surface_, Params());
  std::vector<std::filesystem::path> saved;
  for (std::uint64_t i = 0; i < 5; ++i) {
    model.IngestSample(Sample(1, i, Uv(0.5 + 0.6 * i, 1.0)), kT0);
    saved.push_back(store.Save(model));
  }
  const std::vector<std::filesystem::path> listed = store.List();
  ASSERT_EQ(listed.size(), 3U);
  EXPECT_EQ(listed[0], saved[4]);
  EXPECT_EQ(listed[2], saved[2]);
  EXPECT_EQ(saved[4].filename().string(), "twin-000000000005.ckpt");
  for (const auto& entry : std::filesystem::directory_iterator(directory_)) {
    EXPECT_EQ(entry.path().extension(), ".ckpt") << entry.path();  // no temporary left over
  }
}

TEST_F(CheckpointTest, SaveRemovesTemporaryFilesACrashLeftBehind) {
  CheckpointStore store(directory_);
  const std::filesystem::path stale = directory_ / ".twin-000000000001.ckpt.tmp";
  WriteBytes(stale, {1, 2, 3});
  TwinModel model(surface_, Params());
  store.Save(model);
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_EQ(store.List().size(), 1U);
}

TEST_F(CheckpointTest, LoadSkipsACorruptNewestCheckpointAndUsesThePreviousOne) {
  CheckpointStore store(directory_);
  TwinModel model(surface_, Params());
  Populate(model);
  store.Save(model);
  TwinModel older_state(surface_, Params());
  older_state.Restore(model.Snapshot());
  for (const SampleRecord& s : Samples(50, 99, 1000)) model.IngestSample(s, kT0);
  const std::filesystem::path newest = store.Save(model);
  std::vector<std::uint8_t> bytes = ReadBytes(newest);
  bytes.resize(bytes.size() - 7);  // a torn write
  WriteBytes(newest, bytes);

  TwinModel restarted(surface_, Params());
  const CheckpointLoadReport report = store.LoadNewest(restarted);
  ASSERT_TRUE(report.loaded.has_value());
  EXPECT_EQ(report.loaded->filename().string(), "twin-000000000001.ckpt");
  ASSERT_EQ(report.skipped.size(), 1U);
  EXPECT_THAT(report.skipped[0], HasSubstr(newest.string() + ": truncated"));
  ExpectSameState(older_state, restarted);
}

TEST_F(CheckpointTest, LoadSkipsACheckpointOfAnotherMission) {
  CheckpointStore store(directory_);
  TwinModel other(surface_, Params(MissionId(3)));
  store.Save(other);
  TwinModel model(surface_, Params());
  const CheckpointLoadReport report = store.LoadNewest(model);
  EXPECT_FALSE(report.loaded.has_value());
  ASSERT_EQ(report.skipped.size(), 1U);
  EXPECT_THAT(report.skipped[0], HasSubstr("the snapshot is for mission 3; this twin runs mission 7"));
}

TEST_F(CheckpointTest, LoadWithEveryCheckpointCorruptLeavesTheModelUnchanged) {
  CheckpointStore store(directory_);
  TwinModel model(surface_, Params());
  Populate(model);
  for (int i = 0; i < 2; ++i) {
    const std::filesystem::path path = store.Save(model);
    std::vector<std::uint8_t> bytes = ReadBytes(path);
    bytes[40 + i] ^= 0xFF;
    WriteBytes(path, bytes);
  }
  TwinModel fresh(surface_, Params());
  const CheckpointLoadReport report = store.LoadNewest(fresh);
  EXPECT_FALSE(report.loaded.has_value());
  ASSERT_EQ(report.skipped.size(), 2U);
  EXPECT_THAT(report.skipped[0], HasSubstr("twin-000000000002.ckpt: checksum mismatch"));
  EXPECT_THAT(report.skipped[1], HasSubstr("twin-000000000001.ckpt: checksum mismatch"));
  EXPECT_EQ(fresh.phase(), MissionPhase::kPending);
  EXPECT_EQ(fresh.counters().samples_accepted, 0U);
  EXPECT_EQ(fresh.map().covered_cells(), 0U);
}

TEST_F(CheckpointTest, RestoreRefusesANegativeMissionTimeAndChangesNothing) {
  // Found by fuzzing: a checkpoint with elapsed_s = -5 (CRC fixed up) was restored.
  TwinModel model(surface_, Params());
  TwinModelSnapshot snapshot = model.Snapshot();
  snapshot.elapsed_s = -5.0;
  const std::uint64_t version = model.version();
  try {
    model.Restore(DecodeCheckpoint(EncodeCheckpoint(snapshot), "memory"));
    ADD_FAILURE() << "a negative mission time was restored";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("a mission time is negative or not finite (elapsed_s -5"));
  }
  EXPECT_EQ(model.version(), version);
}

TEST_F(CheckpointTest, TheFuzzRegressionInputOfANegativeMissionTimeStillReachesRestore) {
  // tests/fuzz/regressions/checkpoint/: one mode byte (bit 0: the harness fixes the CRC), then the
  // file. fuzz_make_seeds writes it with EncodeCheckpoint; after a format change, rerun it.
  std::ifstream in(SWARMTWIN_SOURCE_DIR "/tests/fuzz/regressions/checkpoint/negative-elapsed-time-fixed-crc",
                   std::ios::binary);
  ASSERT_TRUE(in) << "the regression input is missing";
  const std::vector<std::uint8_t> input{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_GT(input.size(), 5u);
  ASSERT_EQ(input[0] & 1, 1) << "the harness must fix its CRC";
  const std::vector<std::uint8_t> file(input.begin() + 1, input.end());
  TwinModelSnapshot snapshot;
  ASSERT_NO_THROW(snapshot = DecodeCheckpoint(file, "regression"))
      << "the decoder refuses it before Restore: rerun fuzz_make_seeds tests/fuzz/corpus";
  TwinModel model(fuzz::Surface(), fuzz::ModelParams());  // the harness's twin
  try {
    model.Restore(snapshot);
    ADD_FAILURE() << "a negative mission time was restored";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("a mission time is negative or not finite (elapsed_s -5"));
  }
}

TEST_F(CheckpointTest, LoadFromAnEmptyFolderLoadsNothing) {
  CheckpointStore store(directory_);
  TwinModel model(surface_, Params());
  const CheckpointLoadReport report = store.LoadNewest(model);
  EXPECT_FALSE(report.loaded.has_value());
  EXPECT_TRUE(report.skipped.empty());
}

TEST_F(CheckpointTest, InvalidStoreParamsThrow) {
  try {
    CheckpointStore store(directory_, CheckpointStoreParams{.keep = 0});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("CheckpointStoreParams.keep = 0 is not valid"));
  }
  try {
    CheckpointStore store(directory_, CheckpointStoreParams{.prefix = "a/b"});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("CheckpointStoreParams.prefix = \"a/b\" is not valid"));
  }
}

}  // namespace
}  // namespace swarmtwin
