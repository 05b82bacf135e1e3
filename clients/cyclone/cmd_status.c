// status: one QUERY_KIND_STATUS request to the twin, by the request/reply conventions of
// idl/README.md, and its MissionStatus printed.

#include "clients/cyclone/check.h"
#include "clients/cyclone/commands.h"
#include "clients/cyclone/topics.h"
#include "clients/cyclone/wire_json.h"

#include "query.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static const double kDefaultTimeoutS = 10.0;
// If no reply came this long after the request, the same request (same ids) is written again:
// the twin's reply writer may not yet have matched this client's reply reader when it answered
// (the reply topic is VOLATILE), and a STATUS request is safe to repeat.
static const dds_duration_t kResendInterval = DDS_SECS(2);

typedef struct ReplyWait {
  uint32_t client_id;
  uint64_t request_id;
  bool have_reply;
  uint64_t ignored;
  swarmtwin_msg_QueryReply reply;  ///< the first matching reply; its sequences are not kept
} ReplyWait;

static void OnReply(const TopicSpec* spec, const void* sample, void* context) {
  (void)spec;
  ReplyWait* wait = context;
  const swarmtwin_msg_QueryReply* reply = sample;
  if (reply->client_id != wait->client_id || reply->request_id != wait->request_id ||
      wait->have_reply) {
    ++wait->ignored;
    return;
  }
  // A STATUS reply is a single chunk; only the plain members are used. Every sequence is cleared:
  // its buffer belongs to the loan, which is returned after this call.
  wait->reply = *reply;
  memset(&wait->reply.robots, 0, sizeof wait->reply.robots);
  memset(&wait->reply.robots_lost, 0, sizeof wait->reply.robots_lost);
  memset(&wait->reply.sources, 0, sizeof wait->reply.sources);
  memset(&wait->reply.regions, 0, sizeof wait->reply.regions);
  memset(&wait->reply.map_bytes, 0, sizeof wait->reply.map_bytes);
  wait->have_reply = true;
}

static const char* PhaseName(swarmtwin_msg_MissionPhase phase) {
  static const char* const kNames[] = {"PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"};
  return (unsigned)phase < sizeof kNames / sizeof kNames[0] ? kNames[phase] : "UNKNOWN";
}

static void PrintStatusText(const swarmtwin_msg_MissionStatus* s) {
  static const char* const kStates[] = {"RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE"};
  printf("mission_id:         %" PRIu32 "\n", s->mission_id);
  printf("phase:              %s (%d)\n", PhaseName(s->phase), (int)s->phase);
  printf("coverage_fraction:  %.6f\n", s->coverage_fraction);
  printf("mean_certainty:     %.6f\n", s->mean_certainty);
  printf("covered_cells:      %" PRIu32 "\n", s->covered_cells);
  printf("total_cells:        %" PRIu32 "\n", s->total_cells);
  printf("coverage_threshold: %.6f\n", s->coverage_threshold);
  printf("sources_confirmed:  %" PRIu32 "\n", s->sources_confirmed);
  printf("robots_alive:       %" PRIu32 "\n", s->robots_alive);
  printf("robots_lost:        %" PRIu32 "\n", s->robots_lost);
  printf("robots_by_state:   ");
  for (uint32_t i = 0; i < swarmtwin_msg_CONTROL_STATE_COUNT; ++i) {
    printf(" %s=%" PRIu32, kStates[i], s->robots_by_state[i]);
  }
  printf("\n");
  printf("elapsed_s:          %.3f\n", s->elapsed_s);
  printf("time_complete_s:    %.3f\n", s->time_complete_s);
  printf("samples_accepted:   %" PRIu64 "\n", s->samples_accepted);
  printf("samples_duplicate:  %" PRIu64 "\n", s->samples_duplicate);
  printf("samples_rejected:   %" PRIu64 "\n", s->samples_rejected);
  printf("sample_gaps:        %" PRIu64 "\n", s->sample_gaps);
  printf("checkpoint_failures: %" PRIu64 "\n", s->checkpoint_failures);
  printf("persistence_error:  %s\n", s->persistence_error);
}

// A random non-zero client id: splitmix64 of the wall clock and the pid, so that two clients
// started together differ. --client-id fixes it for reproducible runs.
static uint32_t RandomClientId(void) {
  Rng rng = {.state = (uint64_t)dds_time() ^ ((uint64_t)getpid() << 32)};
  uint32_t id = 0;
  while (id == 0) id = (uint32_t)RngNext(&rng);
  return id;
}

