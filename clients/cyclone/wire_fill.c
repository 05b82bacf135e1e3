#include "clients/cyclone/wire_fill.h"

#include "query.h"
#include "robot.h"
#include "twin.h"

#include <dds/dds.h>

// Doubles span both signs and several magnitudes; finite, so that JSON can carry them exactly.
static const double kValueRange = 1000.0;

uint64_t RngNext(Rng* rng) {
  uint64_t z = (rng->state += UINT64_C(0x9E3779B97F4A7C15));
  z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
  return z ^ (z >> 31);
}

double RngDouble(Rng* rng, double lo, double hi) {
  const double unit = (double)(RngNext(rng) >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
}

uint32_t RngBelow(Rng* rng, uint32_t n) { return (uint32_t)(RngNext(rng) % n); }

static double Value(Rng* rng) { return RngDouble(rng, -kValueRange, kValueRange); }
static uint32_t U32(Rng* rng) { return (uint32_t)RngNext(rng); }
static bool Bool(Rng* rng) { return (RngNext(rng) & 1u) != 0; }

static uint32_t LengthFor(Rng* rng, uint32_t index, uint32_t bound) {
  if (index == 0) return 0;
  if (index == 1) return bound;
  return RngBelow(rng, bound + 1);
}

static void* Buffer(uint32_t n, size_t element_size) {
  return n == 0 ? NULL : dds_alloc((size_t)n * element_size);
}

// Printable ASCII plus the characters JSON must escape.
static void FillString(Rng* rng, uint32_t index, char* out, uint32_t bound) {
  static const char kAlphabet[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 _-/.:\"\\\t\n{}";
  const uint32_t n = LengthFor(rng, index, bound);
  for (uint32_t i = 0; i < n; ++i) out[i] = kAlphabet[RngBelow(rng, sizeof kAlphabet - 1)];
  out[n] = '\0';
}

static void FillVec3(Rng* rng, swarmtwin_msg_Vec3* v) {
  v->x = Value(rng);
  v->y = Value(rng);
  v->z = Value(rng);
}

static void FillSurfacePoint(Rng* rng, swarmtwin_msg_SurfacePoint* p) {
  p->u_m = Value(rng);
  p->v_m = Value(rng);
}

static void FillSurfaceRect(Rng* rng, swarmtwin_msg_SurfaceRect* r) {
  r->u_min_m = Value(rng);
  r->u_max_m = Value(rng);
  r->v_min_m = Value(rng);
  r->v_max_m = Value(rng);
}

static void FillUintSequence(Rng* rng, uint32_t index, dds_sequence_unsigned_long* seq,
                             uint32_t bound) {
  seq->_length = seq->_maximum = LengthFor(rng, index, bound);
  seq->_buffer = Buffer(seq->_length, sizeof(uint32_t));
  seq->_release = true;
  for (uint32_t i = 0; i < seq->_length; ++i) seq->_buffer[i] = U32(rng);
}

static void FillOctetSequence(Rng* rng, uint32_t index, dds_sequence_octet* seq, uint32_t bound) {
  seq->_length = seq->_maximum = LengthFor(rng, index, bound);
  seq->_buffer = Buffer(seq->_length, 1);
  seq->_release = true;
  for (uint32_t i = 0; i < seq->_length; ++i) seq->_buffer[i] = (uint8_t)RngNext(rng);
}

static void FillRobotStateValue(Rng* rng, swarmtwin_msg_RobotState* s, uint32_t robot_id) {
  s->robot_id = robot_id;
  s->mission_id = U32(rng);
  s->seq = RngNext(rng);
  s->mission_time_s = Value(rng);
  FillVec3(rng, &s->p_W);
  FillSurfacePoint(rng, &s->uv);
  s->heading_rad = Value(rng);
  s->state = (swarmtwin_msg_ControlState)RngBelow(rng, swarmtwin_msg_CONTROL_STATE_COUNT);
  s->niche_partner = (int32_t)U32(rng);
  for (uint32_t i = 0; i < swarmtwin_msg_CONTROL_STATE_COUNT; ++i) s->seconds_in_state[i] = Value(rng);
  s->samples_sent = RngNext(rng);
}

static void FillConfirmedSourceValue(Rng* rng, uint32_t index, swarmtwin_msg_ConfirmedSource* s,
                                     uint32_t source_id) {
  s->source_id = source_id;
  s->mission_id = U32(rng);
  FillSurfacePoint(rng, &s->uv);
  FillVec3(rng, &s->p_W);
  s->uncertainty_m = Value(rng);
  s->peak_mps2 = Value(rng);
  FillUintSequence(rng, index, &s->confirmed_by, swarmtwin_msg_MAX_NICHE_MEMBERS);
  s->time_found_s = Value(rng);
  s->has_ground_truth = Bool(rng);
  s->error_m = Value(rng);
}

static void FillMissionStatusValue(Rng* rng, uint32_t index, swarmtwin_msg_MissionStatus* s,
                                   uint32_t mission_id) {
  s->mission_id = mission_id;
  s->shard_index = (uint16_t)RngNext(rng);
  s->shard_count = (uint16_t)RngNext(rng);
  s->phase = (swarmtwin_msg_MissionPhase)RngBelow(rng, 5);
  s->coverage_fraction = Value(rng);
  s->mean_certainty = Value(rng);
  s->covered_cells = U32(rng);
  s->total_cells = U32(rng);
  s->covered_area_m2 = Value(rng);
  s->total_area_m2 = Value(rng);
  s->coverage_threshold = Value(rng);
  s->sources_confirmed = U32(rng);
  s->robots_alive = U32(rng);
  s->robots_lost = U32(rng);
  for (uint32_t i = 0; i < swarmtwin_msg_CONTROL_STATE_COUNT; ++i) s->robots_by_state[i] = U32(rng);
  s->elapsed_s = Value(rng);
  s->time_complete_s = Value(rng);
  s->samples_accepted = RngNext(rng);
  s->samples_duplicate = RngNext(rng);
  s->samples_rejected = RngNext(rng);
  s->sample_gaps = RngNext(rng);
  s->checkpoint_failures = RngNext(rng);
  FillString(rng, index, s->persistence_error, (uint32_t)sizeof s->persistence_error - 1);
  s->states_accepted = RngNext(rng);
  s->states_rejected = RngNext(rng);
  s->reports_accepted = RngNext(rng);
  s->reports_rejected = RngNext(rng);
  for (uint32_t i = 0; i < swarmtwin_msg_REJECT_REASON_COUNT; ++i) s->rejected_by_reason[i] = RngNext(rng);
  s->robot_restarts = RngNext(rng);
  s->records_old_incarnation = RngNext(rng);
  s->dds_samples_lost = RngNext(rng);
  s->dds_samples_rejected = RngNext(rng);
  s->dds_incompatible_writers = RngNext(rng);
}

void FillRobotState(void* sample, Rng* rng, uint32_t index) {
  FillRobotStateValue(rng, sample, index + 1);
}

void FillVibrationSampleBatch(void* sample, Rng* rng, uint32_t index) {
  swarmtwin_msg_VibrationSampleBatch* b = sample;
  b->robot_id = index + 1;
  b->mission_id = U32(rng);
  b->batch_seq = RngNext(rng);
  b->samples._length = b->samples._maximum =
      LengthFor(rng, index, swarmtwin_msg_MAX_SAMPLES_PER_BATCH);
  b->samples._buffer = Buffer(b->samples._length, sizeof(swarmtwin_msg_VibrationSample));
  b->samples._release = true;
  for (uint32_t i = 0; i < b->samples._length; ++i) {
    swarmtwin_msg_VibrationSample* s = &b->samples._buffer[i];
    s->seq = RngNext(rng);
    s->mission_time_s = Value(rng);
    FillVec3(rng, &s->p_W);
    FillSurfacePoint(rng, &s->uv);
    s->amplitude_mps2 = Value(rng);
  }
}

void FillSourceReport(void* sample, Rng* rng, uint32_t index) {
  swarmtwin_msg_SourceReport* r = sample;
  r->robot_id = U32(rng);
  r->mission_id = U32(rng);
  r->seq = index + 1;
  r->kind = (swarmtwin_msg_SourceReportKind)RngBelow(rng, 3);
  r->mission_time_s = Value(rng);
  FillVec3(rng, &r->p_W);
  FillSurfacePoint(rng, &r->uv);
  r->peak_mps2 = Value(rng);
  FillUintSequence(rng, index, &r->niche_members, swarmtwin_msg_MAX_NICHE_MEMBERS);
  r->refines_seq = index;
}

void FillNicheMessage(void* sample, Rng* rng, uint32_t index) {
  swarmtwin_msg_NicheMessage* m = sample;
  m->mission_id = U32(rng);
  m->kind = (swarmtwin_msg_NicheMessageKind)RngBelow(rng, 4);
  m->from_robot = U32(rng);
  m->to_robot = U32(rng);
  m->niche_id = index + 1;
  FillSurfacePoint(rng, &m->target_uv);
  m->mission_time_s = Value(rng);
}

void FillConfirmedSource(void* sample, Rng* rng, uint32_t index) {
  FillConfirmedSourceValue(rng, index, sample, index + 1);
}

void FillMissionStatus(void* sample, Rng* rng, uint32_t index) {
  FillMissionStatusValue(rng, index, sample, index + 1);
}

void FillCoverageTile(void* sample, Rng* rng, uint32_t index) {
  swarmtwin_msg_CoverageTile* t = sample;
  t->tile_id = index + 1;
  t->shard_index = (uint16_t)RngNext(rng);
  t->mission_id = U32(rng);
  t->tile_u = (uint16_t)RngNext(rng);
  t->tile_v = (uint16_t)RngNext(rng);
  t->cells_u = (uint16_t)RngNext(rng);
  t->cells_v = (uint16_t)RngNext(rng);
  t->cell_m = Value(rng);
  t->version = RngNext(rng);
  FillOctetSequence(rng, index, &t->certainty, swarmtwin_msg_TILE_CELLS);
}

void FillMissionCommand(void* sample, Rng* rng, uint32_t index) {
  swarmtwin_msg_MissionCommand* c = sample;
  c->mission_id = U32(rng);
  c->command_id = index + 1;
  c->kind = (swarmtwin_msg_CommandKind)RngBelow(rng, 4);
  FillString(rng, index, c->issued_by, (uint32_t)sizeof c->issued_by - 1);
}

void FillQueryRequest(void* sample, Rng* rng, uint32_t index) {
  swarmtwin_msg_QueryRequest* r = sample;
  r->request_id = index + 1;
  r->client_id = U32(rng);
  r->kind = (swarmtwin_msg_QueryKind)RngBelow(rng, 8);
  FillSurfacePoint(rng, &r->point);
  FillSurfaceRect(rng, &r->region);
  r->k = U32(rng);
  r->window_m = Value(rng);
  r->command = (swarmtwin_msg_CommandKind)RngBelow(rng, 4);
  r->at_time = Bool(rng);
  r->at_mission_time_s = Value(rng);
}

void FillQueryReply(void* sample, Rng* rng, uint32_t index) {
  swarmtwin_msg_QueryReply* r = sample;
  r->request_id = index + 1;
  r->client_id = U32(rng);
  r->chunk_index = U32(rng);
  r->chunk_count = U32(rng);
  r->shard_index = (uint16_t)RngNext(rng);
  r->shard_count = (uint16_t)RngNext(rng);
  r->kind = (swarmtwin_msg_QueryKind)RngBelow(rng, 8);
  r->error_code = (int32_t)U32(rng);
  FillString(rng, index, r->error_msg, (uint32_t)sizeof r->error_msg - 1);
  FillMissionStatusValue(rng, index, &r->status, U32(rng));

  r->robots._length = r->robots._maximum = LengthFor(rng, index, swarmtwin_msg_MAX_ROBOTS_PER_REPLY);
  r->robots._buffer = Buffer(r->robots._length, sizeof(swarmtwin_msg_RobotState));
  r->robots._release = true;
  for (uint32_t i = 0; i < r->robots._length; ++i) FillRobotStateValue(rng, &r->robots._buffer[i], U32(rng));

  r->sources._length = r->sources._maximum =
      LengthFor(rng, index, swarmtwin_msg_MAX_SOURCES_PER_REPLY);
  r->sources._buffer = Buffer(r->sources._length, sizeof(swarmtwin_msg_ConfirmedSource));
  r->sources._release = true;
  for (uint32_t i = 0; i < r->sources._length; ++i) {
    FillConfirmedSourceValue(rng, index, &r->sources._buffer[i], U32(rng));
  }

  r->certainty_known = Bool(rng);
  r->certainty = Value(rng);

  r->regions._length = r->regions._maximum =
      LengthFor(rng, index, swarmtwin_msg_MAX_REGIONS_PER_REPLY);
  r->regions._buffer = Buffer(r->regions._length, sizeof(swarmtwin_msg_RegionCoverage));
  r->regions._release = true;
  for (uint32_t i = 0; i < r->regions._length; ++i) {
    swarmtwin_msg_RegionCoverage* c = &r->regions._buffer[i];
    FillSurfaceRect(rng, &c->region);
    c->covered_fraction = Value(rng);
    c->mean_certainty = Value(rng);
    c->cells = U32(rng);
    c->area_m2 = Value(rng);
  }
  FillOctetSequence(rng, index, &r->map_bytes, swarmtwin_msg_MAX_MAP_BYTES_PER_REPLY);
}
