#ifndef SWARMTWIN_CLIENTS_CYCLONE_WIRE_FILL_H
#define SWARMTWIN_CLIENTS_CYCLONE_WIRE_FILL_H
/// Deterministic test samples of every swarmtwin wire type, for `swarmtwin-cyclone publish`.
/// Every member gets a value from a seeded generator (splitmix64), so that a reader of another
/// vendor can compare field by field; the same seed and index give the same sample. Sample `index`
/// carries index + 1 in its identity member (the key, or seq / niche_id / command_id on keyless
/// topics), so that KEEP_LAST 1 topics keep every sample as its own instance. Sequences and strings
/// are empty for index 0, full (at their IDL bound) for index 1 and of a random length otherwise.
/// Sequence buffers are allocated with dds_alloc: release with dds_sample_free(.., DDS_FREE_CONTENTS).

#include <stdint.h>

/// splitmix64 (Steele, Lea, Flood 2014): tiny, full-period, good enough for test data.
typedef struct Rng {
  uint64_t state;
} Rng;

uint64_t RngNext(Rng* rng);
/// A double in [lo, hi) with 53 random bits.
double RngDouble(Rng* rng, double lo, double hi);
/// An integer in [0, n), n > 0.
uint32_t RngBelow(Rng* rng, uint32_t n);

/// Fills the zeroed sample of the type of `fill`'s topic; rng is seeded per sample by the caller.
typedef void (*FillFunction)(void* sample, Rng* rng, uint32_t index);

void FillRobotState(void* sample, Rng* rng, uint32_t index);
void FillVibrationSampleBatch(void* sample, Rng* rng, uint32_t index);
void FillSourceReport(void* sample, Rng* rng, uint32_t index);
void FillNicheMessage(void* sample, Rng* rng, uint32_t index);
void FillConfirmedSource(void* sample, Rng* rng, uint32_t index);
void FillMissionStatus(void* sample, Rng* rng, uint32_t index);
void FillCoverageTile(void* sample, Rng* rng, uint32_t index);
void FillMissionCommand(void* sample, Rng* rng, uint32_t index);
void FillQueryRequest(void* sample, Rng* rng, uint32_t index);
void FillQueryReply(void* sample, Rng* rng, uint32_t index);

#endif
