#include "twin/service/checkpointer.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>

namespace swarmtwin::twin {

Checkpointer::Checkpointer(std::filesystem::path directory, CheckpointerParams params,
                           Clock::time_point now)
    : store_(std::move(directory)),
      params_(params),
      next_attempt_(now + params.period),
      retry_(params.first_retry) {}

bool Checkpointer::Due(Clock::time_point now, std::uint64_t model_version) const {
  return model_version != written_version_ && now >= next_attempt_;
}

bool Checkpointer::Write(const TwinModelSnapshot& snapshot, std::uint64_t model_version,
                         Clock::time_point now) {
  std::string error;
  try {
    store_.Save(snapshot);
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::lock_guard lock(health_mutex_);
  if (error.empty()) {
    written_version_ = model_version;
    next_attempt_ = now + params_.period;
    retry_ = params_.first_retry;
    ++health_.checkpoints_written;
    if (!health_.last_error.empty()) {
      std::fprintf(stderr, "swarmtwin-twin: checkpoints are written again (after %llu failures)\n",
                   static_cast<unsigned long long>(health_.checkpoint_failures));
    }
    health_.last_error.clear();
    return true;
  }
  ++health_.checkpoint_failures;
  health_.last_error = error;
  next_attempt_ = now + retry_;
  std::fprintf(stderr,
               "swarmtwin-twin: checkpoint failed (%llu so far), serving from memory, retry in "
               "%lld ms: %s\n",
               static_cast<unsigned long long>(health_.checkpoint_failures),
               static_cast<long long>(retry_.count()), error.c_str());
  retry_ = std::min(retry_ * 2, params_.max_retry);
  return false;
}

PersistenceHealth Checkpointer::health() const {
  std::lock_guard lock(health_mutex_);
  return health_;
}

}  // namespace swarmtwin::twin
