// The model rebuilt from a recording: a whole replay equals the records fed straight into a
// model, the model at T equals the records up to T fed straight in (from any seek point), and the
// seek points survive in the .seek file, which is rebuilt when it no longer fits.
#include "twin/history/mission_history.hpp"

#include "services/common/error.hpp"
#include "services/dds/endpoint.hpp"
#include "services/dds/raw_endpoint.hpp"
#include "services/mcap/reader.hpp"
#include "services/mcap/writer.hpp"
#include "services/wire/twin_wire.hpp"

#include "idl/idl_text.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace swarmtwin::twin {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

const MissionId kMission{7};
// Two robots, one writer (participant) each: the GUID prefix names the incarnation.
const std::string kGuid[2] = {"01.0f.00.00.00.00.00.00.00.00.00.01|0.0.1.3", "01.0f.00.00.00.00.00.00.00.00.00.02|0.0.1.3"};

template <typename T>
Bytes Cdr(const T& value) {
  typename dds::TopicTraits<T>::PubSubType type;
  const std::uint32_t size = type.getSerializedSizeProvider(const_cast<T*>(&value))();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(const_cast<T*>(&value), &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

/// A recorded message and the record it stands for, so the test can feed either way.
struct Entry {
  dds::TopicId topic;
  int robot;  // 0 or 1
  double time_s;
  Bytes cdr;
};

class MissionHistoryTest : public ::testing::Test {
 protected:
  MissionHistoryTest() : surface_(4.0, 1.0, 0.6) {
    params_.mission_id = kMission;
    dir_ = fs::temp_directory_path() / ("mission_history_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    MakeEntries();
    WriteRecording(dir_ / "mission.mcap");
  }
  ~MissionHistoryTest() override { fs::remove_all(dir_); }

  void MakeEntries() {
    for (int step = 0; step < 100; ++step) {
      const double t = static_cast<double>(step);
      for (int robot = 0; robot < 2; ++robot) {
        const double u = 0.05 + 0.009 * step;
        const double v = robot == 0 ? 0.15 : 0.45;
        msg::VibrationSampleBatch batch;
        batch.robot_id(static_cast<std::uint32_t>(robot + 1));
        batch.mission_id(kMission.value());
        batch.batch_seq(static_cast<std::uint64_t>(step + 1));
        msg::VibrationSample s;
        s.seq(static_cast<std::uint64_t>(step + 1));
        s.mission_time_s(t);
        const Eigen::Vector3d p = surface_.PointAt(Uv(u, v));
        s.p_W().x(p.x());
        s.p_W().y(p.y());
        s.p_W().z(p.z());
        s.uv().u_m(u);
        s.uv().v_m(v);
        s.amplitude_mps2(1e-4);
        batch.samples().push_back(s);
        entries_.push_back({dds::TopicId::kSamples, robot, t, Cdr(batch)});
        msg::RobotState state;
        state.robot_id(static_cast<std::uint32_t>(robot + 1));
        state.mission_id(kMission.value());
        state.seq(static_cast<std::uint64_t>(step + 1));
        state.mission_time_s(t);
        state.p_W(s.p_W());
        state.uv(s.uv());
        state.niche_partner(msg::NO_ROBOT);
        entries_.push_back({dds::TopicId::kRobotState, robot, t, Cdr(state)});
      }
      if (step == 40 || step == 60) {
        msg::MissionCommand command;
        command.mission_id(kMission.value());
        command.command_id(static_cast<std::uint64_t>(step));
        command.kind(step == 40 ? msg::COMMAND_KIND_PAUSE : msg::COMMAND_KIND_RESUME);
        entries_.push_back({dds::TopicId::kCommand, 0, t, Cdr(command)});
      }
    }
  }

  void WriteRecording(const fs::path& path, std::size_t entries = SIZE_MAX) {
    mcap::Writer writer(path, mcap::WriterOptions{.chunk_size_bytes = 2048});
    const std::string idl = idl::kIdlText;
    std::map<dds::TopicId, std::uint16_t> schemas;
    std::map<std::pair<dds::TopicId, int>, std::uint16_t> channels;
    std::uint64_t log_ns = 1'000'000'000'000ull;
    for (std::size_t i = 0; i < std::min(entries, entries_.size()); ++i) {
      const auto& e = entries_[i];
      if (!schemas.contains(e.topic)) {
        schemas[e.topic] = writer.AddSchema(dds::TypeNameOf(e.topic), "omgidl", Bytes(idl.begin(), idl.end()));
      }
      const auto key = std::make_pair(e.topic, e.robot);
      if (!channels.contains(key)) {
        channels[key] = writer.AddChannel(schemas[e.topic], std::string(dds::TopicName(e.topic)), "cdr",
                                          {{"writer_guid", kGuid[e.robot]}});
      }
      log_ns += 10'000'000;  // 10 ms apart: leases never expire
      writer.Write({.channel_id = channels[key], .log_time_ns = log_ns, .data = e.cdr});
    }
    writer.Close();
  }

  /// The records with mission time <= t fed straight into a model, as the live twin ingests them.
  std::unique_ptr<TwinModel> Straight(double t_s) const {
    auto model = std::make_unique<TwinModel>(surface_, params_);
    std::uint64_t log_ns = 1'000'000'000'000ull;
    for (const auto& e : entries_) {
      log_ns += 10'000'000;
      if (e.time_s > t_s) break;
      const SteadyTime now{std::chrono::nanoseconds(log_ns)};
      const std::uint64_t incarnation = e.robot == 0 ? Incarnation(0) : Incarnation(1);
      if (e.topic == dds::TopicId::kSamples) {
        for (auto record : wire::FromMsg(*dds::DecodeRaw<msg::VibrationSampleBatch>(e.cdr))) {
          record.incarnation = incarnation;
          model->IngestSample(record, now);
        }
      } else if (e.topic == dds::TopicId::kRobotState) {
        auto record = wire::FromMsg(*dds::DecodeRaw<msg::RobotState>(e.cdr));
        record.incarnation = incarnation;
        model->IngestState(record, now);
      } else {
        model->Apply(wire::FromMsg(*dds::DecodeRaw<msg::MissionCommand>(e.cdr)));
      }
    }
    return model;
  }
  static std::uint64_t Incarnation(int robot) {
    std::uint8_t prefix[12] = {0x01, 0x0f, 0, 0, 0, 0, 0, 0, 0, 0, 0, static_cast<std::uint8_t>(robot + 1)};
    return dds::IncarnationOfPrefix(prefix);
  }
  static void ExpectSame(const TwinModel& got, const TwinModel& want, const std::string& what) {
    EXPECT_EQ(got.ExportOt(), want.ExportOt()) << what;
    EXPECT_EQ(got.status().covered_cells, want.status().covered_cells) << what;
    EXPECT_EQ(got.status().phase, want.status().phase) << what;
    EXPECT_EQ(got.counters().samples_accepted, want.counters().samples_accepted) << what;
    ASSERT_EQ(got.robots().size(), want.robots().size()) << what;
    for (std::size_t i = 0; i < got.robots().size(); ++i) {
      EXPECT_EQ(got.robots()[i].state.seq, want.robots()[i].state.seq) << what;
    }
  }

  CylinderSurface surface_;
  TwinModelParams params_;
  fs::path dir_;
  std::vector<Entry> entries_;
};

TEST_F(MissionHistoryTest, AWholeReplayEqualsTheRecordsFedStraightIn) {
  const history::RecordingFile file(dir_ / "mission.mcap");
  const MissionHistory history(file, surface_, params_, {.seek_interval_s = 10, .use_seek_file = false});
  FeedCounts counts;
  const auto model = history.Replay(&counts);
  ExpectSame(*model, *Straight(INFINITY), "whole replay");
  EXPECT_EQ(counts.samples, 200u);
  EXPECT_EQ(counts.undecodable, 0u);
  EXPECT_GT(model->status().covered_cells, 0u);
  EXPECT_DOUBLE_EQ(history.end_s(), 99.0);
}

TEST_F(MissionHistoryTest, TheModelAtTEqualsTheRecordsUpToTFromAnySeekPoint) {
  const history::RecordingFile file(dir_ / "mission.mcap");
  const MissionHistory history(file, surface_, params_, {.seek_interval_s = 10, .use_seek_file = false});
  EXPECT_GE(history.seek_points(), 8u);
  for (const double t : {0.0, 0.5, 7.0, 10.0, 33.3, 45.0, 60.0, 61.0, 98.9, 99.0, 1e6}) {
    ExpectSame(*history.At(t), *Straight(t), "at " + std::to_string(t));
  }
  EXPECT_EQ(history.At(45)->phase(), MissionPhase::kPaused);
  EXPECT_THROW(history.At(-1), Error);
  EXPECT_THROW(history.At(NAN), Error);
}

TEST_F(MissionHistoryTest, SeekPointsAreKeptBesideTheRecordingAndRebuiltWhenTheyNoLongerFit) {
  const fs::path path = dir_ / "mission.mcap";
  {
    const history::RecordingFile file(path);
    const MissionHistory history(file, surface_, params_, {.seek_interval_s = 10});
    EXPECT_EQ(history.seek_source(), "built");
  }
  ASSERT_TRUE(fs::exists(path.string() + ".seek"));
  {
    const history::RecordingFile file(path);
    const MissionHistory history(file, surface_, params_, {.seek_interval_s = 10});
    EXPECT_EQ(history.seek_source().rfind("loaded", 0), 0u) << history.seek_source();
    ExpectSame(*history.At(55), *Straight(55), "at 55 from the seek file");
  }
  // Another interval does not fit the file: rebuilt (and rewritten).
  {
    const history::RecordingFile file(path);
    const MissionHistory history(file, surface_, params_, {.seek_interval_s = 20});
    EXPECT_EQ(history.seek_source(), "built");
  }
  // A shorter recording under the same name: the old seek file is stale and rebuilt.
  WriteRecording(path, entries_.size() / 2);
  const history::RecordingFile file(path);
  const MissionHistory history(file, surface_, params_, {.seek_interval_s = 20});
  EXPECT_EQ(history.seek_source(), "built");
  EXPECT_LT(history.end_s(), 99.0);
  // A damaged seek file (a byte of its checkpoints flipped) is rebuilt too, never trusted.
  {
    const mcap::File seek(path.string() + ".seek");
    const mcap::Reader reader(seek.bytes(), "seek");
    ASSERT_FALSE(reader.chunks().empty());
    const auto& chunk = reader.chunks().front();
    std::fstream f(path.string() + ".seek", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(chunk.chunk_start_offset + chunk.chunk_length - 10));
    f.put('\x7f');
  }
  const history::RecordingFile again(path);
  EXPECT_EQ(MissionHistory(again, surface_, params_, {.seek_interval_s = 20}).seek_source(), "built");
}

TEST_F(MissionHistoryTest, ARecordingOfAnotherWireContractIsRefusedNamingTheDifference) {
  const fs::path path = dir_ / "other.mcap";
  {
    mcap::Writer writer(path, mcap::WriterOptions{});
    const std::string idl = "module swarmtwin { module msg { struct RobotState { long x; }; }; };";
    const auto schema = writer.AddSchema("swarmtwin::msg::RobotState", "omgidl", Bytes(idl.begin(), idl.end()));
    writer.AddChannel(schema, "swarmtwin/robot/state", "cdr", {{"writer_guid", kGuid[0]}});
    writer.Close();
  }
  try {
    const history::RecordingFile file(path);
    FAIL() << "accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("another wire contract"), std::string::npos) << what;
    EXPECT_NE(what.find("line 1"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace swarmtwin::twin
