#include "clients/cyclone/check.h"
#include "clients/cyclone/commands.h"
#include "clients/cyclone/topics.h"

#include <string.h>

// The --profile seen on the command line, if any.
static const char* selected_profile_file = NULL;

bool HandleCommonFlag(Args* args, const char* flag) {
  if (strcmp(flag, "--profile") == 0) {
    selected_profile_file = FlagValue(args, flag);
    return true;
  }
  return false;
}

int StartParticipant(void) {
  SelectProfile(selected_profile_file);
  return CreateParticipant();
}
