// Fuzz harness: the twin's ingest path from raw wire bytes. An input is a stream of records, each
//   kind (u8: 0 RobotState, 1 VibrationSampleBatch, 2 SourceReport, 3 MissionCommand; taken mod 4)
//   length (u16, little-endian), then that many bytes of CDR (encapsulation header + XCDR1 body)
// deserialized by the generated type's PubSubType (as the twin's DDS readers do), converted by
// services/wire and handed to one TwinModel (the ingest gate, the registries, the map), in order,
// so that the fuzzer also explores sequences: seq and time state, duplicates, poisoning attempts.
// Checked: every rejection carries a reason and is counted; the map stays a valid max-register.
#include "services/wire/twin_wire.hpp"
#include "tests/fuzz/cdr.hpp"
#include "tests/fuzz/fixtures.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include "idl/robotPubSubTypes.h"
#include "idl/twinPubSubTypes.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {
constexpr std::string_view kHarness = "ingest";
using namespace swarmtwin;

void CheckResult(const IngestResult& result, const char* kind, std::uint64_t accepted_delta,
                 std::uint64_t rejected_delta) {
  if (result.outcome == IngestOutcome::kRejected) {
    fuzz::Demand(kHarness, result.rejection.has_value(), std::string(kind) + " rejected without a Rejection");
    fuzz::DemandReason(kHarness, std::string(kind) + " rejection", result.rejection->message);
    fuzz::DemandReason(kHarness, "reject reason name", ToString(result.rejection->reason));
    fuzz::Demand(kHarness, rejected_delta == 1, std::string(kind) + " rejection not counted exactly once");
  } else {
    fuzz::Demand(kHarness, !result.rejection.has_value(), std::string(kind) + " not rejected but carries a Rejection");
    fuzz::Demand(kHarness, rejected_delta == 0, std::string(kind) + " counted as rejected but not rejected");
  }
  if (result.outcome == IngestOutcome::kAccepted) {
    fuzz::Demand(kHarness, accepted_delta == 1, std::string(kind) + " acceptance not counted exactly once");
  }
}

template <typename PubSubType, typename T>
std::optional<T> Decode(const std::uint8_t* data, std::size_t size) {
  try {
    return fuzz::FromCdr<PubSubType, T>(data, size);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    // The generated code lets fastcdr's other exceptions (a bad encapsulation) out of deserialize.
    fuzz::DemandReason(kHarness, "fastcdr exception", e.what());
    return std::nullopt;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  TwinModel model(fuzz::Surface(), fuzz::ModelParams());
  std::size_t at = 0;
  while (at + 3 <= size) {
    const int kind = data[at] % 4;
    const std::size_t length = std::min<std::size_t>(data[at + 1] | (data[at + 2] << 8), size - at - 3);
    const std::uint8_t* body = data + at + 3;
    at += 3 + length;
    const IngestCounters before = model.counters();
    switch (kind) {
      case 0: {
        const auto wire = Decode<msg::RobotStatePubSubType, msg::RobotState>(body, length);
        if (!wire) break;
        const IngestResult result = model.IngestState(wire::FromMsg(*wire), fuzz::Now());
        const IngestCounters& after = model.counters();
        CheckResult(result, "state", after.states_accepted - before.states_accepted,
                    after.states_rejected - before.states_rejected);
        break;
      }
      case 1: {
        const auto wire = Decode<msg::VibrationSampleBatchPubSubType, msg::VibrationSampleBatch>(body, length);
        if (!wire) break;
        for (const SampleRecord& record : wire::FromMsg(*wire)) {
          const IngestCounters one = model.counters();
          const IngestResult result = model.IngestSample(record, fuzz::Now());
          const IngestCounters& after = model.counters();
          CheckResult(result, "sample", after.samples_accepted - one.samples_accepted,
                      after.samples_rejected - one.samples_rejected);
        }
        break;
      }
      case 2: {
        const auto wire = Decode<msg::SourceReportPubSubType, msg::SourceReport>(body, length);
        if (!wire) break;
        const ReportIngestResult result = model.IngestReport(wire::FromMsg(*wire), fuzz::Now());
        const IngestCounters& after = model.counters();
        CheckResult(result.ingest, "report", after.reports_accepted - before.reports_accepted,
                    after.reports_rejected - before.reports_rejected);
        break;
      }
      case 3: {
        const auto wire = Decode<msg::MissionCommandPubSubType, msg::MissionCommand>(body, length);
        if (!wire) break;
        const CommandResult result = model.Apply(wire::FromMsg(*wire));
        if (!result.applied) fuzz::DemandReason(kHarness, "refused command", result.message);
        break;
      }
    }
  }
  const MissionStatus status = model.status();
  fuzz::Demand(kHarness, status.coverage_fraction >= 0.0 && status.coverage_fraction <= 1.0,
               "coverage fraction outside [0, 1]");
  fuzz::Demand(kHarness, status.covered_cells <= status.total_cells, "more covered cells than cells");
  fuzz::Demand(kHarness, std::isfinite(status.elapsed_s), "mission time not finite");
  for (const ConfirmedSource& source : model.sources()) {
    fuzz::Demand(kHarness, fuzz::Surface().Contains(source.uv_S), "a confirmed source off the patch");
  }
  return 0;
}
