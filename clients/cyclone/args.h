#ifndef SWARMTWIN_CLIENTS_CYCLONE_ARGS_H
#define SWARMTWIN_CLIENTS_CYCLONE_ARGS_H
/// Strict command-line parsing: every value is checked, and a bad one exits with
/// kExitInvalidArgument and a message naming the flag, the value and what would be valid.

#include <stdbool.h>
#include <stdint.h>

typedef struct Args {
  const char* command;  ///< the subcommand, for messages
  int argc;
  char** argv;
  int next;  ///< index of the next unread argument
} Args;

/// The next flag ("--count"), or NULL at the end. Fails on a positional argument.
const char* NextFlag(Args* args);
/// The value after flag; fails if there is none.
const char* FlagValue(Args* args, const char* flag);
/// True if there is a next argument and it is not a flag (a further value of a list flag).
bool HasMoreValues(const Args* args);

uint64_t ParseUint(const char* flag, const char* text, uint64_t min, uint64_t max);
double ParseDouble(const char* flag, const char* text, double min, double max);
/// "U,V" into two doubles, both finite.
void ParsePair(const char* flag, const char* text, double* first, double* second);
/// Fails with "unknown flag" for command.
_Noreturn void UnknownFlag(const Args* args, const char* flag);

#endif
