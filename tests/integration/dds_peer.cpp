// A second process for the DDS round-trip test: `dds_peer write` writes three samples of every
// topic type once each topic has a reader; `dds_peer read` exits 0 once it received three samples
// of every type equal to MakeSample, 1 on a mismatch, 2 on timeout.
#include "services/dds/endpoint.hpp"
#include "tests/integration/dds_samples.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <thread>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
constexpr int kSamples = 3;

template <typename T>
bool WriteAll(sdds::Participant& participant) {
  sdds::Writer<T> writer(participant);
  if (!writer.WaitForMatch(1, 20s)) {
    std::fprintf(stderr, "no reader matched %s\n", std::string(sdds::TopicName(sdds::TopicTraits<T>::kTopic)).c_str());
    return false;
  }
  for (int i = 0; i < kSamples; ++i) writer.Write(test::MakeSample<T>(i));
  return writer.WaitForAcknowledgments(20s);
}

template <typename T>
int ReadAll(sdds::Participant& participant) {
  sdds::Reader<T> reader(participant);
  int received = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (received < kSamples && std::chrono::steady_clock::now() < deadline) {
    reader.WaitForData(100ms);
    for (const T& sample : reader.Take()) {
      if (!(sample == test::MakeSample<T>(received))) {
        std::fprintf(stderr, "sample %d of %s differs\n", received,
                     std::string(sdds::TopicName(sdds::TopicTraits<T>::kTopic)).c_str());
        return 1;
      }
      ++received;
    }
  }
  return received == kSamples ? 0 : 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || (std::strcmp(argv[1], "write") != 0 && std::strcmp(argv[1], "read") != 0)) {
    std::fprintf(stderr, "usage: dds_peer write|read\n");
    return 64;
  }
  try {
    sdds::Participant participant(sdds::ParticipantOptions{.name = "dds_peer"});
    const bool write = std::strcmp(argv[1], "write") == 0;
    int result = 0;
    std::apply(
        [&](auto... types) {
          ((result = result != 0 ? result
                                 : (write ? (WriteAll<decltype(types)>(participant) ? 0 : 2)
                                          : ReadAll<decltype(types)>(participant))),
           ...);
        },
        test::AllTopicTypes{});
    return result;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_peer: %s\n", e.what());
    return 3;
  }
}
