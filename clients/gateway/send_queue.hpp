#pragma once
/// The outgoing frames of one WebSocket client, bounded in bytes. A slow or stuck browser fills
/// only its own queue: the producers (the twin's topic callbacks) never wait on it.
///
/// Policy (in the spirit of foxglove_bridge's bounded per-client send buffer, plus coalescing):
/// - A keyed frame (a coverage tile, a robot state, a source, a mission's status) replaces a queued
///   frame of the same channel and key in place: the client gets the newest state once, at the
///   older frame's place (counted as coalesced). A status is a whole snapshot of the mission, so
///   the newest supersedes one not yet sent: a client that keeps up gets every status the twin
///   sent more than a send apart (--client-batch-ms), one that falls behind gets the newest.
/// - When the queued bytes exceed max_bytes, the oldest droppable frames go, tiles first, then
///   robot states, then sources (counted per class). Status and control frames are never dropped.
/// - When status and control frames alone exceed max_bytes, Push reports kOverflow: the client
///   cannot keep up with even the mission status and should be disconnected.
///
/// Thread-safe: any number of producers, one consumer (the client's sender thread).

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

namespace swarmtwin::gateway {

/// What a frame carries, in the order frames are given up under pressure.
enum class FrameClass : int { kTile = 0, kRobot = 1, kSource = 2, kStatus = 3, kControl = 4 };
inline constexpr std::size_t kFrameClassCount = 5;
/// "tile", "robot", "source", "status", "control" (metric labels).
const char* FrameClassName(FrameClass c);

struct OutFrame {
  FrameClass frame_class{FrameClass::kControl};
  /// Foxglove channel id of a message frame (ignored for control frames).
  std::uint32_t channel{0};
  /// tile_id, robot_id, source_id or mission_id: keyed frames with equal (channel, key) coalesce.
  std::uint64_t key{0};
  /// Log time of a message frame, ns since the Unix epoch.
  std::uint64_t time_ns{0};
  /// The message's JSON text (message frames), or a whole protocol message (control frames).
  std::shared_ptr<const std::string> payload;
  /// A control frame that is a binary protocol message (opcode first), not a JSON text.
  bool binary{false};
};

struct SendQueueCounters {
  std::uint64_t pushed{0};
  std::uint64_t coalesced{0};
  std::array<std::uint64_t, kFrameClassCount> dropped{};  ///< indexed by FrameClass
};

class SendQueue {
 public:
  enum class PushResult { kQueued, kCoalesced, kOverflow };

  /// @throws swarmtwin::Error (kInvalidArgument) if max_bytes is 0.
  explicit SendQueue(std::size_t max_bytes);

  /// Queues frame under the policy above. After Close(), frames are discarded (kQueued).
  PushResult Push(OutFrame frame);
  /// Waits up to timeout for a frame; std::nullopt if none came or the queue is closed.
  std::optional<OutFrame> Pop(std::chrono::milliseconds timeout);
  /// Wakes the consumer; later pushes are discarded and Pop returns std::nullopt.
  void Close();

  std::size_t bytes() const;
  std::size_t size() const;
  SendQueueCounters counters() const;
  std::size_t max_bytes() const { return max_bytes_; }

 private:
  static bool Keyed(FrameClass c) { return c <= FrameClass::kStatus; }
  static std::size_t Cost(const OutFrame& f) { return (f.payload ? f.payload->size() : 0) + 32; }
  void EraseLocked(std::list<OutFrame>::iterator it);

  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::list<OutFrame> frames_;  // oldest first; guarded by mutex_
  // (channel, key) -> the queued keyed frame; guarded by mutex_.
  std::map<std::pair<std::uint32_t, std::uint64_t>, std::list<OutFrame>::iterator> by_key_;
  std::size_t bytes_{0};
  bool closed_{false};
  SendQueueCounters counters_;
};

}  // namespace swarmtwin::gateway
