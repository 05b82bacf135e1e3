#include "services/common/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace swarmtwin {

const char* ToString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kNotFound: return "not found";
    case ErrorCode::kTimeout: return "timeout";
    case ErrorCode::kMiddleware: return "middleware failure";
    case ErrorCode::kInternal: return "internal error";
  }
  return "unknown error";
}

void AbortOnFailedDemand(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "swarmtwin: failed demand '%s' at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace swarmtwin
