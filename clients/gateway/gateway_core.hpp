#pragma once
/// The gateway's middleware-free core: it caches what the twin published (latest status, robot
/// states, sources, coverage tiles, a coverage-vs-time history), fans it out to Foxglove WebSocket
/// sessions through their bounded send queues, and answers HTTP requests (the page, REST reads,
/// commands, /metrics). It speaks HTTP and the Foxglove WebSocket protocol in plain data (no
/// socket, no DDS): the civetweb server (web_server.hpp) and the DDS adapter (dds_adapter.hpp) are
/// thin layers around it, and unit tests drive it directly.
///
/// Threads: On*() are called from the twin's topic callbacks (middleware threads; they never
/// wait: they lock mutex_ briefly and push into queues that never block); HandleHttp and the
/// session calls from civetweb's worker threads. mutex_ guards the cache, the history and the
/// session list; each Session guards its own subscriptions; TwinPort calls run without mutex_.

#include "clients/gateway/channels.hpp"
#include "clients/gateway/foxglove_scene.hpp"
#include "clients/gateway/operations_view.hpp"
#include "clients/gateway/send_queue.hpp"

#include <nlohmann/json.hpp>
#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin::gateway {

class TelemetryApi;     // telemetry_api.hpp: Open MCT's historical telemetry (/api/telemetry)
class TelemetrySource;

/// What the core asks of the twin. Every call may block (a DDS query) and may throw
/// swarmtwin::Error: kTimeout when no twin answered, kInvalidArgument .. kInternal as the twin's
/// refusal (TwinRefused in the adapter maps to the twin's own code).
class TwinPort {
 public:
  virtual ~TwinPort() = default;
  /// `swarmtwin status --json`.
  virtual nlohmann::json Status() = 0;
  /// `swarmtwin robots --json`.
  virtual nlohmann::json Robots() = 0;
  /// `swarmtwin sources --json`.
  virtual nlohmann::json Sources() = 0;
  /// The OctoMap .ot bytes of MAP_EXPORT.
  virtual std::string MapExport() = 0;
  /// Applies "pause", "resume" or "abort"; returns the status after it (status --json shape).
  virtual nlohmann::json Command(const std::string& kind) = 0;
  /// Matched remote endpoints per local reader/writer: {"topic", "endpoint", count}.
  struct Matched {
    std::string topic;
    std::string endpoint;  ///< "reader" or "writer" (ours)
    int count{0};
  };
  virtual std::vector<Matched> MatchedEndpoints() = 0;
  /// Acknowledges ("ack"), shelves or unshelves alarm `alarm_id` as `user`; returns the alarm after
  /// it (ToJson(msg::Alarm)). @throws swarmtwin::Error (kNotFound) for an alarm not listed.
  virtual nlohmann::json AlarmAction(std::uint64_t alarm_id, const std::string& action, const std::string& user) = 0;
};

/// The mission's recording as a timeline, when the gateway has one (--history: the recording a
/// live mission is writing; --recording: a recording served alone). Calls may read the file (a
/// growing recording is re-indexed) and may throw swarmtwin::Error (kInvalidArgument for a damaged
/// file, naming it).
class TimelinePort {
 public:
  virtual ~TimelinePort() = default;
  /// {"recording": true, "file", "live", "mission_id", "scenario", "complete", "start_s", "end_s", "start_ns",
  /// "end_ns" (decimal strings), "messages", "error"}: "live" if a live twin is served beside it.
  virtual nlohmann::json Range() = 0;
  /// The picture at mission time t_s (RecordingIndex::Picture) with "time_s" and "place"; with
  /// `since` (the "place" of an earlier picture, not after this one) only what changed since;
  /// without it also "chart" (RecordingIndex::Chart).
  virtual nlohmann::json At(double t_s, std::optional<std::int64_t> since) = 0;
};

/// The Foxglove protocol's playback control (foxglove.sdk.v1, capability "playbackControl"): one
/// shared playback clock for every client, in log time (ns since the Unix epoch).
struct PlaybackState {
  enum class Status : std::uint8_t { kPlaying = 0, kPaused = 1, kBuffering = 2, kEnded = 3 };
  Status status{Status::kPaused};
  std::uint64_t current_ns{0};
  float speed{1.0f};
  bool did_seek{false};
  std::string request_id;  ///< of the request it answers ("" for a change of the server's own)
};
struct PlaybackRequest {
  bool play{false};  ///< play, else pause
  float speed{1.0f};
  std::optional<std::uint64_t> seek_ns;
  std::string request_id;
};
/// The binary PLAYBACK_STATE frame (opcode 5) and TIME frame (opcode 2).
std::string PlaybackStateFrame(const PlaybackState& state);
std::string TimeFrame(std::uint64_t time_ns);
/// Parses a client's PLAYBACK_CONTROL_REQUEST (opcode 3; bytes include the opcode).
/// @throws swarmtwin::Error (kInvalidArgument) naming what is wrong: the length, the command byte,
/// the speed (finite, 0 < speed <= 1000), the request id's length or UTF-8.
PlaybackRequest ParsePlaybackRequest(std::string_view bytes);