int RunStatus(Args* args) {
  double timeout_s = kDefaultTimeoutS;
  bool json = false;
  uint32_t client_id = 0;
  for (const char* flag; (flag = NextFlag(args)) != NULL;) {
    if (HandleCommonFlag(args, flag)) continue;
    if (strcmp(flag, "--timeout") == 0) {
      timeout_s = ParseDouble(flag, FlagValue(args, flag), 0.0, 1e6);
    } else if (strcmp(flag, "--json") == 0) {
      json = true;
    } else if (strcmp(flag, "--client-id") == 0) {
      client_id = (uint32_t)ParseUint(flag, FlagValue(args, flag), 1, UINT32_MAX);
    } else {
      UnknownFlag(args, flag);
    }
  }
  if (client_id == 0) client_id = RandomClientId();

  const dds_time_t deadline = dds_time() + SecondsToDuration(timeout_s, "--timeout");
  const dds_entity_t participant = StartParticipant();
  const TopicSpec* request_topic = FindTopic("swarmtwin/query/request");
  const TopicSpec* reply_topic = FindTopic("swarmtwin/query/reply");
  const dds_entity_t writer = CreateWriter(participant, request_topic);
  const dds_entity_t reader = CreateReader(participant, reply_topic);
  // Volatile topics: wait until the twin's request reader and reply writer matched.
  if (!WaitForWriterMatch(writer, 1, deadline)) {
    Fail(kExitTimeout, "status: no twin matched %s within %g s (is swarmtwin-twin running on "
         "domain %u?)", request_topic->name, timeout_s, (unsigned)DomainId());
  }
  if (!WaitForReaderMatch(reader, 1, deadline)) {
    Fail(kExitTimeout, "status: no twin matched %s within %g s", reply_topic->name, timeout_s);
  }

  const dds_entity_t data = CheckEntity(dds_create_readcondition(reader, DDS_ANY_STATE),
                                        "dds_create_readcondition(query/reply)");
  const dds_entity_t waitset = CheckEntity(dds_create_waitset(participant), "dds_create_waitset");
  CheckDds(dds_waitset_attach(waitset, data, data), "dds_waitset_attach(query/reply)");

  swarmtwin_msg_QueryRequest request;
  memset(&request, 0, sizeof request);
  request.request_id = 1;
  request.client_id = client_id;
  request.kind = swarmtwin_msg_QUERY_KIND_STATUS;
  ReplyWait wait = {.client_id = client_id, .request_id = request.request_id};
  dds_time_t resend_at = 0;
  while (!wait.have_reply) {
    const dds_time_t now = dds_time();
    if (now >= deadline) {
      Fail(kExitTimeout, "status: no reply to QUERY_KIND_STATUS request %" PRIu64 " of client %" PRIu32
           " within %g s (%" PRIu64 " replies for other requests ignored)",
           request.request_id, client_id, timeout_s, wait.ignored);
    }
    if (now >= resend_at) {
      CheckDds(dds_write(writer, &request), "dds_write(swarmtwin/query/request)");
      resend_at = now + kResendInterval;
    }
    CheckDds(dds_waitset_wait_until(waitset, NULL, 0, resend_at < deadline ? resend_at : deadline),
             "dds_waitset_wait_until(query/reply)");
    TakeEach(reader, reply_topic, OnReply, &wait);
  }

  const swarmtwin_msg_QueryReply* reply = &wait.reply;
  if (reply->error_code != 0) {
    const int code = reply->error_code >= kExitInvalidArgument && reply->error_code <= kExitInternal
                         ? reply->error_code
                         : kExitInternal;
    Fail(code, "status: the twin answered request %" PRIu64 " with error_code %" PRId32 ": %s",
         reply->request_id, reply->error_code, reply->error_msg);
  }
  if (json) {
    Json out = JsonOn(stdout);
    MissionStatusToJson(&out, NULL, &reply->status);
    fputc('\n', stdout);
  } else {
    PrintStatusText(&reply->status);
  }
  fflush(stdout);
  CheckDds(dds_delete(participant), "dds_delete(participant)");
  return kExitOk;
}
