// echo and publish: a generic reader and writer for every swarmtwin topic, with the topic's QoS,
// for the per-topic interop matrix. Output is JSON lines on stdout, one object each:
//   {"event":"matched","writers":N} / {"event":"matched","readers":N}  once endpoints matched
//   {"sample":{...}}                                                  one per sample read/written
//                                            (echo --distinct: repeated equal samples only once)
//   {"event":"acked"}                                                 publish: all acknowledged

#include "clients/cyclone/check.h"
#include "clients/cyclone/commands.h"
#include "clients/cyclone/topics.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

// Generous defaults: discovery on loopback takes well under a second, but CI machines stall.
static const double kDefaultTimeoutS = 30.0;

static const TopicSpec* RequireTopic(const Args* args, const char* name) {
  if (name == NULL) Fail(kExitInvalidArgument, "%s: --topic NAME is required", args->command);
  const TopicSpec* spec = FindTopic(name);
  if (spec == NULL) {
    fprintf(stderr, "swarmtwin-cyclone: %s: --topic: unknown topic \"%s\"; known:", args->command,
            name);
    for (int i = 0; i < kTopicCount; ++i) fprintf(stderr, " %s", kTopics[i].name);
    fputc('\n', stderr);
    exit(kExitInvalidArgument);
  }
  return spec;
}

static void PrintEvent(const char* event, const char* count_key, uint32_t count) {
  Json json = JsonOn(stdout);
  JsonBeginObject(&json, NULL);
  JsonString(&json, "event", event);
  if (count_key != NULL) JsonUint(&json, count_key, count);
  JsonEndObject(&json);
  fputc('\n', stdout);
  fflush(stdout);
}

static void PrintSample(const TopicSpec* spec, const void* sample, void* context) {
  (void)context;
  Json json = JsonOn(stdout);
  JsonBeginObject(&json, NULL);
  spec->to_json(&json, "sample", sample);
  JsonEndObject(&json);
  fputc('\n', stdout);
  fflush(stdout);
}

// What echo has printed; with --distinct, a sample equal to one already printed is skipped.
typedef struct EchoState {
  bool distinct;
  uint64_t printed;
  char** seen;  ///< the JSON lines printed, for --distinct (linear scan: test-sized counts)
  size_t seen_count;
} EchoState;

static void EchoSample(const TopicSpec* spec, const void* sample, void* context) {
  EchoState* state = context;
  if (!state->distinct) {
    PrintSample(spec, sample, NULL);
    ++state->printed;
    return;
  }
  char* line = NULL;
  size_t length = 0;
  FILE* memory = open_memstream(&line, &length);
  if (memory == NULL) Fail(kExitInternal, "open_memstream failed");
  Json json = JsonOn(memory);
  JsonBeginObject(&json, NULL);
  spec->to_json(&json, "sample", sample);
  JsonEndObject(&json);
  fclose(memory);
  for (size_t i = 0; i < state->seen_count; ++i) {
    if (strcmp(state->seen[i], line) == 0) {
      free(line);
      return;
    }
  }
  char** grown = realloc(state->seen, (state->seen_count + 1) * sizeof *grown);
  if (grown == NULL) Fail(kExitInternal, "out of memory remembering %zu samples", state->seen_count);
  state->seen = grown;
  state->seen[state->seen_count++] = line;
  fputs(line, stdout);
  fputc('\n', stdout);
  fflush(stdout);
  ++state->printed;
}