/// A SERVICE_CALL_REQUEST (client opcode 2): service id, call id, encoding, payload.
struct ServiceCallRequest {
  std::uint32_t service_id{0};
  std::uint32_t call_id{0};
  std::string encoding;
  std::string payload;
};
/// @throws swarmtwin::Error (kInvalidArgument) naming what is wrong for a message too short, an
/// encoding length past the end, or an encoding other than "json".
ServiceCallRequest ParseServiceCallRequest(std::string_view bytes);
/// The binary SERVICE_CALL_RESPONSE frame (server opcode 3) with a JSON payload.
std::string ServiceCallResponseFrame(std::uint32_t service_id, std::uint32_t call_id, const std::string& payload);

/// What the core asks of a recording's playback (only a gateway serving --recording has one).
/// Control calls back into the core (BroadcastPlaybackState, ResetPicture, On*): the core calls
/// it without its lock.
class PlaybackPort {
 public:
  virtual ~PlaybackPort() = default;
  /// The data range, log time ns (serverInfo's dataStartTime and dataEndTime).
  virtual std::pair<std::uint64_t, std::uint64_t> TimeRange() = 0;
  /// Applies a request (seek first, then speed, then play or pause), broadcasts the state it
  /// reached (with the request's id) and, after a seek, the picture at the new time; returns the
  /// state.
  virtual PlaybackState Control(const PlaybackRequest& request) = 0;
};

struct HttpRequest {
  std::string method;                          ///< "GET", "POST", ...
  std::string path;                            ///< URL path, decoded, without the query
  std::string query;                           ///< the query string, undecoded ("t=12.5&since=3")
  std::map<std::string, std::string> headers;  ///< lower-case names
  std::string body;
  std::string Header(const std::string& lower_name) const;
};

struct HttpResponse {
  int status{200};
  std::string content_type{"application/json"};
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

struct GatewayOptions {
  /// The page's own files (index.html, *.js, *.css): clients/dashboard.
  std::string dashboard_dir;
  /// The Open MCT plugin's files (index.html, *.js), served at /openmct/: clients/openmct.
  std::string openmct_dir;
  /// The npm packages the pages import (three, uplot, @foxglove/ws-protocol, eventemitter3, openmct).
  std::string node_modules_dir;
  /// The operator token commands need (Authorization: Bearer <token>); never empty.
  std::string operator_token;
  /// Origins besides the gateway's own (http://<Host>) that may open a WebSocket or POST a
  /// command, e.g. "https://app.foxglove.dev". A request without an Origin header (a native
  /// client: Foxglove desktop, node, curl) is not a browser page and passes.
  std::vector<std::string> allowed_origins;
  /// Per-client send queue bound, bytes (foxglove_bridge's default is 10 MB).
  std::size_t client_queue_bytes{4u << 20};
  /// Client text messages larger than this are refused (and the connection closed).
  std::size_t max_client_message_bytes{64u << 10};
  /// The swarmtwin/robot/states channel carries every robot's latest state at most this often
  /// (and only when one changed): the page's robots at a screen's rate, one frame for all.
  std::chrono::milliseconds robot_states_period{500};
  /// What /api/scene serves (scene.hpp): surface geometry, obstacles, colour map.
  nlohmann::json scene = nlohmann::json::object();
  /// {"SceneUpdate": schema, "Grid": schema} from @foxglove/schemas; null: no such channels.
  nlohmann::json foxglove_schemas;
  /// The surface embedding for the SceneUpdate channel (empty: the plane (u, v, 0)).
  PointAtFn point_at;
  std::string server_name{"swarmtwin-gateway"};
  /// The page's timeline (null: none); must outlive the core.
  TimelinePort* timeline{nullptr};
  /// Foxglove's playback control (null: none); must outlive the core.
  PlaybackPort* playback{nullptr};
  /// The recording's points for /api/telemetry (null: none); must outlive the core.
  TelemetrySource* telemetry{nullptr};
};

/// One WebSocket client. Created by GatewayCore::OpenSession; the web server's sender thread
/// drains queue() and writes each frame with the session's subscription ids.
class Session {
 public:
  Session(std::uint64_t id, std::size_t queue_bytes, bool sdk = false) : id_(id), sdk_(sdk), queue_(queue_bytes) {}
  std::uint64_t id() const { return id_; }
  /// True for a client that chose the foxglove.sdk.v1 subprotocol (it may get playback frames).
  bool sdk() const { return sdk_; }
  SendQueue& queue() { return queue_; }
  /// The subscription ids this client holds on channel (usually zero or one).
  std::vector<std::uint32_t> SubscriptionsFor(std::uint32_t channel) const;
  bool Subscribed(std::uint32_t channel) const { return !SubscriptionsFor(channel).empty(); }
  /// Set once a push overflowed: the web server closes the connection.
  bool overflowed() const { return overflowed_; }

