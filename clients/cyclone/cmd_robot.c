// robot: a foreign robot. It walks a polyline in surface coordinates (u, v) and publishes what a
// swarmtwin robot publishes — VibrationSampleBatch and RobotState — so that the Fast DDS twin
// ingests it like its own robots. Positions p_W are the cylinder embedding of uv (the scenario's
// surface): p_W = (R cos(u/R), R sin(u/R), v).

#include "clients/cyclone/check.h"
#include "clients/cyclone/commands.h"
#include "clients/cyclone/topics.h"
#include "clients/cyclone/wire_json.h"

#include "robot.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { kMaxWaypoints = 64 };

// Defaults from the paper (DESIGN.md §1): cylinder radius 4 m, a gait cycle of about 3 s, and a
// peak acceleration far below a failure source's ~5e-4 m/s² (background only: no cue).
static const double kDefaultRadiusM = 4.0;
static const double kDefaultPeriodS = 3.0;
static const double kDefaultAmplitudeMps2 = 1e-5;
static const uint32_t kDefaultBatch = 16;
static const double kDefaultTimeoutS = 30.0;
// Without --uv: a diagonal across the scenario's 4 m x 4 m patch, 0.5 m from its edges.
static const double kDefaultPath[2][2] = {{0.5, 0.5}, {3.5, 3.5}};

typedef struct Path {
  double uv[kMaxWaypoints][2];
  int n;
} Path;

// The point at arc length s along the polyline (clamped to its ends) and the heading there, the
// angle from +u towards +v.
static void PointAt(const Path* path, double s, double uv[2], double* heading_rad) {
  *heading_rad = 0.0;
  uv[0] = path->uv[0][0];
  uv[1] = path->uv[0][1];
  for (int i = 0; i + 1 < path->n; ++i) {
    const double du = path->uv[i + 1][0] - path->uv[i][0];
    const double dv = path->uv[i + 1][1] - path->uv[i][1];
    const double length = hypot(du, dv);
    if (length > 0.0) *heading_rad = atan2(dv, du);
    if (s <= length || i + 2 == path->n) {
      const double t = length > 0.0 ? fmin(fmax(s / length, 0.0), 1.0) : 0.0;
      uv[0] = path->uv[i][0] + t * du;
      uv[1] = path->uv[i][1] + t * dv;
      return;
    }
    s -= length;
  }
}

static double PathLength(const Path* path) {
  double total = 0.0;
  for (int i = 0; i + 1 < path->n; ++i) {
    total += hypot(path->uv[i + 1][0] - path->uv[i][0], path->uv[i + 1][1] - path->uv[i][1]);
  }
  return total;
}

static swarmtwin_msg_Vec3 Embed(double radius_m, const double uv[2]) {
  const swarmtwin_msg_Vec3 p_W = {radius_m * cos(uv[0] / radius_m), radius_m * sin(uv[0] / radius_m),
                                  uv[1]};
  return p_W;
}

static void PrintWritten(const char* topic, ToJsonFunction to_json, const void* sample) {
  Json json = JsonOn(stdout);
  JsonBeginObject(&json, NULL);
  JsonString(&json, "topic", topic);
  to_json(&json, "sample", sample);
  JsonEndObject(&json);
  fputc('\n', stdout);
}

