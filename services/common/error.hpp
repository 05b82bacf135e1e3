#pragma once
/// Errors of swarmtwin: one exception type for caller, config and input errors, and an always-on
/// check for bugs. See STYLE: bugs abort, bad input throws swarmtwin::Error with a code.

#include <stdexcept>
#include <string>
#include <string_view>

namespace swarmtwin {

/// What kind of failure an Error reports; carried on the wire as QueryReply::error_code.
enum class ErrorCode : int {
  kOk = 0,
  kInvalidArgument = 1,   ///< a value out of range, not finite, of the wrong type
  kNotFound = 2,          ///< a file, a robot, a source that does not exist
  kTimeout = 3,           ///< no answer within the allowed time
  kMiddleware = 4,        ///< a DDS or OctoMap call failed
  kInternal = 5,          ///< anything else that escaped a handler
};

const char* ToString(ErrorCode code);

/// The one exception type for caller, config and input errors. The message names the function or
/// JSON path, the offending value and what would be valid.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

/// Throws Error(kInvalidArgument, message): the one spelling of "this input is out of range".
[[noreturn]] inline void ThrowInvalidArgument(const std::string& message) {
  throw Error(ErrorCode::kInvalidArgument, message);
}

[[noreturn]] void AbortOnFailedDemand(const char* condition, const char* file, int line);

}  // namespace swarmtwin

/// Always-on check for programming errors: prints the condition and file:line, then aborts.
#define SWARMTWIN_DEMAND(condition)                                              \
  do {                                                                           \
    if (!(condition)) ::swarmtwin::AbortOnFailedDemand(#condition, __FILE__, __LINE__); \
  } while (false)
