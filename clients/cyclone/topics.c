#include "clients/cyclone/topics.h"

#include "clients/cyclone/check.h"
#include "clients/cyclone/wire_json.h"

#include "query.h"
#include "robot.h"
#include "twin.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef SWARMTWIN_CYCLONE_PROFILE
#error "SWARMTWIN_CYCLONE_PROFILE must name config/dds/cyclonedds-loopback.xml"
#endif

// The numbers of idl/README.md: the robot-keyed topics allow 16384 instances (robots), the other
// keyed topics 4096 (sources, shards, tiles), a robot keeps 4096 sample batches for late joiners, KEEP_ALL topics are bounded at 1024 samples,
// mission commands keep the last 64 for late joiners. The highest domain id whose RTPS ports still fit in 16 bits is 232.
enum {
  kKeyedInstances = 4096,
  kRobotInstances = 16384,
  kSampleHistoryPerRobot = 4096,
  kKeepAllBound = 1024,
  kCommandHistory = 64,
  kRobotLeaseS = 10,
  kMaxDomainId = 232,
};

// The printers take their own type; the table holds them behind a const void* signature.
#define JSON_ADAPTER(type)                                                  \
  static void type##Json(Json* json, const char* key, const void* sample) { \
    type##ToJson(json, key, sample);                                        \
  }
JSON_ADAPTER(RobotState)
JSON_ADAPTER(VibrationSampleBatch)
JSON_ADAPTER(SourceReport)
JSON_ADAPTER(NicheMessage)
JSON_ADAPTER(ConfirmedSource)
JSON_ADAPTER(MissionStatus)
JSON_ADAPTER(CoverageTile)
JSON_ADAPTER(MissionCommand)
JSON_ADAPTER(QueryRequest)
JSON_ADAPTER(QueryReply)

