// A foreign writer that sends raw bytes under swarmtwin's type names, as a buggy or hostile robot
// of any vendor could: sequences longer than their bound, truncated payloads, absurd lengths,
// NaN, out-of-range enums and far-future times. The twin (a real process) neither crashes nor
// accepts garbage, and counts every case where an operator can see it.
#include "services/common/reject_reason.hpp"
#include "services/sim/scenario.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <limits>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

namespace {

using Bytes = std::vector<std::uint8_t>;

/// A look-alike of a swarmtwin type: same name, keyed by the u32 after the encapsulation header
/// (robot_id), but its samples are whatever bytes the test puts in.
class RawType final : public fdds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 64 * 1024;
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const Bytes& bytes = *static_cast<Bytes*>(data);
    if (bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<Bytes*>(data)->size()); };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    const Bytes& bytes = *static_cast<Bytes*>(data);
    handle->value = {};
    for (int i = 0; i < 4 && 4 + i < static_cast<int>(bytes.size()); ++i) {
      handle->value[3 - i] = bytes[4 + i];  // the key hash is the big-endian key
    }
    return true;
  }
};

template <typename T>
Bytes Serialize(T sample) {
  typename sdds::TopicTraits<T>::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

void PutU32(Bytes& bytes, std::size_t at, std::uint32_t value) { std::memcpy(&bytes[at], &value, 4); }
void PutF64(Bytes& bytes, std::size_t at, double value) { std::memcpy(&bytes[at], &value, 8); }

// The XCDR1 layout of VibrationSampleBatch after the 4-byte encapsulation header: robot_id,
// mission_id, batch_seq (u64), the samples' length (u32) at 16, then 64 bytes per sample from 24.
constexpr std::size_t kLengthAt = 4 + 16;
constexpr std::size_t kFirstSampleAt = 4 + 24;
constexpr std::size_t kSampleBytes = 64;
constexpr std::size_t kAmplitudeAt = 56;

class ForeignWriterTest : public test::TwinFixture {
 protected:
  ForeignWriterTest() : TwinFixture("foreign-writer", kScenario) {}
  void SetUp() override {
    TwinFixture::SetUp();
    twin_ = StartTwin({"--mission-id", "1"}, "twin.log");
  }
  void TearDown() override { ExpectCleanStop(*twin_); }

  // A writer of raw bytes on `topic` with that topic's QoS (deleted with the participant).
  fdds::DataWriter* RawWriter(sdds::TopicId topic, const std::string& type_name) {
    fdds::TypeSupport type(new RawType(type_name));
    auto* t = raw_participant_.TopicFor(std::string(sdds::TopicName(topic)), type);
    auto* writer = raw_participant_.PublisherFor(topic)->create_datawriter(t, sdds::WriterQos(topic));
    EXPECT_NE(writer, nullptr);
    return writer;
  }

  msg::VibrationSampleBatch Batch(std::uint32_t robot, std::size_t n) const {
    msg::VibrationSampleBatch batch;
    batch.robot_id(robot);
    batch.mission_id(1);
    for (std::size_t i = 0; i < n; ++i) {
      msg::VibrationSample s;
      s.seq(i);
      s.mission_time_s(1.0 + static_cast<double>(i));
      const Eigen::Vector3d p = surface_->PointAt({1.0, 1.0});
      msg::Vec3 p_W;
      p_W.x(p.x());
      p_W.y(p.y());
      p_W.z(p.z());
      s.p_W(p_W);
      msg::SurfacePoint uv;
      uv.u_m(1.0);
      uv.v_m(1.0);
      s.uv(uv);
      s.amplitude_mps2(1e-4);
      batch.samples().push_back(s);
    }
    return batch;
  }

  msg::MissionStatus StatusWhen(const std::function<bool(const msg::MissionStatus&)>& done) {
    sdds::QueryClient client(query_participant_);
    msg::MissionStatus status;
    EXPECT_TRUE(test::WaitUntil(
        [&] {
          status = test::QueryStatus(client);
          return done(status);
        },
        30s))
        << twin_->Output();
    return status;
  }

  static inline const std::string kScenario = test::ScenarioPath("scenario-1-short");
  std::unique_ptr<test::ChildProcess> twin_;
  sdds::Participant raw_participant_;
  sdds::Participant query_participant_;
};

TEST_F(ForeignWriterTest, MalformedBatchesNeverCrashTheTwinAndWhatItSeesIsCounted) {
  fdds::DataWriter* writer = RawWriter(sdds::TopicId::kSamples, "swarmtwin::msg::VibrationSampleBatch");
  ASSERT_TRUE(test::WaitUntil([&] {
    fdds::PublicationMatchedStatus matched;
    writer->get_publication_matched_status(matched);
    return matched.current_count >= 1;
  }, 30s));

  Bytes over_bound = Serialize(Batch(3, msg::MAX_SAMPLES_PER_BATCH));
  PutU32(over_bound, kLengthAt, 300);  // 300 samples in a sequence bounded to 256
  over_bound.resize(kFirstSampleAt + 300 * kSampleBytes, 0);
  Bytes truncated = Serialize(Batch(4, 8));
  truncated.resize(kFirstSampleAt + 3 * kSampleBytes + 20);  // cut inside the fourth sample
  Bytes absurd_length = Serialize(Batch(5, 2));
  PutU32(absurd_length, kLengthAt, 0xFFFFFFFFU);
  Bytes nan_amplitude = Serialize(Batch(6, 1));
  PutF64(nan_amplitude, kFirstSampleAt + kAmplitudeAt, std::numeric_limits<double>::quiet_NaN());
  for (Bytes* bytes : {&over_bound, &truncated, &absurd_length, &nan_amplitude}) {
    ASSERT_TRUE(writer->write(bytes));
  }

  // What each case does on Fast DDS 2.9.1:
  // - over the bound: larger than the reader's history payload, dropped on receipt, counted
  //   from the middleware's log (services/dds/middleware_log.hpp);
  // - an absurd length and a truncated batch: fail to deserialize, counted (CheckedType in
  //   services/dds/endpoint.hpp), and reach the twin as empty batches;
  // - NaN: valid CDR, rejected by the gate.
  const auto not_finite = static_cast<std::size_t>(swarmtwin::RejectReason::kNotFinite);
  const msg::MissionStatus status = StatusWhen([&](const msg::MissionStatus& s) {
    return s.rejected_by_reason()[not_finite] >= 1 && s.dds_samples_lost() >= 3;
  });
  // At least once each: a reliable writer resends what the reader could not keep.
  EXPECT_GE(status.dds_samples_lost(), 3u) << twin_->Output();
  EXPECT_EQ(status.rejected_by_reason()[not_finite], 1u);
  EXPECT_EQ(status.samples_rejected(), 1u) << twin_->Output();
  EXPECT_EQ(status.samples_accepted(), 0u) << twin_->Output();
  EXPECT_EQ(status.covered_cells(), 0u);
  EXPECT_TRUE(twin_->running());
}

TEST_F(ForeignWriterTest, AStateWithAnUnknownEnumOrAFarFutureTimeIsRejectedAndCounted) {
  fdds::DataWriter* writer = RawWriter(sdds::TopicId::kRobotState, "swarmtwin::msg::RobotState");
  ASSERT_TRUE(test::WaitUntil([&] {
    fdds::PublicationMatchedStatus matched;
    writer->get_publication_matched_status(matched);
    return matched.current_count >= 1;
  }, 30s));
  msg::RobotState state;
  state.robot_id(7);
  state.mission_id(1);
  state.mission_time_s(5.0);
  const Eigen::Vector3d p = surface_->PointAt({1.0, 1.0});
  state.p_W().x(p.x());
  state.p_W().y(p.y());
  state.p_W().z(p.z());
  state.uv().u_m(1.0);
  state.uv().v_m(1.0);
  state.niche_partner(msg::NO_ROBOT);
  state.state(static_cast<msg::ControlState>(99));
  Bytes bad_enum = Serialize(state);
  ASSERT_TRUE(writer->write(&bad_enum));
  state.robot_id(8);  // states are keep-last per robot: another robot, so both arrive
  state.state(msg::CONTROL_STATE_RANDOM_WALK);
  state.mission_time_s(1e300);
  Bytes far_future = Serialize(state);
  ASSERT_TRUE(writer->write(&far_future));

  const msg::MissionStatus status =
      StatusWhen([](const msg::MissionStatus& s) { return s.states_rejected() >= 2; });
  EXPECT_EQ(status.states_rejected(), 2u);
  EXPECT_EQ(status.rejected_by_reason()[static_cast<std::size_t>(swarmtwin::RejectReason::kInvalidValue)], 1u);
  EXPECT_EQ(status.rejected_by_reason()[static_cast<std::size_t>(swarmtwin::RejectReason::kTimeOutOfRange)], 1u);
  EXPECT_EQ(status.robots_alive() + status.robots_lost(), 0u);
  EXPECT_NE(twin_->Output().find("state robot 7 seq 0: control_state = 99"), std::string::npos) << twin_->Output();
}

}  // namespace
