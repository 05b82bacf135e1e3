#include "clients/cyclone/wire_json.h"

static void UintArray(Json* json, const char* key, const uint32_t* values, uint32_t n) {
  JsonBeginArray(json, key);
  for (uint32_t i = 0; i < n; ++i) JsonUint(json, NULL, values[i]);
  JsonEndArray(json);
}

static void OctetArray(Json* json, const char* key, const uint8_t* values, uint32_t n) {
  JsonBeginArray(json, key);
  for (uint32_t i = 0; i < n; ++i) JsonUint(json, NULL, values[i]);
  JsonEndArray(json);
}

void Vec3ToJson(Json* json, const char* key, const swarmtwin_msg_Vec3* v) {
  JsonBeginObject(json, key);
  JsonDouble(json, "x", v->x);
  JsonDouble(json, "y", v->y);
  JsonDouble(json, "z", v->z);
  JsonEndObject(json);
}

void SurfacePointToJson(Json* json, const char* key, const swarmtwin_msg_SurfacePoint* p) {
  JsonBeginObject(json, key);
  JsonDouble(json, "u_m", p->u_m);
  JsonDouble(json, "v_m", p->v_m);
  JsonEndObject(json);
}

void SurfaceRectToJson(Json* json, const char* key, const swarmtwin_msg_SurfaceRect* r) {
  JsonBeginObject(json, key);
  JsonDouble(json, "u_min_m", r->u_min_m);
  JsonDouble(json, "u_max_m", r->u_max_m);
  JsonDouble(json, "v_min_m", r->v_min_m);
  JsonDouble(json, "v_max_m", r->v_max_m);
  JsonEndObject(json);
}

void RobotStateToJson(Json* json, const char* key, const swarmtwin_msg_RobotState* s) {
  JsonBeginObject(json, key);
  JsonUint(json, "robot_id", s->robot_id);
  JsonUint(json, "mission_id", s->mission_id);
  JsonUint(json, "seq", s->seq);
  JsonDouble(json, "mission_time_s", s->mission_time_s);
  Vec3ToJson(json, "p_W", &s->p_W);
  SurfacePointToJson(json, "uv", &s->uv);
  JsonDouble(json, "heading_rad", s->heading_rad);
  JsonInt(json, "state", (int64_t)s->state);
  JsonInt(json, "niche_partner", s->niche_partner);
  JsonBeginArray(json, "seconds_in_state");
  for (uint32_t i = 0; i < swarmtwin_msg_CONTROL_STATE_COUNT; ++i) {
    JsonDouble(json, NULL, s->seconds_in_state[i]);
  }
  JsonEndArray(json);
  JsonUint(json, "samples_sent", s->samples_sent);
  JsonEndObject(json);
}

void VibrationSampleToJson(Json* json, const char* key, const swarmtwin_msg_VibrationSample* s) {
  JsonBeginObject(json, key);
  JsonUint(json, "seq", s->seq);
  JsonDouble(json, "mission_time_s", s->mission_time_s);
  Vec3ToJson(json, "p_W", &s->p_W);
  SurfacePointToJson(json, "uv", &s->uv);
  JsonDouble(json, "amplitude_mps2", s->amplitude_mps2);
  JsonEndObject(json);
}

void VibrationSampleBatchToJson(Json* json, const char* key,
                                const swarmtwin_msg_VibrationSampleBatch* b) {
  JsonBeginObject(json, key);
  JsonUint(json, "robot_id", b->robot_id);
  JsonUint(json, "mission_id", b->mission_id);
  JsonUint(json, "batch_seq", b->batch_seq);
  JsonBeginArray(json, "samples");
  for (uint32_t i = 0; i < b->samples._length; ++i) {
    VibrationSampleToJson(json, NULL, &b->samples._buffer[i]);
  }
  JsonEndArray(json);
  JsonEndObject(json);
}

void SourceReportToJson(Json* json, const char* key, const swarmtwin_msg_SourceReport* r) {
  JsonBeginObject(json, key);
  JsonUint(json, "robot_id", r->robot_id);
  JsonUint(json, "mission_id", r->mission_id);
  JsonUint(json, "seq", r->seq);
  JsonInt(json, "kind", (int64_t)r->kind);
  JsonDouble(json, "mission_time_s", r->mission_time_s);
  Vec3ToJson(json, "p_W", &r->p_W);
  SurfacePointToJson(json, "uv", &r->uv);
  JsonDouble(json, "peak_mps2", r->peak_mps2);
  UintArray(json, "niche_members", r->niche_members._buffer, r->niche_members._length);
  JsonUint(json, "refines_seq", r->refines_seq);
  JsonEndObject(json);
}

