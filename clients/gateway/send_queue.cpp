#include "clients/gateway/send_queue.hpp"

#include "services/common/error.hpp"

namespace swarmtwin::gateway {

const char* FrameClassName(FrameClass c) {
  switch (c) {
    case FrameClass::kTile: return "tile";
    case FrameClass::kRobot: return "robot";
    case FrameClass::kSource: return "source";
    case FrameClass::kStatus: return "status";
    case FrameClass::kControl: return "control";
  }
  return "unknown";
}

SendQueue::SendQueue(std::size_t max_bytes) : max_bytes_(max_bytes) {
  if (max_bytes == 0) {
    throw Error(ErrorCode::kInvalidArgument, "SendQueue: max_bytes 0; expected at least 1 byte");
  }
}

void SendQueue::EraseLocked(std::list<OutFrame>::iterator it) {
  if (Keyed(it->frame_class)) by_key_.erase({it->channel, it->key});
  bytes_ -= Cost(*it);
  frames_.erase(it);
}

SendQueue::PushResult SendQueue::Push(OutFrame frame) {
  std::unique_lock lock(mutex_);
  if (closed_) return PushResult::kQueued;
  ++counters_.pushed;
  if (Keyed(frame.frame_class)) {
    const auto found = by_key_.find({frame.channel, frame.key});
    if (found != by_key_.end()) {
      OutFrame& queued = *found->second;
      bytes_ -= Cost(queued);
      queued.payload = std::move(frame.payload);
      queued.time_ns = frame.time_ns;
      bytes_ += Cost(queued);
      ++counters_.coalesced;
      return PushResult::kCoalesced;
    }
  }
  bytes_ += Cost(frame);
  frames_.push_back(std::move(frame));
  if (Keyed(frames_.back().frame_class)) {
    by_key_[{frames_.back().channel, frames_.back().key}] = std::prev(frames_.end());
  }
  // Give up the oldest frames of the cheapest class first.
  for (int c = 0; bytes_ > max_bytes_ && c <= static_cast<int>(FrameClass::kSource); ++c) {
    for (auto it = frames_.begin(); bytes_ > max_bytes_ && it != frames_.end();) {
      if (static_cast<int>(it->frame_class) != c) {
        ++it;
        continue;
      }
      ++counters_.dropped[static_cast<std::size_t>(c)];
      auto next = std::next(it);
      EraseLocked(it);
      it = next;
    }
  }
  const bool overflow = bytes_ > max_bytes_;
  lock.unlock();
  cv_.notify_one();
  return overflow ? PushResult::kOverflow : PushResult::kQueued;
}

std::optional<OutFrame> SendQueue::Pop(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || !frames_.empty(); });
  if (closed_ || frames_.empty()) return std::nullopt;
  OutFrame out = frames_.front();
  EraseLocked(frames_.begin());
  return out;
}

void SendQueue::Close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    frames_.clear();
    by_key_.clear();
    bytes_ = 0;
  }
  cv_.notify_all();
}

std::size_t SendQueue::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

std::size_t SendQueue::size() const {
  std::lock_guard lock(mutex_);
  return frames_.size();
}

SendQueueCounters SendQueue::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace swarmtwin::gateway