// SPEC(name, Type, ToJson, Fill, TopicQos members in declaration order)
#define SPEC(topic_name, type, json_fn, fill_fn, ...)                                    \
  {                                                                                      \
    .name = topic_name, .descriptor = &swarmtwin_msg_##type##_desc,                      \
    .sample_size = sizeof(swarmtwin_msg_##type), .qos = {__VA_ARGS__},                   \
    .to_json = json_fn, .fill = fill_fn                                  \
  }

// Columns: transient_local, keep_all, depth, max_instances, liveliness_lease_s.
const TopicSpec kTopics[kTopicCount] = {
    SPEC("swarmtwin/robot/state", RobotState, RobotStateJson, FillRobotState,
         true, false, 1, kRobotInstances, kRobotLeaseS),
    SPEC("swarmtwin/robot/samples", VibrationSampleBatch, VibrationSampleBatchJson,
         FillVibrationSampleBatch, true, false, kSampleHistoryPerRobot, kRobotInstances, 0),
    SPEC("swarmtwin/robot/source_report", SourceReport, SourceReportJson, FillSourceReport,
         true, true, kKeepAllBound, 1, 0),
    SPEC("swarmtwin/swarm/niche", NicheMessage, NicheMessageJson, FillNicheMessage,
         false, true, kKeepAllBound, 1, 0),
    SPEC("swarmtwin/twin/source", ConfirmedSource, ConfirmedSourceJson, FillConfirmedSource,
         true, false, 1, kKeyedInstances, 0),
    SPEC("swarmtwin/twin/status", MissionStatus, MissionStatusJson, FillMissionStatus,
         true, false, 1, kKeyedInstances, 0),
    SPEC("swarmtwin/twin/coverage_tile", CoverageTile, CoverageTileJson, FillCoverageTile,
         true, false, 1, kKeyedInstances, 0),
    SPEC("swarmtwin/mission/command", MissionCommand, MissionCommandJson, FillMissionCommand,
         true, false, kCommandHistory, 1, 0),
    SPEC("swarmtwin/query/request", QueryRequest, QueryRequestJson, FillQueryRequest,
         false, true, kKeepAllBound, kKeyedInstances, 0),
    SPEC("swarmtwin/query/reply", QueryReply, QueryReplyJson, FillQueryReply,
         false, true, kKeepAllBound, kKeyedInstances, 0),
};

const TopicSpec* FindTopic(const char* name) {
  static const char kPrefix[] = "swarmtwin/";
  for (int i = 0; i < kTopicCount; ++i) {
    if (strcmp(kTopics[i].name, name) == 0) return &kTopics[i];
    if (strcmp(kTopics[i].name + sizeof kPrefix - 1, name) == 0) return &kTopics[i];
  }
  return NULL;
}

void SelectProfile(const char* profile_file) {
  const char* file = profile_file;
  if (file == NULL) {
    const char* env = getenv("CYCLONEDDS_URI");
    if (env != NULL && *env != '\0') return;  // the user's choice wins
    file = SWARMTWIN_CYCLONE_PROFILE;
  }
  if (access(file, R_OK) != 0) {
    Fail(kExitNotFound, "Cyclone DDS profile %s cannot be read: %s", file, strerror(errno));
  }
  char uri[4096];
  const int n = snprintf(uri, sizeof uri, "file://%s", file);
  if (n < 0 || (size_t)n >= sizeof uri) Fail(kExitInvalidArgument, "--profile: path too long: %s", file);
  if (setenv("CYCLONEDDS_URI", uri, 1) != 0) {
    Fail(kExitInternal, "setenv(CYCLONEDDS_URI) failed: %s", strerror(errno));
  }
}

dds_domainid_t DomainId(void) {
  const char* env = getenv("SWARMTWIN_DOMAIN_ID");
  if (env == NULL || *env == '\0') return 0;
  char* end = NULL;
  errno = 0;
  const long value = strtol(env, &end, 10);
  if (errno != 0 || *end != '\0' || value < 0 || value > kMaxDomainId) {
    Fail(kExitInvalidArgument, "SWARMTWIN_DOMAIN_ID: expected an integer in [0, %d], got \"%s\"",
         kMaxDomainId, env);
  }
  return (dds_domainid_t)value;
}

dds_entity_t CreateParticipant(void) {
  // Cyclone DDS does not speak Fast DDS's Discovery Server protocol: with SWARMTWIN_DISCOVERY=ds
  // this client would wait for peers it can never discover, so it says why instead.
  const char* discovery = getenv("SWARMTWIN_DISCOVERY");
  if (discovery != NULL && *discovery != '\0' && strcmp(discovery, "simple") != 0) {
    Fail(kExitInvalidArgument,
         "SWARMTWIN_DISCOVERY=%s: Cyclone DDS does not implement Fast DDS's Discovery Server; this client "
         "uses simple discovery only (unset SWARMTWIN_DISCOVERY, or \"simple\"), against a twin that does too",
         discovery);
  }
  const dds_domainid_t domain = DomainId();
  char what[64];
  snprintf(what, sizeof what, "dds_create_participant(domain %u)", (unsigned)domain);
  return CheckEntity(dds_create_participant(domain, NULL, NULL), what);
}

static dds_data_representation_id_t g_writer_representation = DDS_DATA_REPRESENTATION_XCDR1;

void SetWriterDataRepresentation(dds_data_representation_id_t representation) {
  g_writer_representation = representation;
}

dds_qos_t* CreateTopicQos(const TopicSpec* spec, bool reader) {
  dds_qos_t* qos = dds_create_qos();
  if (qos == NULL) Fail(kExitInternal, "dds_create_qos: out of memory");
  const TopicQos* t = &spec->qos;
  const dds_history_kind_t history = t->keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  const int32_t max_samples = t->max_instances * t->depth;
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, t->transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL
                                              : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, history, t->depth);
  dds_qset_resource_limits(qos, max_samples, t->max_instances, t->depth);
  if (!reader && t->transient_local) {
    // Cyclone serves late joiners from the durability_service history (default KEEP_LAST 1), not
    // from the writer history as Fast DDS does: without this a robot would replay 1 batch, not 4096.
    dds_qset_durability_service(qos, 0, history, t->depth, max_samples, t->max_instances, t->depth);
  }
  if (!reader && t->liveliness_lease_s > 0) {
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(t->liveliness_lease_s));
  }
  // The wire contract is XCDR1 (what Fast DDS 2.9 reads and writes for @final types).
  const dds_data_representation_id_t representation =
      reader ? DDS_DATA_REPRESENTATION_XCDR1 : g_writer_representation;
  dds_qset_data_representation(qos, 1, &representation);
  return qos;
}

dds_entity_t CreateTopic(dds_entity_t participant, const TopicSpec* spec) {
  char what[128];
  snprintf(what, sizeof what, "dds_create_topic(%s)", spec->name);
  return CheckEntity(dds_create_topic(participant, spec->descriptor, spec->name, NULL, NULL), what);
}

