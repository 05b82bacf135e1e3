#ifndef SWARMTWIN_CLIENTS_CYCLONE_WIRE_JSON_H
#define SWARMTWIN_CLIENTS_CYCLONE_WIRE_JSON_H
/// JSON of every swarmtwin wire type, member names exactly as in idl/*.idl. Enums are their wire
/// value (an integer), arrays and sequences are JSON arrays, octet sequences arrays of integers.
/// This is the form of `swarmtwin-cyclone ... --json`, `echo` and `publish` output.

#include "clients/cyclone/json.h"

#include "common.h"
#include "query.h"
#include "robot.h"
#include "twin.h"

void Vec3ToJson(Json* json, const char* key, const swarmtwin_msg_Vec3* v);
void SurfacePointToJson(Json* json, const char* key, const swarmtwin_msg_SurfacePoint* p);
void SurfaceRectToJson(Json* json, const char* key, const swarmtwin_msg_SurfaceRect* r);
void RobotStateToJson(Json* json, const char* key, const swarmtwin_msg_RobotState* s);
void VibrationSampleToJson(Json* json, const char* key, const swarmtwin_msg_VibrationSample* s);
void VibrationSampleBatchToJson(Json* json, const char* key,
                                const swarmtwin_msg_VibrationSampleBatch* b);
void SourceReportToJson(Json* json, const char* key, const swarmtwin_msg_SourceReport* r);
void NicheMessageToJson(Json* json, const char* key, const swarmtwin_msg_NicheMessage* m);
void ConfirmedSourceToJson(Json* json, const char* key, const swarmtwin_msg_ConfirmedSource* s);
void MissionStatusToJson(Json* json, const char* key, const swarmtwin_msg_MissionStatus* s);
void CoverageTileToJson(Json* json, const char* key, const swarmtwin_msg_CoverageTile* t);
void MissionCommandToJson(Json* json, const char* key, const swarmtwin_msg_MissionCommand* c);
void QueryRequestToJson(Json* json, const char* key, const swarmtwin_msg_QueryRequest* r);
void RegionCoverageToJson(Json* json, const char* key, const swarmtwin_msg_RegionCoverage* r);
void QueryReplyToJson(Json* json, const char* key, const swarmtwin_msg_QueryReply* r);

#endif