int RunRobot(Args* args) {
  uint64_t robot_id = UINT64_MAX;
  uint64_t mission_id = UINT64_MAX;
  uint64_t sample_count = 0;
  uint64_t batch = kDefaultBatch;
  double radius_m = kDefaultRadiusM;
  double period_s = kDefaultPeriodS;
  double amplitude_mps2 = kDefaultAmplitudeMps2;
  double timeout_s = kDefaultTimeoutS;
  bool quiet = false;
  const char* partition = NULL;
  Path path = {.n = 0};
  for (const char* flag; (flag = NextFlag(args)) != NULL;) {
    if (HandleCommonFlag(args, flag)) continue;
    if (strcmp(flag, "--id") == 0) {
      robot_id = ParseUint(flag, FlagValue(args, flag), 0, INT32_MAX);
    } else if (strcmp(flag, "--mission") == 0) {
      mission_id = ParseUint(flag, FlagValue(args, flag), 0, UINT32_MAX);
    } else if (strcmp(flag, "--samples") == 0) {
      sample_count = ParseUint(flag, FlagValue(args, flag), 1, UINT32_MAX);
    } else if (strcmp(flag, "--batch") == 0) {
      batch = ParseUint(flag, FlagValue(args, flag), 1, swarmtwin_msg_MAX_SAMPLES_PER_BATCH);
    } else if (strcmp(flag, "--radius") == 0) {
      radius_m = ParseDouble(flag, FlagValue(args, flag), 1e-3, 1e6);
    } else if (strcmp(flag, "--period") == 0) {
      period_s = ParseDouble(flag, FlagValue(args, flag), 0.0, 1e6);
    } else if (strcmp(flag, "--amplitude") == 0) {
      amplitude_mps2 = ParseDouble(flag, FlagValue(args, flag), 0.0, 1e6);
    } else if (strcmp(flag, "--timeout") == 0) {
      timeout_s = ParseDouble(flag, FlagValue(args, flag), 0.0, 1e6);
    } else if (strcmp(flag, "--partition") == 0) {
      partition = FlagValue(args, flag);
    } else if (strcmp(flag, "--quiet") == 0) {
      quiet = true;
    } else if (strcmp(flag, "--xcdr2") == 0) {
      SetWriterDataRepresentation(DDS_DATA_REPRESENTATION_XCDR2);
    } else if (strcmp(flag, "--uv") == 0) {
      do {
        if (path.n == kMaxWaypoints) {
          Fail(kExitInvalidArgument, "robot: --uv: at most %d waypoints", kMaxWaypoints);
        }
        ParsePair(flag, FlagValue(args, flag), &path.uv[path.n][0], &path.uv[path.n][1]);
        ++path.n;
      } while (HasMoreValues(args));
    } else {
      UnknownFlag(args, flag);
    }
  }
  if (robot_id == UINT64_MAX) Fail(kExitInvalidArgument, "robot: --id N is required");
  if (mission_id == UINT64_MAX) Fail(kExitInvalidArgument, "robot: --mission M is required");
  if (sample_count == 0) Fail(kExitInvalidArgument, "robot: --samples K (K >= 1) is required");
  if (path.n == 0) {
    path.n = 2;
    memcpy(path.uv, kDefaultPath, sizeof kDefaultPath);
  }

  const dds_time_t deadline = dds_time() + SecondsToDuration(timeout_s, "--timeout");
  const dds_entity_t participant = StartParticipant();
  const TopicSpec* state_topic = FindTopic("swarmtwin/robot/state");
  const TopicSpec* samples_topic = FindTopic("swarmtwin/robot/samples");
  // --partition: the robot's partition (robot/N), which DDS Security requires (SECURITY.md).
  dds_entity_t publisher = participant;
  if (partition != NULL) {
    dds_qos_t* publisher_qos = dds_create_qos();
    if (publisher_qos == NULL) Fail(kExitInternal, "dds_create_qos: out of memory");
    dds_qset_partition1(publisher_qos, partition);
    publisher = CheckEntity(dds_create_publisher(participant, publisher_qos, NULL),
                            "dds_create_publisher(--partition)");
    dds_delete_qos(publisher_qos);
  }
  const dds_entity_t state_writer = CreateWriterIn(participant, publisher, state_topic);
  const dds_entity_t samples_writer = CreateWriterIn(participant, publisher, samples_topic);
  // Transient-local, so a late twin would still get the data while this process runs; but the
  // process exits once acknowledged, so it waits for at least one reader (the twin) first.
  if (!WaitForWriterMatch(samples_writer, 1, deadline) ||
      !WaitForWriterMatch(state_writer, 1, deadline)) {
    Fail(kExitTimeout, "robot: no reader of %s and %s matched within %g s (is swarmtwin-twin "
         "running on domain %u?)", samples_topic->name, state_topic->name, timeout_s,
         (unsigned)DomainId());
  }

  const double length_m = PathLength(&path);
  swarmtwin_msg_VibrationSampleBatch message;
  memset(&message, 0, sizeof message);
  message.robot_id = (uint32_t)robot_id;
  message.mission_id = (uint32_t)mission_id;
  message.samples._maximum = (uint32_t)batch;
  message.samples._buffer = CheckedCalloc(batch, sizeof(swarmtwin_msg_VibrationSample));
  swarmtwin_msg_RobotState state;
  memset(&state, 0, sizeof state);
  state.robot_id = (uint32_t)robot_id;
  state.mission_id = (uint32_t)mission_id;
  state.state = swarmtwin_msg_CONTROL_STATE_RANDOM_WALK;
  state.niche_partner = swarmtwin_msg_NO_ROBOT;

  for (uint64_t first = 0; first < sample_count; first += batch) {
    const uint64_t n = sample_count - first < batch ? sample_count - first : batch;
    double heading_rad = 0.0;
    message.samples._length = (uint32_t)n;
    // Sequence numbers count from 0, as the twin expects of every robot (no gap before the first).
    message.batch_seq = first / batch;
    for (uint64_t k = 0; k < n; ++k) {
      const uint64_t i = first + k;
      // Samples spread evenly along the path by arc length, first and last on its ends.
      const double s = sample_count > 1 ? length_m * (double)i / (double)(sample_count - 1) : 0.0;
      swarmtwin_msg_VibrationSample* sample = &message.samples._buffer[k];
      double uv[2];
      PointAt(&path, s, uv, &heading_rad);
      sample->seq = i;
      sample->mission_time_s = (double)i * period_s;
      sample->uv.u_m = uv[0];
      sample->uv.v_m = uv[1];
      sample->p_W = Embed(radius_m, uv);
      sample->amplitude_mps2 = amplitude_mps2;
    }
    CheckDds(dds_write(samples_writer, &message), "dds_write(swarmtwin/robot/samples)");
    const swarmtwin_msg_VibrationSample* last = &message.samples._buffer[n - 1];
    state.seq = message.batch_seq;
    state.mission_time_s = last->mission_time_s;
    state.p_W = last->p_W;
    state.uv = last->uv;
    state.heading_rad = heading_rad;
    state.seconds_in_state[swarmtwin_msg_CONTROL_STATE_RANDOM_WALK] = last->mission_time_s;
    state.samples_sent = first + n;
    CheckDds(dds_write(state_writer, &state), "dds_write(swarmtwin/robot/state)");
    if (!quiet) {
      PrintWritten(samples_topic->name, samples_topic->to_json, &message);
      PrintWritten(state_topic->name, state_topic->to_json, &state);
    }
  }
  free(message.samples._buffer);
  fflush(stdout);

  const dds_time_t now = dds_time();
  const dds_return_t acked = dds_wait_for_acks(samples_writer,
                                               deadline > now ? deadline - now : 0);
  if (acked == DDS_RETCODE_TIMEOUT) {
    Fail(kExitTimeout, "robot: %s was not acknowledged by every reader within %g s",
         samples_topic->name, timeout_s);
  }
  CheckDds(acked, "dds_wait_for_acks(swarmtwin/robot/samples)");
  const dds_time_t later = dds_time();
  const dds_return_t state_acked =
      dds_wait_for_acks(state_writer, deadline > later ? deadline - later : 0);
  if (state_acked == DDS_RETCODE_TIMEOUT) {
    Fail(kExitTimeout, "robot: %s was not acknowledged by every reader within %g s",
         state_topic->name, timeout_s);
  }
  CheckDds(state_acked, "dds_wait_for_acks(swarmtwin/robot/state)");
  fprintf(stderr, "swarmtwin-cyclone: robot %" PRIu64 ": %" PRIu64 " samples acknowledged\n",
          robot_id, sample_count);
  CheckDds(dds_delete(participant), "dds_delete(participant)");
  return kExitOk;
}
