#ifndef SWARMTWIN_CLIENTS_CYCLONE_CHECK_H
#define SWARMTWIN_CLIENTS_CYCLONE_CHECK_H
/// Exit codes and the one check for every Cyclone DDS call. A CLI has no caller to hand an error
/// to: a failed vendor call prints what was being done and Cyclone's reason, then exits.

#include <dds/dds.h>

#include <stdint.h>

/// Exit codes, the numeric values of swarmtwin::ErrorCode (services/common/error.hpp), so that a
/// script sees the same code as a QueryReply's error_code.
enum ExitCode {
  kExitOk = 0,
  kExitInvalidArgument = 1,  ///< bad flags, bad SWARMTWIN_DOMAIN_ID
  kExitNotFound = 2,         ///< profile file missing
  kExitTimeout = 3,          ///< no match, no reply, no acknowledgment in time
  kExitMiddleware = 4,       ///< a Cyclone DDS call failed
  kExitInternal = 5,         ///< anything else (e.g. out of memory)
};

/// Prints "swarmtwin-cyclone: <printf message>" and a newline to stderr and exits with code.
_Noreturn void Fail(int code, const char* format, ...) __attribute__((format(printf, 2, 3)));

/// Returns entity if it is a valid handle (> 0); otherwise fails with kExitMiddleware naming
/// operation and Cyclone's reason (dds_strretcode).
dds_entity_t CheckEntity(dds_entity_t entity, const char* operation);

/// Fails with kExitMiddleware unless ret is DDS_RETCODE_OK (or, for calls that return counts, >= 0).
/// Returns ret.
dds_return_t CheckDds(dds_return_t ret, const char* operation);

/// malloc/calloc that fail with kExitInternal instead of returning NULL.
void* CheckedCalloc(size_t count, size_t size);

#endif