dds_entity_t CreateWriter(dds_entity_t participant, const TopicSpec* spec) {
  return CreateWriterIn(participant, participant, spec);
}

dds_entity_t CreateWriterIn(dds_entity_t participant, dds_entity_t publisher, const TopicSpec* spec) {
  const dds_entity_t topic = CreateTopic(participant, spec);
  dds_qos_t* qos = CreateTopicQos(spec, false);
  char what[128];
  snprintf(what, sizeof what, "dds_create_writer(%s)", spec->name);
  const dds_entity_t writer = CheckEntity(dds_create_writer(publisher, topic, qos, NULL), what);
  dds_delete_qos(qos);
  return writer;
}

dds_entity_t CreateReader(dds_entity_t participant, const TopicSpec* spec) {
  const dds_entity_t topic = CreateTopic(participant, spec);
  dds_qos_t* qos = CreateTopicQos(spec, true);
  char what[128];
  snprintf(what, sizeof what, "dds_create_reader(%s)", spec->name);
  const dds_entity_t reader = CheckEntity(dds_create_reader(participant, topic, qos, NULL), what);
  dds_delete_qos(qos);
  return reader;
}

dds_duration_t SecondsToDuration(double seconds, const char* what) {
  // 1e9 s (~31 years) keeps the nanosecond count far from overflow.
  if (!(seconds >= 0.0 && seconds <= 1e9)) {
    Fail(kExitInvalidArgument, "%s: expected seconds in [0, 1e9], got %g", what, seconds);
  }
  return (dds_duration_t)(seconds * 1e9);
}

// Waits on the entity's status condition until matched(entity) >= n or the deadline passes.
static bool WaitForMatch(dds_entity_t entity, uint32_t n, dds_time_t deadline, bool writer) {
  const uint32_t mask = writer ? DDS_PUBLICATION_MATCHED_STATUS : DDS_SUBSCRIPTION_MATCHED_STATUS;
  CheckDds(dds_set_status_mask(entity, mask), "dds_set_status_mask(matched)");
  const dds_entity_t waitset =
      CheckEntity(dds_create_waitset(dds_get_participant(entity)), "dds_create_waitset");
  CheckDds(dds_waitset_attach(waitset, entity, entity), "dds_waitset_attach(matched)");
  bool matched = false;
  while (true) {
    uint32_t current = 0;
    if (writer) {
      dds_publication_matched_status_t status;
      CheckDds(dds_get_publication_matched_status(entity, &status),
               "dds_get_publication_matched_status");
      current = status.current_count;
    } else {
      dds_subscription_matched_status_t status;
      CheckDds(dds_get_subscription_matched_status(entity, &status),
               "dds_get_subscription_matched_status");
      current = status.current_count;
    }
    if (current >= n) {
      matched = true;
      break;
    }
    if (dds_time() >= deadline) break;
    CheckDds(dds_waitset_wait_until(waitset, NULL, 0, deadline), "dds_waitset_wait_until(matched)");
  }
  CheckDds(dds_delete(waitset), "dds_delete(waitset)");
  return matched;
}

bool WaitForWriterMatch(dds_entity_t writer, uint32_t n, dds_time_t deadline) {
  return WaitForMatch(writer, n, deadline, true);
}

bool WaitForReaderMatch(dds_entity_t reader, uint32_t n, dds_time_t deadline) {
  return WaitForMatch(reader, n, deadline, false);
}

uint32_t TakeEach(dds_entity_t reader, const TopicSpec* spec, SampleFunction on_sample,
                  void* context) {
  // Loaned samples: Cyclone owns the memory, returned after each round.
  enum { kTakeBatch = 64 };
  uint32_t valid = 0;
  char what[128];
  snprintf(what, sizeof what, "dds_take(%s)", spec->name);
  while (true) {
    void* samples[kTakeBatch] = {NULL};
    dds_sample_info_t infos[kTakeBatch];
    const dds_return_t n = CheckDds(dds_take(reader, samples, infos, kTakeBatch, kTakeBatch), what);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      ++valid;
      on_sample(spec, samples[i], context);
    }
    if (n > 0) CheckDds(dds_return_loan(reader, samples, n), "dds_return_loan");
    if (n < kTakeBatch) return valid;
  }
}
