// swarmtwin-raw-sink: the baseline of the ingest benchmarks. A plain Fast DDS subscriber with the
// twin's own readers (the project's Reader<T>, the same QoS, the same participant profile) that only
// takes the vibration sample batches and robot states and counts them — no validation, no map, no
// registry. It answers the STATUS query with samples_accepted = samples taken, so swarmtwin-loadgen
// measures it exactly as it measures the twin. Runs until SIGINT/SIGTERM.
#include "services/common/command_line.hpp"
#include "services/dds/endpoint.hpp"
#include "services/dds/shutdown.hpp"

#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdio>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;

int main(int argc, char** argv) {
  swarmtwin::ShutdownSignal::Install();
  std::uint32_t mission_id = 1;
  CLI::App app{"swarmtwin-raw-sink: takes and counts sample batches; answers STATUS queries"};
  app.add_option("--mission-id", mission_id, "mission id of the status it answers with")->capture_default_str();
  if (const auto code = swarmtwin::ParseCommandLine(app, argc, argv)) return *code;
  try {
    sdds::Participant participant(sdds::ParticipantOptions{.name = "swarmtwin-raw-sink"});
    std::atomic<std::uint64_t> samples{0};
    std::atomic<std::uint64_t> batches{0};
    std::atomic<std::uint64_t> states{0};
    sdds::Writer<msg::QueryReply> reply_writer(participant);
    sdds::Reader<msg::VibrationSampleBatch> sample_reader(
        participant, [&](const msg::VibrationSampleBatch& b, const auto&) {
          samples += b.samples().size();
          ++batches;
        });
    sdds::Reader<msg::RobotState> state_reader(participant, [&](const msg::RobotState&, const auto&) { ++states; });
    sdds::Reader<msg::QueryRequest> request_reader(participant, [&](const msg::QueryRequest& q, const auto&) {
      msg::QueryReply reply;
      reply.client_id(q.client_id());
      reply.request_id(q.request_id());
      reply.kind(q.kind());
      reply.chunk_index(0);
      reply.chunk_count(1);
      if (q.kind() == msg::QUERY_KIND_STATUS) {
        reply.error_code(0);
        reply.status().mission_id(mission_id);
        reply.status().samples_accepted(samples);
      } else {
        reply.error_code(static_cast<std::int32_t>(swarmtwin::ErrorCode::kInvalidArgument));
        reply.error_msg("swarmtwin-raw-sink answers only STATUS (kind 0)");
      }
      reply_writer.Write(reply);
    });
    std::fprintf(stderr, "swarmtwin-raw-sink: domain %d, waiting for samples\n", participant.domain_id());
    while (!swarmtwin::ShutdownSignal::WaitFor(std::chrono::seconds(1))) {
    }
    std::fprintf(stderr, "swarmtwin-raw-sink: %llu samples in %llu batches, %llu states\n",
                 static_cast<unsigned long long>(samples.load()), static_cast<unsigned long long>(batches.load()),
                 static_cast<unsigned long long>(states.load()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-raw-sink: %s\n", e.what());
    return 1;
  }
}