 private:
  friend class GatewayCore;
  const std::uint64_t id_;
  const bool sdk_;
  SendQueue queue_;
  mutable std::mutex mutex_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel; guarded
  std::atomic<bool> overflowed_{false};
};

/// The binary MESSAGE_DATA frame of the protocol: opcode 0x01, subscription id (u32 LE), log time
/// (u64 LE, ns), then the payload.
std::string MessageDataFrame(std::uint32_t subscription_id, std::uint64_t time_ns, std::string_view payload);

/// 64 hex digits from the operating system's random source (a secret: deliberately not seeded).
std::string GenerateToken();

class GatewayCore {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) for an empty operator token or a zero queue bound.
  GatewayCore(GatewayOptions options, TwinPort& twin);
  ~GatewayCore();
  GatewayCore(const GatewayCore&) = delete;
  GatewayCore& operator=(const GatewayCore&) = delete;

  // --- from the twin (any thread) ---
  // time_ns: the sample's source timestamp (ns since the Unix epoch; 0: now). It becomes the
  // message's log time on the WebSocket, so a client measures twin-write-to-frame latency.
  void OnStatus(const nlohmann::json& status, std::uint64_t time_ns = 0);
  void OnRobot(std::uint32_t robot_id, nlohmann::json robot, std::uint64_t time_ns = 0);
  /// The twin's LOST flags (from a ROBOTS query): robots whose flag changed are re-sent.
  void OnRobotsLost(const std::map<std::uint32_t, bool>& lost);
  void OnSource(std::uint32_t source_id, const nlohmann::json& source, std::uint64_t time_ns = 0);
  void OnTile(const TileData& tile, std::uint64_t time_ns = 0);
  /// The twin's events and alarms (OperationsView).
  void OnEvent(nlohmann::json event) { ops_.OnEvent(std::move(event)); }
  void OnAlarms(std::uint16_t shard, nlohmann::json alarms, std::uint64_t suppressed) {
    ops_.OnAlarms(shard, std::move(alarms), suppressed);
  }
  void OnCommandProgress(nlohmann::json progress) { ops_.OnCommandProgress(std::move(progress)); }
  /// Forgets the cached picture (status, robots, sources, tiles, history): a playback seeked.
  void ResetPicture();
  /// Queues a PLAYBACK_STATE frame for every foxglove.sdk.v1 client (never dropped).
  void BroadcastPlaybackState(const PlaybackState& state);
  /// Queues a TIME frame for every client (the playback clock; never dropped).
  void BroadcastTime(std::uint64_t time_ns);

  // --- HTTP (civetweb worker threads) ---
  HttpResponse HandleHttp(const HttpRequest& request);

  // --- WebSocket (civetweb worker threads) ---
  /// Whether an upgrade request may open a session: an Origin (if any) that is the gateway's own
  /// or allowed, and a subprotocol the gateway speaks. On refusal *why says which, and it is counted.
  bool AcceptWebSocket(const HttpRequest& upgrade, std::string* why);
  /// A new session with serverInfo and advertise queued; `subprotocol` is the one the client chose.
  std::shared_ptr<Session> OpenSession(std::string_view subprotocol = "foxglove.websocket.v1");
  /// Handles one client text message (subscribe, unsubscribe). Bad input is answered with a
  /// status message and counted. Returns false if the connection should close.
  bool HandleClientText(Session& session, std::string_view text);
  /// Binary client messages: a SERVICE_CALL_REQUEST for a live mission (CallService); a
  /// PLAYBACK_CONTROL_REQUEST of a foxglove.sdk.v1 client when the gateway plays a recording (its
  /// answer, the PLAYBACK_STATE, goes to every such client); anything else is refused (no
  /// clientPublish), answered and counted. Returns false if the connection should close.
  bool HandleClientBinary(Session& session, std::string_view bytes);
  /// A mission command as a Foxglove service call: the token in the request, the twin's answer
  /// (or a serviceCallFailure naming why) to this session only. Blocks for the twin's reply.
  void CallService(Session& session, std::string_view bytes);
  void CloseSession(Session& session);
  /// A frame went out to a client (counted for /metrics).
  void CountSent(std::size_t frames) { frames_sent_->Increment(static_cast<double>(frames)); }

