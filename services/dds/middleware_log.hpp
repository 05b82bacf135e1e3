#pragma once
/// Samples Fast DDS drops on receipt with nothing but a log line: a payload larger than the
/// reader's history can hold (e.g. a VibrationSampleBatch of more than MAX_SAMPLES_PER_BATCH
/// samples from a foreign writer) never reaches take() and raises no DDS status in Fast DDS 2.9.1;
/// its only trace is an error entry of category RTPS_READER_HISTORY. This counts those entries
/// through a Fast DDS log consumer (the default console output stays). Thread-safe.
/// (A payload that fails to deserialize raises neither a status nor a log line in 2.9.1: the
/// readers' CheckedType in endpoint.hpp counts those.)

#include <cstdint>

namespace swarmtwin::dds {

/// Installs the counting consumer once per process (later calls do nothing).
void CountMiddlewareDrops();
/// Received samples Fast DDS dropped for their size since CountMiddlewareDrops().
std::uint64_t OversizedSamplesDropped();

}  // namespace swarmtwin::dds
