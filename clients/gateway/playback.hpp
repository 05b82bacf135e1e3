#pragma once
/// The gateway over a mission's recording (recording_index.hpp):
/// - RecordingTimeline: the page's timeline (/api/timeline, /api/at). Each page scrubs on its
///   own: a picture is a stateless read, so one screen going back in time moves no other.
/// - RecordingPlayback (swarmtwin-gateway --recording FILE): the twin the core serves is the
///   recording played back on one shared clock, which Foxglove's timeline drives through the
///   protocol's playback control (foxglove.sdk.v1): seek, play, pause, speed. The clock is the
///   recording's log time (the recorder's receive time, ns since the Unix epoch): messages go out
///   with their recorded log time, and TIME frames carry the clock. A seek forgets the core's
///   picture and sends the picture at the new time; playing sends what the recording holds
///   between two ticks of the clock. Commands are refused (no twin to command) and so is the map
///   export (no map: `swarmtwin map export --recording FILE --at T` rebuilds it).
///
/// Threads: RecordingPlayback runs one thread of its own (the clock, every kTick); Control and the
/// TwinPort calls come from the web server's threads. Lock order: the playback's mutex, then the
/// index's, then the core's (the core never calls the playback under its own).

#include "clients/gateway/gateway_core.hpp"
#include "clients/gateway/recording_index.hpp"
#include "clients/gateway/telemetry_api.hpp"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace swarmtwin::gateway {

/// Also Open MCT's historical telemetry (/api/telemetry): the statuses' and robot states' points
/// by log time.
class RecordingTimeline final : public TimelinePort, public TelemetrySource {
 public:
  /// `live`: a live twin is served beside the recording (--history). The index must outlive this.
  RecordingTimeline(RecordingIndex& index, bool live) : index_(index), live_(live) {}
  nlohmann::json Range() override;
  nlohmann::json At(double t_s, std::optional<std::int64_t> since) override;
  std::size_t Points(const TelemetryKey& key, std::uint64_t start_ns, std::uint64_t end_ns, std::size_t max,
                     std::vector<TelemetryPoint>* out) override;
  std::optional<TelemetryPoint> Latest(const TelemetryKey& key, std::uint64_t end_ns) override;

 private:
  /// Re-indexes a growing recording at most once a second. A failure (the file not there yet, a
  /// damaged chunk) keeps what the index has; Range() names it as "error".
  void MaybeRefresh();

  RecordingIndex& index_;
  const bool live_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point refreshed_{};
  std::string error_;  // why the last refresh failed ("" if it did not); guarded by mutex_
};

class RecordingPlayback final : public TwinPort, public PlaybackPort {
 public:
  /// The clock's period: how often playing sends what it passed, and a TIME frame.
  static constexpr std::chrono::milliseconds kTick{50};

  /// Paused at the recording's start. The index must outlive this.
  explicit RecordingPlayback(RecordingIndex& index);
  ~RecordingPlayback() override;
  RecordingPlayback(const RecordingPlayback&) = delete;
  RecordingPlayback& operator=(const RecordingPlayback&) = delete;

  /// Sends the picture at the clock to core and starts the clock's thread. core must outlive
  /// Detach().
  void Attach(GatewayCore& core);
  /// Stops the thread. Idempotent; the destructor calls it.
  void Detach();

  // PlaybackPort
  std::pair<std::uint64_t, std::uint64_t> TimeRange() override;
  PlaybackState Control(const PlaybackRequest& request) override;
  PlaybackState State();

  // TwinPort: the recording at the clock.
  nlohmann::json Status() override;
  nlohmann::json Robots() override;
  nlohmann::json Sources() override;
  /// @throws swarmtwin::Error (kNotFound): a recording holds no map.
  std::string MapExport() override;
  /// @throws swarmtwin::Error (kInvalidArgument): there is no twin to command.
  nlohmann::json Command(const std::string& kind) override;
  std::vector<Matched> MatchedEndpoints() override { return {}; }
  /// @throws swarmtwin::Error (kInvalidArgument): a recording's alarms are history.
  nlohmann::json AlarmAction(std::uint64_t alarm_id, const std::string& action, const std::string& user) override;

 private:
  void Run();
  /// Sets the clock to t_ns and sends the picture there. Needs mutex_.
  void SeekLocked(std::uint64_t t_ns);
  /// Sends the messages after place_ up to the clock. Needs mutex_.
  void AdvanceLocked();
  PlaybackState StateLocked(bool did_seek, const std::string& request_id) const;
  void Send(const IndexedMessage& m);
  /// The picture at the clock: {"status", "robots", "sources", ...}.
  nlohmann::json PictureNow();

  RecordingIndex& index_;
  GatewayCore* core_{nullptr};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_{false};
  bool playing_{false};
  float speed_{1.0f};
  std::uint64_t clock_ns_{0};
  std::ptrdiff_t place_{-1};  // the last message sent
  PlaybackState::Status last_status_{PlaybackState::Status::kPaused};
  std::thread thread_;
};

}  // namespace swarmtwin::gateway
