// Every topic type crosses between two processes over real Fast DDS, in both directions.
#include "services/dds/endpoint.hpp"
#include "tests/integration/dds_samples.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
const std::string kPeer = std::string(SWARMTWIN_BINARY_DIR) + "/tests/integration/dds_peer";

template <typename T>
struct Received {
  explicit Received(sdds::Participant& p) : reader(p) {}
  sdds::Reader<T> reader;
  std::vector<T> samples;
  void Poll() {
    for (auto& s : reader.Take()) samples.push_back(std::move(s));
  }
};

template <typename T>
void ExpectSamples(const std::vector<T>& samples) {
  ASSERT_EQ(samples.size(), 3u) << sdds::TopicName(sdds::TopicTraits<T>::kTopic);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(samples[i] == test::MakeSample<T>(i))
        << sdds::TopicName(sdds::TopicTraits<T>::kTopic) << " sample " << i;
  }
}
}  // namespace

TEST(DdsRoundTrip, EveryTopicTypeArrivesFromAnotherProcessUnchanged) {
  sdds::Participant participant;
  auto received = std::apply(
      [&](auto... types) {
        return std::make_tuple(std::make_unique<Received<decltype(types)>>(participant)...);
      },
      test::AllTopicTypes{});
  test::ChildProcess peer({kPeer, "write"});
  auto all_arrived = [&] {
    bool all = true;
    std::apply([&](auto&... r) { ((r->Poll(), all = all && r->samples.size() >= 3), ...); }, received);
    return all;
  };
  EXPECT_TRUE(test::WaitUntil(all_arrived, 60s));
  EXPECT_EQ(peer.WaitExit(30s), 0) << peer.Output();
  std::apply([](auto&... r) { (ExpectSamples(r->samples), ...); }, received);
}

TEST(DdsRoundTrip, EveryTopicTypeReachesAnotherProcessUnchanged) {
  sdds::Participant participant;
  test::ChildProcess peer({kPeer, "read"});
  std::apply(
      [&](auto... types) {
        (
            [&] {
              using T = decltype(types);
              sdds::Writer<T> writer(participant);
              ASSERT_TRUE(writer.WaitForMatch(1, 30s)) << sdds::TopicName(sdds::TopicTraits<T>::kTopic);
              for (int i = 0; i < 3; ++i) writer.Write(test::MakeSample<T>(i));
              EXPECT_TRUE(writer.WaitForAcknowledgments(30s));
            }(),
            ...);
      },
      test::AllTopicTypes{});
  EXPECT_EQ(peer.WaitExit(60s), 0) << peer.Output();
}