  /// The /metrics exposition (queries the twin's status; without a twin, swarmtwin_twin_up 0).
  std::string MetricsText();
  std::size_t session_count() const;
  const GatewayOptions& options() const { return options_; }

  /// Subprotocols offered to civetweb, in preference order.
  static const std::vector<std::string>& Subprotocols();

 private:
  struct HistoryPoint {
    double elapsed_s;
    double coverage_fraction;
    std::uint64_t sources_confirmed;
  };

  /// Queues payload for every subscriber of channel; time_ns 0: now.
  void Publish(ChannelId channel, std::uint64_t key, std::shared_ptr<const std::string> payload,
               std::uint64_t time_ns = 0, std::optional<FrameClass> frame_class = std::nullopt);
  void PushSnapshotLocked(Session& session, ChannelId channel);
  /// Publishes the robot/states message if a robot changed and the period has passed since the
  /// last one (or `force`), and someone subscribes. Called on every message from the twin: they
  /// are its clock (the 1 s LOST poll ticks it when no robot state comes).
  void PublishRobotStatesLocked(std::uint64_t now_ns);
  std::shared_ptr<const std::string> RobotStatesTextLocked() const;
  std::optional<Channel> ChannelById(std::uint32_t id) const;
  bool AnySubscribedLocked(ChannelId channel) const;
  std::shared_ptr<const std::string> GridTextLocked(std::uint64_t time_ns) const;
  void PushControl(Session& session, const nlohmann::json& message);
  void RefuseMessage(Session& session, const std::string& reason, const std::string& message);
  bool OriginAllowed(const HttpRequest& request) const;
  void AppendHistoryLocked(const nlohmann::json& status);

  HttpResponse Api(const HttpRequest& request);
  HttpResponse Command(const HttpRequest& request, const std::string& kind);
  HttpResponse Timeline(const HttpRequest& request);
  HttpResponse Events(const HttpRequest& request);
  HttpResponse AlarmAction(const HttpRequest& request);
  /// Whether the request carries the operator token (and an allowed origin); if not, the refusal.
  std::optional<HttpResponse> RefuseUnauthorized(const HttpRequest& request, const std::function<void(const char*)>& count,
                                                 const std::string& what);
  HttpResponse StaticFile(const std::string& path);
  template <typename F>
  auto Timed(const std::string& query, F&& call);

  GatewayOptions options_;
  TwinPort& twin_;
  std::vector<Channel> channels_;  // the four, plus scene and grid when their schemas were given
  SceneStyle style_;

  prometheus::Registry registry_;
  prometheus::Family<prometheus::Histogram>* query_seconds_;
  prometheus::Gauge* clients_;
  prometheus::Counter* connections_;
  prometheus::Family<prometheus::Counter>* refused_;
  prometheus::Counter* frames_sent_;
  prometheus::Counter* slow_disconnects_;
  prometheus::Family<prometheus::Counter>* bad_messages_;
  prometheus::Family<prometheus::Counter>* http_requests_;
  prometheus::Family<prometheus::Counter>* commands_;
  prometheus::Family<prometheus::Counter>* twin_messages_;

  mutable std::mutex mutex_;
  std::uint64_t next_session_{1};
  std::vector<std::shared_ptr<Session>> sessions_;
  std::shared_ptr<const std::string> status_;                       // latest status JSON text
  std::uint64_t status_time_ns_{0};
  std::optional<nlohmann::json> status_json_;
  std::map<std::uint32_t, nlohmann::json> robots_;                  // robot_id -> state (with lost)
  std::map<std::uint32_t, std::shared_ptr<const std::string>> robot_text_;
  std::map<std::uint32_t, std::uint64_t> robot_seen_ns_;           // when its last state arrived
  bool robot_states_dirty_{false};                                  // a robot changed since the last robot/states
  std::uint64_t robot_states_ns_{0};                                // when the last robot/states went out
  std::map<std::uint32_t, std::shared_ptr<const std::string>> sources_;
  std::map<std::uint32_t, nlohmann::json> source_json_;
  std::map<std::uint32_t, std::shared_ptr<const std::string>> tiles_;
  std::map<std::uint32_t, std::uint64_t> tile_versions_;
  std::map<std::uint32_t, TileData> tile_data_;                     // for the grid and scene channels
  std::vector<HistoryPoint> history_;
  std::uint32_t history_mission_{0};
  SendQueueCounters closed_sessions_;  // queue counters of sessions already closed
  OperationsView ops_;
  std::unique_ptr<TelemetryApi> telemetry_;  // after registry_, which it registers in
};

}  // namespace swarmtwin::gateway
