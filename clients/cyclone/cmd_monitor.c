// monitor: watch a mission from a Cyclone DDS participant — twin/status, twin/source and
// robot/state, one line per sample (text or JSON lines {"topic":..., "sample":...}).

#include "clients/cyclone/check.h"
#include "clients/cyclone/commands.h"
#include "clients/cyclone/topics.h"
#include "clients/cyclone/wire_json.h"

#include "robot.h"
#include "twin.h"

#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

// Ctrl-C ends a monitor without a deadline; the wait is sliced this finely to notice it.
static const dds_duration_t kInterruptCheck = DDS_MSECS(200);
static volatile sig_atomic_t interrupted = 0;

static void OnSignal(int signal_number) {
  (void)signal_number;
  interrupted = 1;
}

typedef struct MonitorState {
  bool json;
  uint64_t limit;  ///< 0 = no limit
  uint64_t printed;
} MonitorState;

static void PrintText(const TopicSpec* spec, const void* sample) {
  static const char* const kStates[] = {"RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE"};
  static const char* const kPhases[] = {"PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"};
  if (spec->descriptor == &swarmtwin_msg_MissionStatus_desc) {
    const swarmtwin_msg_MissionStatus* s = sample;
    printf("twin/status   mission=%" PRIu32 " phase=%s coverage=%.4f (%" PRIu32 "/%" PRIu32
           " cells) certainty=%.4f sources=%" PRIu32 " robots=%" PRIu32 " alive/%" PRIu32
           " lost samples=%" PRIu64 " elapsed=%.1f s\n",
           s->mission_id, (unsigned)s->phase < 5 ? kPhases[s->phase] : "UNKNOWN",
           s->coverage_fraction, s->covered_cells, s->total_cells, s->mean_certainty,
           s->sources_confirmed, s->robots_alive, s->robots_lost, s->samples_accepted,
           s->elapsed_s);
  } else if (spec->descriptor == &swarmtwin_msg_ConfirmedSource_desc) {
    const swarmtwin_msg_ConfirmedSource* s = sample;
    printf("twin/source   id=%" PRIu32 " mission=%" PRIu32 " uv=(%.3f, %.3f) m peak=%.3g m/s2 "
           "uncertainty=%.3f m found at %.1f s by %" PRIu32 " robots\n",
           s->source_id, s->mission_id, s->uv.u_m, s->uv.v_m, s->peak_mps2, s->uncertainty_m,
           s->time_found_s, s->confirmed_by._length);
  } else {
    const swarmtwin_msg_RobotState* s = sample;
    printf("robot/state   id=%" PRIu32 " mission=%" PRIu32 " seq=%" PRIu64 " t=%.1f s uv=(%.3f, "
           "%.3f) m state=%s samples=%" PRIu64 "\n",
           s->robot_id, s->mission_id, s->seq, s->mission_time_s, s->uv.u_m, s->uv.v_m,
           (unsigned)s->state < 7 ? kStates[s->state] : "UNKNOWN", s->samples_sent);
  }
}

static void OnSample(const TopicSpec* spec, const void* sample, void* context) {
  MonitorState* state = context;
  if (state->limit != 0 && state->printed >= state->limit) return;
  if (state->json) {
    Json json = JsonOn(stdout);
    JsonBeginObject(&json, NULL);
    JsonString(&json, "topic", spec->name);
    spec->to_json(&json, "sample", sample);
    JsonEndObject(&json);
    fputc('\n', stdout);
  } else {
    PrintText(spec, sample);
  }
  fflush(stdout);
  ++state->printed;
}

int RunMonitor(Args* args) {
  uint64_t count = 0;      // 0 = no limit
  double timeout_s = 0.0;  // 0 = no deadline
  MonitorState state = {.json = false, .limit = 0, .printed = 0};
  for (const char* flag; (flag = NextFlag(args)) != NULL;) {
    if (HandleCommonFlag(args, flag)) continue;
    if (strcmp(flag, "--count") == 0) {
      count = ParseUint(flag, FlagValue(args, flag), 1, UINT64_MAX);
    } else if (strcmp(flag, "--timeout") == 0) {
      timeout_s = ParseDouble(flag, FlagValue(args, flag), 1e-3, 1e6);
    } else if (strcmp(flag, "--json") == 0) {
      state.json = true;
    } else {
      UnknownFlag(args, flag);
    }
  }
  state.limit = count;
  const dds_time_t deadline =
      timeout_s > 0.0 ? dds_time() + SecondsToDuration(timeout_s, "--timeout") : DDS_NEVER;
  signal(SIGINT, OnSignal);
  signal(SIGTERM, OnSignal);

  const dds_entity_t participant = StartParticipant();
  const TopicSpec* specs[] = {FindTopic("swarmtwin/twin/status"), FindTopic("swarmtwin/twin/source"),
                              FindTopic("swarmtwin/robot/state")};
  enum { kReaders = sizeof specs / sizeof specs[0] };
  dds_entity_t readers[kReaders];
  const dds_entity_t waitset = CheckEntity(dds_create_waitset(participant), "dds_create_waitset");
  for (int i = 0; i < kReaders; ++i) {
    readers[i] = CreateReader(participant, specs[i]);
    const dds_entity_t condition = CheckEntity(
        dds_create_readcondition(readers[i], DDS_ANY_STATE), "dds_create_readcondition(monitor)");
    CheckDds(dds_waitset_attach(waitset, condition, condition), "dds_waitset_attach(monitor)");
  }

  while (!interrupted) {
    for (int i = 0; i < kReaders; ++i) {
      TakeEach(readers[i], specs[i], OnSample, &state);
    }
    if (count != 0 && state.printed >= count) break;
    const dds_time_t now = dds_time();
    if (now >= deadline) break;
    const dds_time_t wake = deadline - now > kInterruptCheck ? now + kInterruptCheck : deadline;
    CheckDds(dds_waitset_wait_until(waitset, NULL, 0, wake), "dds_waitset_wait_until(monitor)");
  }
  CheckDds(dds_delete(participant), "dds_delete(participant)");
  if (count != 0 && state.printed < count) {
    Fail(kExitTimeout, "monitor: %" PRIu64 " of %" PRIu64 " samples seen %s", state.printed, count,
         interrupted ? "before the interrupt" : "before the timeout");
  }
  return kExitOk;
}