void NicheMessageToJson(Json* json, const char* key, const swarmtwin_msg_NicheMessage* m) {
  JsonBeginObject(json, key);
  JsonUint(json, "mission_id", m->mission_id);
  JsonInt(json, "kind", (int64_t)m->kind);
  JsonUint(json, "from_robot", m->from_robot);
  JsonUint(json, "to_robot", m->to_robot);
  JsonUint(json, "niche_id", m->niche_id);
  SurfacePointToJson(json, "target_uv", &m->target_uv);
  JsonDouble(json, "mission_time_s", m->mission_time_s);
  JsonEndObject(json);
}

void ConfirmedSourceToJson(Json* json, const char* key, const swarmtwin_msg_ConfirmedSource* s) {
  JsonBeginObject(json, key);
  JsonUint(json, "source_id", s->source_id);
  JsonUint(json, "mission_id", s->mission_id);
  SurfacePointToJson(json, "uv", &s->uv);
  Vec3ToJson(json, "p_W", &s->p_W);
  JsonDouble(json, "uncertainty_m", s->uncertainty_m);
  JsonDouble(json, "peak_mps2", s->peak_mps2);
  UintArray(json, "confirmed_by", s->confirmed_by._buffer, s->confirmed_by._length);
  JsonDouble(json, "time_found_s", s->time_found_s);
  JsonBool(json, "has_ground_truth", s->has_ground_truth);
  JsonDouble(json, "error_m", s->error_m);
  JsonEndObject(json);
}

void MissionStatusToJson(Json* json, const char* key, const swarmtwin_msg_MissionStatus* s) {
  JsonBeginObject(json, key);
  JsonUint(json, "mission_id", s->mission_id);
  JsonUint(json, "shard_index", s->shard_index);
  JsonUint(json, "shard_count", s->shard_count);
  JsonInt(json, "phase", (int64_t)s->phase);
  JsonDouble(json, "coverage_fraction", s->coverage_fraction);
  JsonDouble(json, "mean_certainty", s->mean_certainty);
  JsonUint(json, "covered_cells", s->covered_cells);
  JsonUint(json, "total_cells", s->total_cells);
  JsonDouble(json, "covered_area_m2", s->covered_area_m2);
  JsonDouble(json, "total_area_m2", s->total_area_m2);
  JsonDouble(json, "coverage_threshold", s->coverage_threshold);
  JsonUint(json, "sources_confirmed", s->sources_confirmed);
  JsonUint(json, "robots_alive", s->robots_alive);
  JsonUint(json, "robots_lost", s->robots_lost);
  UintArray(json, "robots_by_state", s->robots_by_state, swarmtwin_msg_CONTROL_STATE_COUNT);
  JsonDouble(json, "elapsed_s", s->elapsed_s);
  JsonDouble(json, "time_complete_s", s->time_complete_s);
  JsonUint(json, "samples_accepted", s->samples_accepted);
  JsonUint(json, "samples_duplicate", s->samples_duplicate);
  JsonUint(json, "samples_rejected", s->samples_rejected);
  JsonUint(json, "sample_gaps", s->sample_gaps);
  JsonUint(json, "checkpoint_failures", s->checkpoint_failures);
  JsonString(json, "persistence_error", s->persistence_error);
  JsonUint(json, "states_accepted", s->states_accepted);
  JsonUint(json, "states_rejected", s->states_rejected);
  JsonUint(json, "reports_accepted", s->reports_accepted);
  JsonUint(json, "reports_rejected", s->reports_rejected);
  JsonBeginArray(json, "rejected_by_reason");
  for (uint32_t i = 0; i < swarmtwin_msg_REJECT_REASON_COUNT; ++i) JsonUint(json, NULL, s->rejected_by_reason[i]);
  JsonEndArray(json);
  JsonUint(json, "robot_restarts", s->robot_restarts);
  JsonUint(json, "records_old_incarnation", s->records_old_incarnation);
  JsonUint(json, "dds_samples_lost", s->dds_samples_lost);
  JsonUint(json, "dds_samples_rejected", s->dds_samples_rejected);
  JsonUint(json, "dds_incompatible_writers", s->dds_incompatible_writers);
  JsonEndObject(json);
}

