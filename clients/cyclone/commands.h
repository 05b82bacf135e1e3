#ifndef SWARMTWIN_CLIENTS_CYCLONE_COMMANDS_H
#define SWARMTWIN_CLIENTS_CYCLONE_COMMANDS_H
/// The subcommands of swarmtwin-cyclone. Each parses its own flags (args points after the
/// subcommand name), returns the process exit code (check.h) or exits through Fail().

#include "clients/cyclone/args.h"

int RunMonitor(Args* args);
int RunStatus(Args* args);
int RunRobot(Args* args);
int RunEcho(Args* args);
int RunPublish(Args* args);

/// Handles the flags every subcommand takes (--profile FILE). Returns whether flag was one.
bool HandleCommonFlag(Args* args, const char* flag);
/// Selects the profile (the --profile seen, else the default) and creates the participant.
int StartParticipant(void);

#endif
