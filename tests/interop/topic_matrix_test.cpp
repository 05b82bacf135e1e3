// The per-topic interop matrix: for every swarmtwin topic, a Cyclone DDS writer (swarmtwin-cyclone
// publish) reaches a Fast DDS reader of the project's own runtime (swarmtwin::dds), and a Fast DDS
// writer reaches a Cyclone reader (swarmtwin-cyclone echo), each with the topic's QoS, and every
// sample arrives with every member equal. Samples are compared in one JSON form (IDL member names),
// so that a failure names the member that differs.

#include "services/dds/endpoint.hpp"
#include "services/dds/participant.hpp"
#include "tests/interop/fastdds_json.hpp"
#include "tests/interop/interop_paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

namespace swarmtwin::interop {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

// 5 samples per topic and direction: index 0 has empty sequences and strings, index 1 full ones
// (a full QueryReply is ~80 kB, fragmented on the wire), the rest random lengths.
constexpr std::uint32_t kSamplesPerTopic = 5;
// Discovery on loopback takes about a second; the bounds only stop a hung run. The test waits
// longer than its children so that a child's own timeout message comes first.
constexpr char kChildTimeout[] = "60";
constexpr auto kStepTimeout = 90s;
// How long one copy of the first sample gets to show up at the Cyclone reader before the next.
constexpr auto kProbeInterval = 200ms;

// One Fast DDS participant for the whole matrix: creating one per test only costs discovery time.
class FastDdsEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { participant_ = std::make_unique<dds::Participant>(); }
  void TearDown() override { participant_.reset(); }
  static dds::Participant& participant() { return *participant_; }

 private:
  static inline std::unique_ptr<dds::Participant> participant_;
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new FastDdsEnvironment);

template <typename T>
std::string TopicOf() {
  return std::string(dds::TopicName(dds::TopicTraits<T>::kTopic));
}

// Compares two deliveries sample by sample; a mismatch names the JSON paths that differ.
void ExpectSameSamples(const std::vector<json>& written, const std::vector<json>& read,
                       const char* identity, const std::string& topic) {
  ASSERT_EQ(read.size(), written.size()) << topic << ": samples written and samples read differ";
  const auto expected = SortedBy(written, identity);
  const auto actual = SortedBy(read, identity);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(actual[i], expected[i])
        << topic << " sample with " << identity << " = " << expected[i].value(identity, json())
        << " differs; JSON patch from written to read: "
        << json::diff(expected[i], actual[i]).dump().substr(0, 2000);
  }
}

template <typename T>
class TopicMatrixTest : public ::testing::Test {};

using WireTypes =
    ::testing::Types<msg::RobotState, msg::VibrationSampleBatch, msg::SourceReport,
                     msg::NicheMessage, msg::ConfirmedSource, msg::MissionStatus,
                     msg::CoverageTile, msg::MissionCommand, msg::QueryRequest, msg::QueryReply>;

class TypeNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    std::string name = TopicOf<T>();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    return name;
  }
};
TYPED_TEST_SUITE(TopicMatrixTest, WireTypes, TypeNames);

TYPED_TEST(TopicMatrixTest, CycloneWriterReachesFastDdsReaderFieldByField) {
  using T = TypeParam;
  const std::string topic = TopicOf<T>();
  dds::Reader<T> reader(FastDdsEnvironment::participant());

  ChildProcess publisher({CycloneClient(), "publish", "--topic", topic, "--count",
                          std::to_string(kSamplesPerTopic), "--timeout", kChildTimeout},
                         kReadStdout);
  const auto deadline = Clock::now() + kStepTimeout;
  std::vector<json> lines;
  for (const auto& line : publisher.ReadAllLines(deadline)) {
    lines.push_back(ParseLine(line, publisher.command_line()));
  }
  ASSERT_EQ(publisher.WaitExit(deadline), 0)
      << publisher.command_line() << " failed (its message is in the log above)";
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), (json{{"event", "acked"}}))
      << "publish exits only after every reader acknowledged";
  const std::vector<json> written = SamplesOf(lines);
  ASSERT_EQ(written.size(), kSamplesPerTopic);

  // Acknowledged means in the reader's history: everything is there now, or very soon.
  std::vector<json> read;
  while (read.size() < written.size() && Clock::now() < deadline) {
    for (const T& sample : reader.Take()) read.push_back(ToJson(sample));
    if (read.size() < written.size()) reader.WaitForData(100ms);
  }
  ExpectSameSamples(written, read, IdentityOf<T>(), topic);
}

TYPED_TEST(TopicMatrixTest, FastDdsWriterReachesCycloneReaderFieldByField) {
  using T = TypeParam;
  const std::string topic = TopicOf<T>();
  ChildProcess echo({CycloneClient(), "echo", "--topic", topic, "--count",
                     std::to_string(kSamplesPerTopic), "--distinct", "--timeout", kChildTimeout},
                    kReadStdout);
  dds::Writer<T> writer(FastDdsEnvironment::participant());
  const auto deadline = Clock::now() + kStepTimeout;
  ASSERT_TRUE(writer.WaitForMatch(1, kStepTimeout)) << "the Cyclone reader of " << topic
                                                    << " never matched the Fast DDS writer";
  std::mt19937_64 rng(20220901);  // any fixed seed: the samples are compared, not predicted
  std::vector<T> samples;
  std::vector<json> written;
  for (std::uint32_t i = 0; i < kSamplesPerTopic; ++i) {
    samples.push_back(MakeSample<T>(rng, i));
    written.push_back(ToJson(samples.back()));
  }

  // Cyclone 0.10 reports a reader matched (reader_add_connection) a moment before it connects the
  // remote writer to it (proxy_writer_add_connection); a VOLATILE reader then treats what arrived
  // in between as history and drops it. So the first sample is repeated until the reader shows it
  // (echo --distinct prints it once), and only then the rest is written.
  std::vector<json> lines;
  bool first_seen = false;
  while (!first_seen && Clock::now() < deadline) {
    writer.Write(samples.front());
    const auto wait_until = std::min(deadline, Clock::now() + kProbeInterval);
    while (auto line = echo.ReadLine(wait_until)) {
      lines.push_back(ParseLine(*line, echo.command_line()));
      if (lines.back().contains("sample")) {
        first_seen = true;
        break;
      }
    }
  }
  ASSERT_TRUE(first_seen) << echo.command_line() << " never received the first sample";
  for (std::size_t i = 1; i < samples.size(); ++i) writer.Write(samples[i]);

  for (const auto& line : echo.ReadAllLines(deadline)) {
    lines.push_back(ParseLine(line, echo.command_line()));
  }
  ASSERT_EQ(echo.WaitExit(deadline), 0)
      << echo.command_line() << " failed (its message is in the log above)";
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(), (json{{"event", "matched"}, {"writers", 1}}));
  ExpectSameSamples(written, SamplesOf(lines), IdentityOf<T>(), topic);
}

}  // namespace
}  // namespace swarmtwin::interop
