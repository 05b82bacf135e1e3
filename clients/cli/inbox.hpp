#pragma once
/// A topic reader that queues every sample for the CLI's main thread. It uses the reader's
/// callback (which runs in a middleware thread with the reader locked) and a mutex of its own
/// that is never held across a DDS call, so waiting on it cannot deadlock against the middleware.
/// (dds::Reader::WaitForData holds its own mutex while it asks the DataReader for its unread count,
/// the reverse of the order on_data_available takes them in; the CLI saw that deadlock and does
/// not use it.)

#include "services/dds/endpoint.hpp"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

namespace swarmtwin::cli {

/// Thread-safe.
template <typename T>
class Inbox {
 public:
  explicit Inbox(swarmtwin::dds::Participant& participant)
      : reader_(participant, [this](const T& sample, const auto&) {
          {
            std::lock_guard lock(mutex_);
            queue_.push_back(sample);
          }
          cv_.notify_all();
        }) {}

  /// Waits up to timeout for at least one sample, then returns every queued sample, oldest first
  /// (empty if none came).
  std::vector<T> WaitAndTake(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); });
    std::vector<T> out;
    out.swap(queue_);
    return out;
  }
  /// Every queued sample, without waiting.
  std::vector<T> Take() { return WaitAndTake(std::chrono::milliseconds(0)); }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> queue_;
  // Last: its callback uses the members above, and it is destroyed (callbacks stopped) first.
  swarmtwin::dds::Reader<T> reader_;
};

}  // namespace swarmtwin::cli