void CoverageTileToJson(Json* json, const char* key, const swarmtwin_msg_CoverageTile* t) {
  JsonBeginObject(json, key);
  JsonUint(json, "tile_id", t->tile_id);
  JsonUint(json, "shard_index", t->shard_index);
  JsonUint(json, "mission_id", t->mission_id);
  JsonUint(json, "tile_u", t->tile_u);
  JsonUint(json, "tile_v", t->tile_v);
  JsonUint(json, "cells_u", t->cells_u);
  JsonUint(json, "cells_v", t->cells_v);
  JsonDouble(json, "cell_m", t->cell_m);
  JsonUint(json, "version", t->version);
  OctetArray(json, "certainty", t->certainty._buffer, t->certainty._length);
  JsonEndObject(json);
}

void MissionCommandToJson(Json* json, const char* key, const swarmtwin_msg_MissionCommand* c) {
  JsonBeginObject(json, key);
  JsonUint(json, "mission_id", c->mission_id);
  JsonUint(json, "command_id", c->command_id);
  JsonInt(json, "kind", (int64_t)c->kind);
  JsonString(json, "issued_by", c->issued_by);
  JsonEndObject(json);
}

void QueryRequestToJson(Json* json, const char* key, const swarmtwin_msg_QueryRequest* r) {
  JsonBeginObject(json, key);
  JsonUint(json, "request_id", r->request_id);
  JsonUint(json, "client_id", r->client_id);
  JsonInt(json, "kind", (int64_t)r->kind);
  SurfacePointToJson(json, "point", &r->point);
  SurfaceRectToJson(json, "region", &r->region);
  JsonUint(json, "k", r->k);
  JsonDouble(json, "window_m", r->window_m);
  JsonInt(json, "command", (int64_t)r->command);
  JsonBool(json, "at_time", r->at_time);
  JsonDouble(json, "at_mission_time_s", r->at_mission_time_s);
  JsonEndObject(json);
}

void RegionCoverageToJson(Json* json, const char* key, const swarmtwin_msg_RegionCoverage* r) {
  JsonBeginObject(json, key);
  SurfaceRectToJson(json, "region", &r->region);
  JsonDouble(json, "covered_fraction", r->covered_fraction);
  JsonDouble(json, "mean_certainty", r->mean_certainty);
  JsonUint(json, "cells", r->cells);
  JsonDouble(json, "area_m2", r->area_m2);
  JsonEndObject(json);
}

void QueryReplyToJson(Json* json, const char* key, const swarmtwin_msg_QueryReply* r) {
  JsonBeginObject(json, key);
  JsonUint(json, "request_id", r->request_id);
  JsonUint(json, "client_id", r->client_id);
  JsonUint(json, "chunk_index", r->chunk_index);
  JsonUint(json, "chunk_count", r->chunk_count);
  JsonUint(json, "shard_index", r->shard_index);
  JsonUint(json, "shard_count", r->shard_count);
  JsonInt(json, "kind", (int64_t)r->kind);
  JsonInt(json, "error_code", r->error_code);
  JsonString(json, "error_msg", r->error_msg);
  MissionStatusToJson(json, "status", &r->status);
  JsonBeginArray(json, "robots");
  for (uint32_t i = 0; i < r->robots._length; ++i) RobotStateToJson(json, NULL, &r->robots._buffer[i]);
  JsonEndArray(json);
  JsonBeginArray(json, "sources");
  for (uint32_t i = 0; i < r->sources._length; ++i) {
    ConfirmedSourceToJson(json, NULL, &r->sources._buffer[i]);
  }
  JsonEndArray(json);
  JsonBool(json, "certainty_known", r->certainty_known);
  JsonDouble(json, "certainty", r->certainty);
  JsonBeginArray(json, "regions");
  for (uint32_t i = 0; i < r->regions._length; ++i) {
    RegionCoverageToJson(json, NULL, &r->regions._buffer[i]);
  }
  JsonEndArray(json);
  OctetArray(json, "map_bytes", r->map_bytes._buffer, r->map_bytes._length);
  JsonEndObject(json);
}
