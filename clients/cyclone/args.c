#include "clients/cyclone/args.h"

#include "clients/cyclone/check.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const char* NextFlag(Args* args) {
  if (args->next >= args->argc) return NULL;
  const char* arg = args->argv[args->next++];
  if (strncmp(arg, "--", 2) != 0) {
    Fail(kExitInvalidArgument, "%s: unexpected argument \"%s\" (flags start with --; see --help)",
         args->command, arg);
  }
  return arg;
}

const char* FlagValue(Args* args, const char* flag) {
  if (args->next >= args->argc) {
    Fail(kExitInvalidArgument, "%s: %s needs a value", args->command, flag);
  }
  return args->argv[args->next++];
}

bool HasMoreValues(const Args* args) {
  return args->next < args->argc && strncmp(args->argv[args->next], "--", 2) != 0;
}

uint64_t ParseUint(const char* flag, const char* text, uint64_t min, uint64_t max) {
  char* end = NULL;
  errno = 0;
  const unsigned long long value = strtoull(text, &end, 10);
  if (text[0] == '\0' || text[0] == '-' || errno != 0 || *end != '\0' || value < min ||
      value > max) {
    Fail(kExitInvalidArgument, "%s: expected an integer in [%" PRIu64 ", %" PRIu64 "], got \"%s\"",
         flag, min, max, text);
  }
  return (uint64_t)value;
}

double ParseDouble(const char* flag, const char* text, double min, double max) {
  char* end = NULL;
  errno = 0;
  const double value = strtod(text, &end);
  if (text[0] == '\0' || errno != 0 || *end != '\0' || !isfinite(value) || value < min ||
      value > max) {
    Fail(kExitInvalidArgument, "%s: expected a number in [%g, %g], got \"%s\"", flag, min, max,
         text);
  }
  return value;
}

void ParsePair(const char* flag, const char* text, double* first, double* second) {
  char* end = NULL;
  errno = 0;
  *first = strtod(text, &end);
  const bool first_ok = end != text && *end == ',' && errno == 0 && isfinite(*first);
  const char* rest = first_ok ? end + 1 : "";
  *second = strtod(rest, &end);
  if (!first_ok || end == rest || *end != '\0' || errno != 0 || !isfinite(*second)) {
    Fail(kExitInvalidArgument, "%s: expected two finite numbers \"U,V\" (metres), got \"%s\"", flag,
         text);
  }
}

void UnknownFlag(const Args* args, const char* flag) {
  Fail(kExitInvalidArgument, "%s: unknown flag %s (see swarmtwin-cyclone --help)", args->command,
       flag);
}