int RunEcho(Args* args) {
  const char* topic = NULL;
  uint64_t count = 0;
  double timeout_s = kDefaultTimeoutS;
  EchoState state = {.distinct = false, .printed = 0, .seen = NULL, .seen_count = 0};
  for (const char* flag; (flag = NextFlag(args)) != NULL;) {
    if (HandleCommonFlag(args, flag)) continue;
    if (strcmp(flag, "--topic") == 0) {
      topic = FlagValue(args, flag);
    } else if (strcmp(flag, "--count") == 0) {
      count = ParseUint(flag, FlagValue(args, flag), 1, UINT32_MAX);
    } else if (strcmp(flag, "--distinct") == 0) {
      state.distinct = true;
    } else if (strcmp(flag, "--timeout") == 0) {
      timeout_s = ParseDouble(flag, FlagValue(args, flag), 0.0, 1e6);
    } else {
      UnknownFlag(args, flag);
    }
  }
  const TopicSpec* spec = RequireTopic(args, topic);
  if (count == 0) Fail(kExitInvalidArgument, "echo: --count N (N >= 1) is required");

  const dds_time_t deadline = dds_time() + SecondsToDuration(timeout_s, "--timeout");
  const dds_entity_t participant = StartParticipant();
  const dds_entity_t reader = CreateReader(participant, spec);
  CheckDds(dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS),
           "dds_set_status_mask(reader)");
  const dds_entity_t data = CheckEntity(dds_create_readcondition(reader, DDS_ANY_STATE),
                                        "dds_create_readcondition");
  const dds_entity_t waitset = CheckEntity(dds_create_waitset(participant), "dds_create_waitset");
  CheckDds(dds_waitset_attach(waitset, data, data), "dds_waitset_attach(data)");
  CheckDds(dds_waitset_attach(waitset, reader, reader), "dds_waitset_attach(matched)");

  bool announced = false;
  while (state.printed < count) {
    if (!announced) {
      dds_subscription_matched_status_t status;
      CheckDds(dds_get_subscription_matched_status(reader, &status),
               "dds_get_subscription_matched_status");
      if (status.current_count > 0) {
        PrintEvent("matched", "writers", status.current_count);
        announced = true;
        // Later match changes must not wake the loop: nobody reads that status any more.
        CheckDds(dds_waitset_detach(waitset, reader), "dds_waitset_detach(matched)");
      }
    }
    TakeEach(reader, spec, EchoSample, &state);
    if (state.printed >= count) break;
    if (dds_time() >= deadline) {
      Fail(kExitTimeout, "echo: received %" PRIu64 " of %" PRIu64 " %ssamples of %s within %g s",
           state.printed, count, state.distinct ? "distinct " : "", spec->name, timeout_s);
    }
    CheckDds(dds_waitset_wait_until(waitset, NULL, 0, deadline), "dds_waitset_wait_until(echo)");
  }
  for (size_t i = 0; i < state.seen_count; ++i) free(state.seen[i]);
  free(state.seen);
  CheckDds(dds_delete(participant), "dds_delete(participant)");
  return kExitOk;
}

int RunPublish(Args* args) {
  const char* topic = NULL;
  uint64_t count = 0;
  uint64_t seed = 1;
  uint64_t readers = 1;
  double timeout_s = kDefaultTimeoutS;
  for (const char* flag; (flag = NextFlag(args)) != NULL;) {
    if (HandleCommonFlag(args, flag)) continue;
    if (strcmp(flag, "--topic") == 0) {
      topic = FlagValue(args, flag);
    } else if (strcmp(flag, "--count") == 0) {
      count = ParseUint(flag, FlagValue(args, flag), 1, UINT32_MAX - 1);
    } else if (strcmp(flag, "--seed") == 0) {
      seed = ParseUint(flag, FlagValue(args, flag), 0, UINT64_MAX);
    } else if (strcmp(flag, "--readers") == 0) {
      readers = ParseUint(flag, FlagValue(args, flag), 0, 1024);
    } else if (strcmp(flag, "--timeout") == 0) {
      timeout_s = ParseDouble(flag, FlagValue(args, flag), 0.0, 1e6);
    } else {
      UnknownFlag(args, flag);
    }
  }
  const TopicSpec* spec = RequireTopic(args, topic);
  if (count == 0) Fail(kExitInvalidArgument, "publish: --count N (N >= 1) is required");

  const dds_time_t deadline = dds_time() + SecondsToDuration(timeout_s, "--timeout");
  const dds_entity_t participant = StartParticipant();
  const dds_entity_t writer = CreateWriter(participant, spec);
  // Volatile topics drop what is written before a match: wait for the readers first.
  if (!WaitForWriterMatch(writer, (uint32_t)readers, deadline)) {
    Fail(kExitTimeout, "publish: fewer than %" PRIu64 " readers of %s matched within %g s", readers,
         spec->name, timeout_s);
  }
  PrintEvent("matched", "readers", (uint32_t)readers);

  char what[128];
  snprintf(what, sizeof what, "dds_write(%s)", spec->name);
  void* sample = CheckedCalloc(1, spec->sample_size);
  for (uint32_t i = 0; i < count; ++i) {
    memset(sample, 0, spec->sample_size);
    // One generator per sample: sample i is the same whatever count is.
    Rng rng = {.state = seed ^ (UINT64_C(0xD1B54A32D192ED03) * (i + 1))};
    spec->fill(sample, &rng, i);
    CheckDds(dds_write(writer, sample), what);
    PrintSample(spec, sample, NULL);
    dds_sample_free(sample, spec->descriptor, DDS_FREE_CONTENTS);
  }
  free(sample);

  const dds_time_t now = dds_time();
  const dds_return_t acked = dds_wait_for_acks(writer, deadline > now ? deadline - now : 0);
  if (acked == DDS_RETCODE_TIMEOUT) {
    Fail(kExitTimeout, "publish: the readers of %s did not acknowledge %" PRIu64 " samples within %g s",
         spec->name, count, timeout_s);
  }
  CheckDds(acked, "dds_wait_for_acks");
  PrintEvent("acked", NULL, 0);
  CheckDds(dds_delete(participant), "dds_delete(participant)");
  return kExitOk;
}
