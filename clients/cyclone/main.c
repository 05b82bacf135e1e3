// swarmtwin-cyclone: a Cyclone DDS 0.10 client of swarmtwin, built from the project's IDL with idlc.
// It shows that a participant of another vendor can watch, query and feed the Fast DDS twin.

#include "clients/cyclone/check.h"
#include "clients/cyclone/commands.h"
#include "clients/cyclone/topics.h"

#include <stdio.h>
#include <string.h>

static const char kUsage[] =
    "usage: swarmtwin-cyclone COMMAND [flags]\n"
    "\n"
    "commands:\n"
    "  monitor [--count N] [--timeout S] [--json]\n"
    "      print twin/status, twin/source and robot/state samples as they arrive\n"
    "  status [--timeout S] [--json] [--client-id N]\n"
    "      ask the twin for its MissionStatus (QUERY_KIND_STATUS) and print it\n"
    "  robot --id N --mission M --samples K [--uv U,V ...] [--radius R] [--batch B] [--partition P]\n"
    "        [--period S] [--amplitude A] [--timeout S]\n"
    "      act as a robot: publish K vibration samples along the polyline through the --uv\n"
    "      points, with RobotState updates, and exit once every reader acknowledged them\n"
    "  echo --topic NAME --count N [--distinct] [--timeout S]\n"
    "      print N samples of any swarmtwin topic as JSON lines (--distinct: N different ones,\n"
    "      repeats of a sample already printed are skipped)\n"
    "  publish --topic NAME --count N [--seed S] [--readers R] [--timeout S]\n"
    "      write N deterministic test samples of any topic and print them as JSON lines\n"
    "\n"
    "every command: --profile FILE  Cyclone DDS XML profile (default: CYCLONEDDS_URI if set,\n"
    "               else config/dds/cyclonedds-loopback.xml); domain id from SWARMTWIN_DOMAIN_ID\n"
    "exit codes: 0 ok, 1 invalid argument, 2 not found, 3 timeout, 4 DDS failure, 5 internal;\n"
    "            status exits with the reply's error_code when the twin reports an error\n";

static void PrintTopics(FILE* file) {
  fputs("topics:", file);
  for (int i = 0; i < kTopicCount; ++i) fprintf(file, " %s", kTopics[i].name);
  fputc('\n', file);
}

int main(int argc, char** argv) {
  if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    fputs(kUsage, argc < 2 ? stderr : stdout);
    PrintTopics(argc < 2 ? stderr : stdout);
    return argc < 2 ? kExitInvalidArgument : kExitOk;
  }
  Args args = {.command = argv[1], .argc = argc, .argv = argv, .next = 2};
  if (strcmp(argv[1], "monitor") == 0) return RunMonitor(&args);
  if (strcmp(argv[1], "status") == 0) return RunStatus(&args);
  if (strcmp(argv[1], "robot") == 0) return RunRobot(&args);
  if (strcmp(argv[1], "echo") == 0) return RunEcho(&args);
  if (strcmp(argv[1], "publish") == 0) return RunPublish(&args);
  Fail(kExitInvalidArgument,
       "unknown command \"%s\": expected monitor, status, robot, echo or publish (see --help)",
       argv[1]);
}
