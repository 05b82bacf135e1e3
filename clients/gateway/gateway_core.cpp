#include "clients/gateway/gateway_core.hpp"

#include "clients/gateway/telemetry_api.hpp"

#include "services/common/error.hpp"

#include <prometheus/metric_family.h>
#include <prometheus/text_serializer.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The history keeps at most this many points; when full, every other point goes (the chart
// keeps its shape over a mission of any length).
constexpr std::size_t kMaxHistoryPoints = 4096;
// The npm folders the page may load from, below node_modules (nothing else there is served).
const std::vector<std::string> kVendorPrefixes{"three/build/", "three/examples/jsm/", "uplot/dist/",
                                               "@foxglove/ws-protocol/dist/esm/src/", "eventemitter3/",
                                               "openmct/dist/"};

std::uint64_t NowNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

// Client bytes reach these texts (a path, a JSON parser's error that quotes the input): invalid
// UTF-8 is replaced with U+FFFD instead of throwing type_error 316 out of the handler.
std::string Dump(const json& value) { return value.dump(-1, ' ', false, json::error_handler_t::replace); }

std::shared_ptr<const std::string> Text(const json& value) {
  return std::make_shared<const std::string>(Dump(value));
}

HttpResponse JsonResponse(int status, const json& body) {
  return {.status = status, .content_type = "application/json", .body = Dump(body) + "\n"};
}

HttpResponse ErrorResponse(int status, const std::string& message) {
  return JsonResponse(status, {{"error", message}});
}

std::string ContentType(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".jpg") return "image/jpeg";
  if (ext == ".woff") return "font/woff";  // Open MCT's symbol font
  if (ext == ".ttf") return "font/ttf";
  if (ext == ".json" || ext == ".map") return "application/json";
  return "";
}

// A relative URL path that names a file below a root: no empty, "." or ".." segment, no hidden
// file, and only characters file names here use.
bool SafeRelativePath(const std::string& path) {
  if (path.empty() || path.size() > 512) return false;
  std::stringstream segments(path);
  std::string segment;
  while (std::getline(segments, segment, '/')) {
    if (segment.empty() || segment[0] == '.') return false;
    for (const char c : segment) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '_' || c == '-' || c == '@';
      if (!ok) return false;
    }
  }
  return path.back() != '/';
}

bool ConstantTimeEqual(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

int HttpStatusFor(const Error& e) {
  switch (e.code()) {
    case ErrorCode::kTimeout: return 504;          // no twin answered
    case ErrorCode::kInvalidArgument: return 409;  // the twin refused (e.g. resume when not paused)
    case ErrorCode::kNotFound: return 404;
    default: return 502;
  }
}

std::string Trim(std::string s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

prometheus::MetricFamily Family(const std::string& name, const std::string& help, prometheus::MetricType type) {
  prometheus::MetricFamily f;
  f.name = name;
  f.help = help;
  f.type = type;
  return f;
}

void AddSample(prometheus::MetricFamily& f, double value, std::vector<prometheus::ClientMetric::Label> labels = {}) {
  prometheus::ClientMetric m;
  m.label = std::move(labels);
  if (f.type == prometheus::MetricType::Counter) {
    m.counter.value = value;
  } else {
    m.gauge.value = value;
  }
  f.metric.push_back(std::move(m));
}

double Num(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
}
}  // namespace

std::string HttpRequest::Header(const std::string& lower_name) const {
  const auto it = headers.find(lower_name);
  return it == headers.end() ? std::string() : it->second;
}

std::vector<std::uint32_t> Session::SubscriptionsFor(std::uint32_t channel) const {
  std::lock_guard lock(mutex_);
  std::vector<std::uint32_t> out;
  for (const auto& [sub, ch] : subscriptions_) {
    if (ch == channel) out.push_back(sub);
  }
  return out;
}

std::string MessageDataFrame(std::uint32_t subscription_id, std::uint64_t time_ns, std::string_view payload) {
  std::string frame(1 + 4 + 8, '\0');
  frame[0] = 0x01;
  for (int i = 0; i < 4; ++i) frame[1 + i] = static_cast<char>((subscription_id >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) frame[5 + i] = static_cast<char>((time_ns >> (8 * i)) & 0xff);
  frame.append(payload);
  return frame;
}

namespace {
void PutLe(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}
std::uint64_t GetLe(std::string_view in, std::size_t at, int bytes) {
  std::uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) value |= std::uint64_t{static_cast<unsigned char>(in[at + i])} << (8 * i);
  return value;
}
}  // namespace

std::string PlaybackStateFrame(const PlaybackState& state) {
  std::string frame(1, '\x05');
  frame.push_back(static_cast<char>(state.status));
  PutLe(frame, state.current_ns, 8);
  std::uint32_t speed_bits = 0;
  std::memcpy(&speed_bits, &state.speed, sizeof speed_bits);
  PutLe(frame, speed_bits, 4);
  frame.push_back(state.did_seek ? 1 : 0);
  PutLe(frame, state.request_id.size(), 4);
  frame += state.request_id;
  return frame;
}

std::string TimeFrame(std::uint64_t time_ns) {
  std::string frame(1, '\x02');
  PutLe(frame, time_ns, 8);
  return frame;
}

PlaybackRequest ParsePlaybackRequest(std::string_view bytes) {
  // opcode, command u8, speed f32, had_seek u8, seek_time u64, request_id_len u32, request_id.
  constexpr std::size_t kFixed = 1 + 1 + 4 + 1 + 8 + 4;
  const std::string where = "playback control request: ";
  if (bytes.size() < kFixed || bytes[0] != '\x03') {
    ThrowInvalidArgument(where + std::to_string(bytes.size()) + " bytes; expected opcode 0x03 and at least " +
                         std::to_string(kFixed));
  }
  const auto command = static_cast<unsigned char>(bytes[1]);
  if (command > 1) ThrowInvalidArgument(where + "command " + std::to_string(command) + "; expected 0 (play) or 1 (pause)");
  const auto speed_bits = static_cast<std::uint32_t>(GetLe(bytes, 2, 4));
  float speed = 0;
  std::memcpy(&speed, &speed_bits, sizeof speed);
  if (!std::isfinite(speed) || speed <= 0.0f || speed > 1000.0f) {
    ThrowInvalidArgument(where + "speed " + std::to_string(speed) + "; expected 0 < speed <= 1000");
  }
  PlaybackRequest request{.play = command == 0, .speed = speed};
  if (bytes[6] != 0) request.seek_ns = GetLe(bytes, 7, 8);
  const std::uint64_t id_length = GetLe(bytes, 15, 4);
  if (id_length != bytes.size() - kFixed) {
    ThrowInvalidArgument(where + "request id of " + std::to_string(id_length) + " bytes with " +
                         std::to_string(bytes.size() - kFixed) + " left; expected them equal");
  }
  request.request_id = std::string(bytes.substr(kFixed));
  try {
    (void)json(request.request_id).dump();  // strict: throws on invalid UTF-8
  } catch (const json::type_error&) {
    ThrowInvalidArgument(where + "the request id is not UTF-8");
  }
  return request;
}

ServiceCallRequest ParseServiceCallRequest(std::string_view bytes) {
  // opcode, service id u32, call id u32, encoding length u32, encoding, payload.
  constexpr std::size_t kFixed = 1 + 4 + 4 + 4;
  const std::string where = "service call request: ";
  if (bytes.size() < kFixed || bytes[0] != '\x02') {
    ThrowInvalidArgument(where + std::to_string(bytes.size()) + " bytes; expected opcode 0x02 and at least " +
                         std::to_string(kFixed));
  }
  ServiceCallRequest request{.service_id = static_cast<std::uint32_t>(GetLe(bytes, 1, 4)),
                             .call_id = static_cast<std::uint32_t>(GetLe(bytes, 5, 4))};
  const std::uint64_t encoding_length = GetLe(bytes, 9, 4);
  if (encoding_length > bytes.size() - kFixed) {
    ThrowInvalidArgument(where + "an encoding of " + std::to_string(encoding_length) + " bytes with " +
                         std::to_string(bytes.size() - kFixed) + " left; expected it within the message");
  }
  request.encoding = std::string(bytes.substr(kFixed, encoding_length));
  if (request.encoding != "json") {
    ThrowInvalidArgument(where + "encoding \"" + request.encoding.substr(0, 16) + "\"; expected \"json\"");
  }
  request.payload = std::string(bytes.substr(kFixed + encoding_length));
  return request;
}

std::string ServiceCallResponseFrame(std::uint32_t service_id, std::uint32_t call_id, const std::string& payload) {
  std::string frame(1, '\x03');
  PutLe(frame, service_id, 4);
  PutLe(frame, call_id, 4);
  PutLe(frame, 4, 4);
  frame += "json";
  frame += payload;
  return frame;
}

std::string GenerateToken() {
  std::ifstream random("/dev/urandom", std::ios::binary);
  unsigned char bytes[32];
  if (!random.read(reinterpret_cast<char*>(bytes), sizeof bytes)) {
    throw Error(ErrorCode::kInternal, "GenerateToken: cannot read 32 bytes from /dev/urandom");
  }
  std::string out;
  char hex[3];
  for (const unsigned char b : bytes) {
    std::snprintf(hex, sizeof hex, "%02x", b);
    out += hex;
  }
  return out;
}

const std::vector<std::string>& GatewayCore::Subprotocols() {
  static const std::vector<std::string> protocols{"foxglove.websocket.v1", "foxglove.sdk.v1"};
  return protocols;
}

GatewayCore::GatewayCore(GatewayOptions options, TwinPort& twin) : options_(std::move(options)), twin_(twin) {
  if (options_.operator_token.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "GatewayCore: empty operator token; expected at least one character");
  }
  if (options_.client_queue_bytes == 0) {
    throw Error(ErrorCode::kInvalidArgument, "GatewayCore: client_queue_bytes 0; expected at least 1");
  }
  channels_ = Channels();
  if (!options_.foxglove_schemas.is_null()) {
    for (auto& c : FoxgloveChannels(options_.foxglove_schemas)) channels_.push_back(std::move(c));
  }
  style_.point_at = options_.point_at;
  if (options_.scene.contains("colour_map")) {
    for (const auto& hex : options_.scene["colour_map"]["levels"]) {
      const unsigned n = static_cast<unsigned>(std::stoul(hex.get<std::string>().substr(1), nullptr, 16));
      style_.level_rgb.push_back({((n >> 16) & 255) / 255.0, ((n >> 8) & 255) / 255.0, (n & 255) / 255.0});
    }
  }
  using prometheus::BuildCounter;
  query_seconds_ = &prometheus::BuildHistogram()
                        .Name("swarmtwin_gateway_query_duration_seconds")
                        .Help("Time from the gateway's query to the twin's complete reply, by query kind")
                        .Register(registry_);
  clients_ = &prometheus::BuildGauge()
                  .Name("swarmtwin_gateway_clients")
                  .Help("WebSocket clients connected now")
                  .Register(registry_)
                  .Add({});
  connections_ = &BuildCounter()
                      .Name("swarmtwin_gateway_connections_total")
                      .Help("WebSocket sessions opened")
                      .Register(registry_)
                      .Add({});
  refused_ = &BuildCounter()
                  .Name("swarmtwin_gateway_connections_refused_total")
                  .Help("WebSocket upgrades refused, by reason (origin, subprotocol)")
                  .Register(registry_);
  frames_sent_ = &BuildCounter()
                      .Name("swarmtwin_gateway_frames_sent_total")
                      .Help("WebSocket frames written to clients")
                      .Register(registry_)
                      .Add({});
  slow_disconnects_ = &BuildCounter()
                           .Name("swarmtwin_gateway_slow_client_disconnects_total")
                           .Help("Clients closed because even their status frames overflowed the send queue")
                           .Register(registry_)
                           .Add({});
  bad_messages_ = &BuildCounter()
                       .Name("swarmtwin_gateway_bad_client_messages_total")
                       .Help("Client WebSocket messages refused, by reason")
                       .Register(registry_);
  http_requests_ = &BuildCounter()
                        .Name("swarmtwin_gateway_http_requests_total")
                        .Help("HTTP requests answered, by status code")
                        .Register(registry_);
  commands_ = &BuildCounter()
                   .Name("swarmtwin_gateway_commands_total")
                   .Help("Mission commands received, by command and result")
                   .Register(registry_);
  twin_messages_ = &BuildCounter()
                        .Name("swarmtwin_gateway_twin_messages_total")
                        .Help("Messages received from the twin's topics, by topic")
                        .Register(registry_);
  for (const auto& c : Channels()) twin_messages_->Add({{"topic", c.topic}});
  telemetry_ = std::make_unique<TelemetryApi>(options_.telemetry, registry_);
}

std::optional<Channel> GatewayCore::ChannelById(std::uint32_t id) const {
  for (const auto& c : channels_) {
    if (static_cast<std::uint32_t>(c.id) == id) return c;
  }
  return std::nullopt;
}

bool GatewayCore::AnySubscribedLocked(ChannelId channel) const {
  return std::any_of(sessions_.begin(), sessions_.end(),
                     [&](const auto& s) { return s->Subscribed(static_cast<std::uint32_t>(channel)); });
}

std::shared_ptr<const std::string> GatewayCore::GridTextLocked(std::uint64_t time_ns) const {
  return Text(GridMessage(tile_data_, time_ns != 0 ? time_ns : NowNs()));
  for (const char* reason : {"origin", "subprotocol"}) refused_->Add({{"reason", reason}});
}

GatewayCore::~GatewayCore() = default;

template <typename F>
auto GatewayCore::Timed(const std::string& query, F&& call) {
  auto& histogram = query_seconds_->Add(
      {{"query", query}}, prometheus::Histogram::BucketBoundaries{0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                                  0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0});
  const auto start = Clock::now();
  struct Observe {
    prometheus::Histogram& h;
    Clock::time_point start;
    ~Observe() { h.Observe(std::chrono::duration<double>(Clock::now() - start).count()); }
  } observe{histogram, start};
  return call();
}

// --------------------------------------------------------------------------------------------
// From the twin

namespace {
// Entity keys on the scene channel: one key space per kind, so queued updates coalesce per entity.
constexpr std::uint64_t kTileKey = 1ull << 32, kRobotKey = 2ull << 32, kSourceKey = 3ull << 32;
}  // namespace

void GatewayCore::Publish(ChannelId channel, std::uint64_t key, std::shared_ptr<const std::string> payload,
                          std::uint64_t time_ns, std::optional<FrameClass> frame_class_override) {
  const auto id = static_cast<std::uint32_t>(channel);
  const FrameClass frame_class = frame_class_override ? *frame_class_override : ChannelById(id)->frame_class;
  const std::uint64_t now = time_ns != 0 ? time_ns : NowNs();
  for (const auto& session : sessions_) {
    if (!session->Subscribed(id)) continue;
    const auto result = session->queue_.Push(
        {.frame_class = frame_class, .channel = id, .key = key, .time_ns = now, .payload = payload});
    if (result == SendQueue::PushResult::kOverflow && !session->overflowed_.exchange(true)) {
      slow_disconnects_->Increment();
    }
  }
}

void GatewayCore::AppendHistoryLocked(const json& status) {
  const auto mission = status.value("mission_id", 0u);
  const double t = Num(status, "elapsed_s");
  if (mission != history_mission_ || (!history_.empty() && t < history_.back().elapsed_s)) {
    history_.clear();
    history_mission_ = mission;
  }
  const HistoryPoint point{t, Num(status, "coverage_fraction"),
                           static_cast<std::uint64_t>(Num(status, "sources_confirmed"))};
  if (!history_.empty() && history_.back().elapsed_s == t) {
    history_.back() = point;
    return;
  }
  history_.push_back(point);
  if (history_.size() > kMaxHistoryPoints) {
    std::vector<HistoryPoint> kept;
    for (std::size_t i = 0; i < history_.size(); i += 2) kept.push_back(history_[i]);
    if (kept.back().elapsed_s != history_.back().elapsed_s) kept.push_back(history_.back());
    history_.swap(kept);
  }
}

void GatewayCore::OnStatus(const json& status, std::uint64_t time_ns) {
  auto text = Text(status);
  twin_messages_->Add({{"topic", "swarmtwin/twin/status"}}).Increment();
  if (time_ns == 0) time_ns = NowNs();
  std::lock_guard lock(mutex_);
  status_ = text;
  status_json_ = status;
  status_time_ns_ = time_ns;
  AppendHistoryLocked(status);
  Publish(ChannelId::kStatus, status.value("mission_id", 0u), std::move(text), time_ns);
  PublishRobotStatesLocked(NowNs());
}

std::shared_ptr<const std::string> GatewayCore::RobotStatesTextLocked() const {
  json robots = json::array();
  json seen = json::array();
  for (const auto& [id, robot] : robots_) {
    robots.push_back(robot);
    const auto at = robot_seen_ns_.find(id);
    seen.push_back(at == robot_seen_ns_.end() ? 0 : at->second / 1'000'000);
  }
  return Text({{"robots", std::move(robots)}, {"seen_unix_ms", std::move(seen)}});
}

void GatewayCore::PublishRobotStatesLocked(std::uint64_t now_ns) {
  const auto period = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(options_.robot_states_period).count());
  if (!robot_states_dirty_ || now_ns < robot_states_ns_ + period) return;
  if (!AnySubscribedLocked(ChannelId::kRobotStates)) return;  // encoded only for someone, once for all
  robot_states_dirty_ = false;
  robot_states_ns_ = now_ns;
  Publish(ChannelId::kRobotStates, 0, RobotStatesTextLocked(), now_ns);
}

void GatewayCore::OnRobot(std::uint32_t robot_id, json robot, std::uint64_t time_ns) {
  twin_messages_->Add({{"topic", "swarmtwin/robot/state"}}).Increment();
  std::lock_guard lock(mutex_);
  if (const auto known = robots_.find(robot_id); known != robots_.end()) {
    robot["lost"] = known->second.value("lost", false);
  }
  auto text = Text(robot);
  robots_[robot_id] = std::move(robot);
  robot_text_[robot_id] = text;
  const std::uint64_t now = time_ns != 0 ? time_ns : NowNs();
  robot_seen_ns_[robot_id] = now;
  Publish(ChannelId::kRobots, robot_id, std::move(text), now);
  if (AnySubscribedLocked(ChannelId::kScene)) {
    Publish(ChannelId::kScene, kRobotKey | robot_id, Text(RobotSceneUpdate(robots_[robot_id], style_, now)), now,
            FrameClass::kRobot);
  }
  robot_states_dirty_ = true;
  PublishRobotStatesLocked(NowNs());
}

void GatewayCore::OnRobotsLost(const std::map<std::uint32_t, bool>& lost) {
  std::lock_guard lock(mutex_);
  for (const auto& [id, flag] : lost) {
    const auto it = robots_.find(id);
    if (it == robots_.end() || it->second.value("lost", false) == flag) continue;
    it->second["lost"] = flag;
    robot_states_dirty_ = true;
    auto text = Text(it->second);
    robot_text_[id] = text;
    // The log time stays the time its state arrived: a page's "last seen" must not reset.
    Publish(ChannelId::kRobots, id, std::move(text), robot_seen_ns_[id]);
    if (AnySubscribedLocked(ChannelId::kScene)) {
      Publish(ChannelId::kScene, kRobotKey | id, Text(RobotSceneUpdate(it->second, style_, robot_seen_ns_[id])),
              robot_seen_ns_[id], FrameClass::kRobot);
    }
  }
  PublishRobotStatesLocked(NowNs());
}

void GatewayCore::OnSource(std::uint32_t source_id, const json& source, std::uint64_t time_ns) {
  auto text = Text(source);
  twin_messages_->Add({{"topic", "swarmtwin/twin/source"}}).Increment();
  std::lock_guard lock(mutex_);
  sources_[source_id] = text;
  source_json_[source_id] = source;
  Publish(ChannelId::kSources, source_id, std::move(text), time_ns);
  if (AnySubscribedLocked(ChannelId::kScene)) {
    Publish(ChannelId::kScene, kSourceKey | source_id, Text(SourceSceneUpdate(source, time_ns ? time_ns : NowNs())),
            time_ns, FrameClass::kSource);
  }
}

void GatewayCore::OnTile(const TileData& tile, std::uint64_t time_ns) {
  twin_messages_->Add({{"topic", "swarmtwin/twin/coverage_tile"}}).Increment();
  auto text = Text(ToJson(tile));
  std::lock_guard lock(mutex_);
  // A replayed or reordered older version must not overwrite a newer picture.
  if (const auto known = tile_versions_.find(tile.tile_id);
      known != tile_versions_.end() && known->second > tile.version) {
    return;
  }
  tile_versions_[tile.tile_id] = tile.version;
  tiles_[tile.tile_id] = text;
  tile_data_[tile.tile_id] = tile;
  Publish(ChannelId::kTiles, tile.tile_id, std::move(text), time_ns);
  if (AnySubscribedLocked(ChannelId::kScene)) {
    Publish(ChannelId::kScene, kTileKey | tile.tile_id,
            Text(TileSceneUpdate(tile, style_, time_ns ? time_ns : NowNs())), time_ns, FrameClass::kTile);
  }
  if (AnySubscribedLocked(ChannelId::kGrid)) Publish(ChannelId::kGrid, 0, GridTextLocked(time_ns), time_ns);
}

// --------------------------------------------------------------------------------------------
// WebSocket

bool GatewayCore::OriginAllowed(const HttpRequest& request) const {
  const std::string origin = request.Header("origin");
  if (origin.empty()) return true;
  const std::string host = request.Header("host");
  if (!host.empty() && (origin == "http://" + host || origin == "https://" + host)) return true;
  return std::find(options_.allowed_origins.begin(), options_.allowed_origins.end(), origin) !=
         options_.allowed_origins.end();
}

bool GatewayCore::AcceptWebSocket(const HttpRequest& upgrade, std::string* why) {
  if (!OriginAllowed(upgrade)) {
    refused_->Add({{"reason", "origin"}}).Increment();
    if (why) {
      *why = "origin " + upgrade.Header("origin") + " is not this gateway's (http://" + upgrade.Header("host") +
             ") nor one allowed by --allow-origin";
    }
    return false;
  }
  std::stringstream offered(upgrade.Header("sec-websocket-protocol"));
  std::string protocol;
  while (std::getline(offered, protocol, ',')) {
    protocol = Trim(protocol);
    for (const auto& ours : Subprotocols()) {
      if (protocol == ours) return true;
    }
  }
  refused_->Add({{"reason", "subprotocol"}}).Increment();
  if (why) {
    *why = "subprotocol \"" + upgrade.Header("sec-websocket-protocol") +
           "\" offered; expected foxglove.websocket.v1 or foxglove.sdk.v1";
  }
  return false;
}

void GatewayCore::PushControl(Session& session, const json& message) {
  session.queue_.Push({.frame_class = FrameClass::kControl, .payload = Text(message)});
}

std::shared_ptr<Session> GatewayCore::OpenSession(std::string_view subprotocol) {
  const bool sdk = subprotocol == "foxglove.sdk.v1";
  // Playback control is a foxglove.sdk.v1 message; a foxglove.websocket.v1 client (the page,
  // @foxglove/ws-protocol) gets the playback clock's TIME frames only.
  std::vector<std::string> capabilities;
  std::optional<std::pair<std::uint64_t, std::uint64_t>> range;
  if (options_.playback) {
    capabilities.push_back("time");
    if (sdk) {
      capabilities.push_back("playbackControl");
      range = options_.playback->TimeRange();  // outside mutex_: Control holds its lock and calls On*
    }
  } else {
    capabilities.push_back("services");  // the mission commands, for a live mission only
  }
  std::lock_guard lock(mutex_);
  auto session = std::make_shared<Session>(next_session_++, options_.client_queue_bytes, sdk);
  PushControl(*session, ServerInfoMessage(options_.server_name, std::to_string(session->id()), capabilities, range));
  PushControl(*session, AdvertiseMessage(channels_));
  if (!options_.playback) PushControl(*session, AdvertiseServicesMessage());
  sessions_.push_back(session);
  connections_->Increment();
  clients_->Set(static_cast<double>(sessions_.size()));
  return session;
}

void GatewayCore::CloseSession(Session& session) {
  session.queue_.Close();
  std::lock_guard lock(mutex_);
  const auto it = std::find_if(sessions_.begin(), sessions_.end(),
                               [&](const auto& s) { return s.get() == &session; });
  if (it == sessions_.end()) return;
  const SendQueueCounters c = session.queue_.counters();
  closed_sessions_.pushed += c.pushed;
  closed_sessions_.coalesced += c.coalesced;
  for (std::size_t i = 0; i < kFrameClassCount; ++i) closed_sessions_.dropped[i] += c.dropped[i];
  sessions_.erase(it);
  clients_->Set(static_cast<double>(sessions_.size()));
}

std::size_t GatewayCore::session_count() const {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

void GatewayCore::RefuseMessage(Session& session, const std::string& reason, const std::string& message) {
  bad_messages_->Add({{"reason", reason}}).Increment();
  PushControl(session, StatusMessage(2, message));
}

void GatewayCore::PushSnapshotLocked(Session& session, ChannelId channel) {
  const auto id = static_cast<std::uint32_t>(channel);
  const FrameClass channel_class = ChannelById(id)->frame_class;
  const std::uint64_t now = NowNs();
  auto push = [&](std::uint64_t key, const std::shared_ptr<const std::string>& text, std::uint64_t time_ns = 0,
                  std::optional<FrameClass> frame_class = std::nullopt) {
    session.queue_.Push({.frame_class = frame_class ? *frame_class : channel_class, .channel = id, .key = key,
                         .time_ns = time_ns != 0 ? time_ns : now, .payload = text});
  };
  switch (channel) {
    case ChannelId::kStatus:
      if (status_) push(status_json_->value("mission_id", 0u), status_, status_time_ns_);
      break;
    case ChannelId::kRobots:
      for (const auto& [key, text] : robot_text_) push(key, text, robot_seen_ns_[key]);
      break;
    case ChannelId::kSources:
      for (const auto& [key, text] : sources_) push(key, text);
      break;
    case ChannelId::kTiles:
      for (const auto& [key, text] : tiles_) push(key, text);
      break;
    case ChannelId::kScene:
      for (const auto& [key, tile] : tile_data_) {
        push(kTileKey | key, Text(TileSceneUpdate(tile, style_, now)), now, FrameClass::kTile);
      }
      for (const auto& [key, robot] : robots_) {
        push(kRobotKey | key, Text(RobotSceneUpdate(robot, style_, robot_seen_ns_[key])), robot_seen_ns_[key],
             FrameClass::kRobot);
      }
      for (const auto& [key, source] : source_json_) {
        push(kSourceKey | key, Text(SourceSceneUpdate(source, now)), now, FrameClass::kSource);
      }
      break;
    case ChannelId::kGrid:
      if (!tile_data_.empty()) push(0, GridTextLocked(now), now);
      break;
    case ChannelId::kRobotStates:
      if (!robots_.empty()) push(0, RobotStatesTextLocked(), now);
      break;
  }
}

namespace {
std::string ChannelList(const std::vector<Channel>& channels) {
  std::string out;
  for (const auto& c : channels) {
    out += (out.empty() ? "" : ", ") + std::to_string(static_cast<std::uint32_t>(c.id)) + " (" + c.topic + ")";
  }
  return out;
}

bool IsU32(const json& j) { return j.is_number_unsigned() && j.get<std::uint64_t>() <= 0xffffffffu; }
}  // namespace

bool GatewayCore::HandleClientText(Session& session, std::string_view text) {
  if (text.size() > options_.max_client_message_bytes) {
    RefuseMessage(session, "oversized",
                  "message of " + std::to_string(text.size()) + " bytes refused; at most " +
                      std::to_string(options_.max_client_message_bytes) + " bytes; closing");
    return false;
  }
  json message;
  try {
    message = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 1E999
    RefuseMessage(session, "malformed", std::string("malformed JSON message: ") + e.what());
    return true;
  }
  if (!message.is_object() || !message.contains("op") || !message["op"].is_string()) {
    RefuseMessage(session, "malformed", "message without a string \"op\"; expected {\"op\": \"subscribe\", ...}");
    return true;
  }
  const std::string op = message["op"];
  if (op == "subscribe") {
    const auto& subs = message.value("subscriptions", json());
    if (!subs.is_array()) {
      RefuseMessage(session, "malformed", "subscribe: \"subscriptions\" must be an array of {id, channelId}");
      return true;
    }
    std::lock_guard lock(mutex_);
    for (const auto& s : subs) {
      if (!s.is_object() || !IsU32(s.value("id", json())) || !IsU32(s.value("channelId", json()))) {
        RefuseMessage(session, "malformed",
                      "subscribe: " + s.dump() + " is not {\"id\": <u32>, \"channelId\": <u32>}");
        continue;
      }
      const auto sub = s["id"].get<std::uint32_t>();
      const auto channel = s["channelId"].get<std::uint32_t>();
      if (!ChannelById(channel)) {
        RefuseMessage(session, "unknown_channel",
                      "subscribe: unknown channel " + std::to_string(channel) + "; channels are " +
                          ChannelList(channels_));
        continue;
      }
      {
        std::lock_guard session_lock(session.mutex_);
        if (session.subscriptions_.count(sub)) {
          RefuseMessage(session, "duplicate_subscription",
                        "subscribe: subscription id " + std::to_string(sub) + " is already in use");
          continue;
        }
        session.subscriptions_[sub] = channel;
      }
      PushSnapshotLocked(session, static_cast<ChannelId>(channel));
    }
    return true;
  }
  if (op == "unsubscribe") {
    const auto& ids = message.value("subscriptionIds", json());
    if (!ids.is_array()) {
      RefuseMessage(session, "malformed", "unsubscribe: \"subscriptionIds\" must be an array of u32");
      return true;
    }
    std::lock_guard session_lock(session.mutex_);
    for (const auto& id : ids) {
      if (!IsU32(id) || session.subscriptions_.erase(id.get<std::uint32_t>()) == 0) {
        bad_messages_->Add({{"reason", "unknown_subscription"}}).Increment();
        session.queue_.Push({.frame_class = FrameClass::kControl,
                             .payload = Text(StatusMessage(1, "unsubscribe: no subscription " + id.dump()))});
      }
    }
    return true;
  }
  RefuseMessage(session, "unsupported_op",
                "op \"" + op + "\" is not supported; this server publishes only (subscribe, unsubscribe)");
  return true;
}

bool GatewayCore::HandleClientBinary(Session& session, std::string_view bytes) {
  if (bytes.size() > options_.max_client_message_bytes) {
    RefuseMessage(session, "oversized",
                  "binary client message of " + std::to_string(bytes.size()) + " bytes; at most " +
                      std::to_string(options_.max_client_message_bytes) + " bytes; closing");
    return false;
  }
  if (!bytes.empty() && bytes[0] == '\x02' && options_.playback == nullptr) {
    CallService(session, bytes);
    return true;
  }
  const bool playback_request = !bytes.empty() && bytes[0] == '\x03';
  if (!playback_request || options_.playback == nullptr || !session.sdk()) {
    RefuseMessage(session, "binary",
                  "binary client message of " + std::to_string(bytes.size()) + " bytes (opcode " +
                      (bytes.empty() ? std::string("none") : std::to_string(static_cast<unsigned char>(bytes[0]))) +
                      ") refused; this server takes " +
                      (options_.playback ? "only playback control requests (opcode 3) of foxglove.sdk.v1 clients"
                                         : "only service call requests (opcode 2; no clientPublish)"));
    return true;
  }
  PlaybackRequest request;
  try {
    request = ParsePlaybackRequest(bytes);
  } catch (const Error& e) {
    RefuseMessage(session, "playback_request", e.what());
    return true;
  }
  options_.playback->Control(request);  // it broadcasts the state it reached
  return true;
}

void GatewayCore::CallService(Session& session, std::string_view bytes) {
  ServiceCallRequest call;
  try {
    call = ParseServiceCallRequest(bytes);
  } catch (const Error& e) {
    RefuseMessage(session, "service_call", e.what());
    return;
  }
  const auto fail = [&](const char* result, const std::string& command, const std::string& message) {
    commands_->Add({{"command", command}, {"result", result}}).Increment();
    PushControl(session, {{"op", "serviceCallFailure"}, {"serviceId", call.service_id}, {"callId", call.call_id},
                          {"message", message}});
  };
  const auto& services = CommandServices();
  const auto service = std::find_if(services.begin(), services.end(), [&](const auto& s) { return s.id == call.service_id; });
  if (service == services.end()) {
    fail("unknown_command", "unknown",
         "service " + std::to_string(call.service_id) + " is not advertised; expected 1 (pause), 2 (resume) or 3 (abort)");
    return;
  }
  const json request = json::parse(call.payload, nullptr, false);
  if (!request.is_object() || !request.contains("token") || !request["token"].is_string()) {
    fail("no_token", service->command,
         service->name + ": the request must be a JSON object with \"token\" (the operator token) as a string");
    return;
  }
  if (!ConstantTimeEqual(Trim(request["token"].get<std::string>()), options_.operator_token)) {
    fail("bad_token", service->command, service->name + ": the operator token does not match; command refused");
    return;
  }
  try {
    const json status = Timed("COMMAND", [&] { return twin_.Command(service->command); });
    commands_->Add({{"command", service->command}, {"result", "ok"}}).Increment();
    const json response{{"command", service->command}, {"phase", status.value("phase", std::string())}};
    session.queue_.Push({.frame_class = FrameClass::kControl,
                         .payload = std::make_shared<const std::string>(
                             ServiceCallResponseFrame(call.service_id, call.call_id, response.dump())),
                         .binary = true});
  } catch (const Error& e) {
    fail("twin_error", service->command, service->name + ": " + e.what());
  }
}

void GatewayCore::ResetPicture() {
  std::lock_guard lock(mutex_);
  status_.reset();
  status_json_.reset();
  status_time_ns_ = 0;
  robots_.clear();
  robot_text_.clear();
  robot_seen_ns_.clear();
  robot_states_dirty_ = true;  // the next robot/states says: none yet
  robot_states_ns_ = 0;
  sources_.clear();
  source_json_.clear();
  tiles_.clear();
  tile_versions_.clear();
  tile_data_.clear();
  history_.clear();
}

void GatewayCore::BroadcastPlaybackState(const PlaybackState& state) {
  auto frame = std::make_shared<const std::string>(PlaybackStateFrame(state));
  std::lock_guard lock(mutex_);
  for (const auto& session : sessions_) {
    if (session->sdk()) session->queue_.Push({.frame_class = FrameClass::kControl, .payload = frame, .binary = true});
  }
}

void GatewayCore::BroadcastTime(std::uint64_t time_ns) {
  auto frame = std::make_shared<const std::string>(TimeFrame(time_ns));
  std::lock_guard lock(mutex_);
  for (const auto& session : sessions_) {
    session->queue_.Push({.frame_class = FrameClass::kControl, .payload = frame, .binary = true});
  }
}

// --------------------------------------------------------------------------------------------
// HTTP

HttpResponse GatewayCore::HandleHttp(const HttpRequest& request) {
  HttpResponse response;
  try {
    const std::string& path = request.path;
    const bool read = request.method == "GET" || request.method == "HEAD";
    if (path.rfind("/api/", 0) == 0) {
      response = Api(request);
    } else if (!read) {
      response = ErrorResponse(405, request.method + " " + path + ": only GET and HEAD are served here");
      response.headers.emplace_back("Allow", "GET, HEAD");
    } else if (path == "/" || path == "/index.html") {
      response = StaticFile(options_.dashboard_dir + "/index.html");
    } else if (path.rfind("/app/", 0) == 0) {
      const std::string rel = path.substr(5);
      response = SafeRelativePath(rel) ? StaticFile(options_.dashboard_dir + "/" + rel)
                                       : ErrorResponse(404, "no file " + path);
    } else if (path == "/openmct") {
      response = {.status = 301, .content_type = "text/plain", .body = "see /openmct/\n", .headers = {{"Location", "/openmct/"}}};
    } else if (path.rfind("/openmct/", 0) == 0) {
      const std::string rel = path.size() > 9 ? path.substr(9) : "index.html";
      response = SafeRelativePath(rel) ? StaticFile(options_.openmct_dir + "/" + rel) : ErrorResponse(404, "no file " + path);
    } else if (path.rfind("/vendor/", 0) == 0) {
      const std::string rel = path.substr(8);
      const bool listed = std::any_of(kVendorPrefixes.begin(), kVendorPrefixes.end(),
                                      [&](const std::string& p) { return rel.rfind(p, 0) == 0; });
      response = listed && SafeRelativePath(rel) ? StaticFile(options_.node_modules_dir + "/" + rel)
                                                 : ErrorResponse(404, "no file " + path);
    } else if (path == "/metrics") {
      response = {.status = 200, .content_type = "text/plain; version=0.0.4; charset=utf-8", .body = MetricsText()};
    } else {
      response = ErrorResponse(404, "no resource " + path +
                                        "; try /, /api/status, /api/robots, /api/sources, /api/map.ot, "
                                        "/api/scene, /api/history, /api/timeline, /metrics, or a WebSocket on /ws");
    }
  } catch (const std::exception& e) {  // nothing escapes into the server's threads
    response = ErrorResponse(500, std::string("internal error: ") + e.what());
  }
  response.headers.emplace_back("Cache-Control", "no-store");
  response.headers.emplace_back("X-Content-Type-Options", "nosniff");
  http_requests_->Add({{"code", std::to_string(response.status)}}).Increment();
  return response;
}

HttpResponse GatewayCore::StaticFile(const std::string& file) {
  const std::string type = ContentType(file);
  std::ifstream in(file, std::ios::binary);
  if (type.empty() || !in || !std::filesystem::is_regular_file(file)) {
    return ErrorResponse(404, "no file " + std::filesystem::path(file).filename().string() +
                                  (std::filesystem::exists(options_.node_modules_dir)
                                       ? ""
                                       : " (the page's npm modules are missing: run scripts/install-deps)"));
  }
  std::ostringstream body;
  body << in.rdbuf();
  return {.status = 200, .content_type = type, .body = body.str()};
}

HttpResponse GatewayCore::Api(const HttpRequest& request) {
  const std::string& path = request.path;
  if (path == "/api/command" || path.rfind("/api/command/", 0) == 0) {
    const std::string kind = path.size() > 13 && path[12] == '/' ? path.substr(13) : "";
    if (request.method != "POST") {
      HttpResponse r = ErrorResponse(405, request.method + " " + path +
                                              ": commands are accepted only as POST /api/command/{pause,resume,abort} "
                                              "with Authorization: Bearer <operator token>");
      r.headers.emplace_back("Allow", "POST");
      commands_->Add({{"command", kind.empty() ? "none" : kind.substr(0, 16)}, {"result", "wrong_method"}}).Increment();
      return r;
    }
    return Command(request, kind);
  }
  if (path.rfind("/api/alarms/", 0) == 0) return AlarmAction(request);
  if (request.method != "GET" && request.method != "HEAD") {
    HttpResponse r = ErrorResponse(405, request.method + " " + path + ": REST reads are GET only");
    r.headers.emplace_back("Allow", "GET, HEAD");
    return r;
  }
  try {
    if (path == "/api/status") return JsonResponse(200, Timed("STATUS", [&] { return twin_.Status(); }));
    if (path == "/api/robots") return JsonResponse(200, Timed("ROBOTS", [&] { return twin_.Robots(); }));
    if (path == "/api/sources") return JsonResponse(200, Timed("SOURCES", [&] { return twin_.Sources(); }));
    if (path == "/api/map.ot") {
      HttpResponse r{.status = 200, .content_type = "application/octet-stream",
                     .body = Timed("MAP_EXPORT", [&] { return twin_.MapExport(); })};
      r.headers.emplace_back("Content-Disposition", "attachment; filename=\"coverage.ot\"");
      return r;
    }
  } catch (const Error& e) {
    return ErrorResponse(HttpStatusFor(e), e.what());
  }
  if (path == "/api/timeline" || path == "/api/at") return Timeline(request);
  if (path == "/api/events") return Events(request);
  if (path == "/api/telemetry") return telemetry_->Handle(request);
  if (path == "/api/alarms") return JsonResponse(200, ops_.Alarms());
  if (path == "/api/commands") return JsonResponse(200, ops_.Commands());
  if (path == "/api/scene") return JsonResponse(200, options_.scene);
  if (path == "/api/history") {
    std::lock_guard lock(mutex_);
    json points = json::array();
    for (const auto& p : history_) points.push_back({p.elapsed_s, p.coverage_fraction, p.sources_confirmed});
    return JsonResponse(200, {{"mission_id", history_mission_},
                              {"columns", {"elapsed_s", "coverage_fraction", "sources_confirmed"}},
                              {"points", points}});
  }
  return ErrorResponse(404, "no API resource " + path +
                                "; expected /api/status, /api/robots, /api/sources, /api/map.ot, /api/scene, "
                                "/api/history, /api/timeline, /api/at?t=T, /api/events, /api/alarms, /api/commands, "
                                "POST /api/command/{pause,resume,abort} "
                                "or POST /api/alarms/{id}/{ack,shelve,unshelve}");
}

namespace {
// The value of `key` in an undecoded query string (numbers only here, so nothing to decode).
std::optional<std::string> QueryValue(const std::string& query, const std::string& key) {
  std::stringstream pairs(query);
  std::string pair;
  while (std::getline(pairs, pair, '&')) {
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) == key) return eq == std::string::npos ? "" : pair.substr(eq + 1);
  }
  return std::nullopt;
}

// A whole number parsed from text, or nullopt (no sign, digits and at most one point, or the
// integer form for `integer`).
std::optional<double> ParseNumber(const std::string& text, bool integer) {
  if (text.empty() || text.size() > 32) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value)) return std::nullopt;
  if (integer && value != std::floor(value)) return std::nullopt;
  return value;
}
}  // namespace

HttpResponse GatewayCore::Timeline(const HttpRequest& request) {
  if (options_.timeline == nullptr) {
    // The page asks on every load: "none" is an answer, not an error.
    if (request.path == "/api/timeline") return JsonResponse(200, {{"recording", false}});
    return ErrorResponse(404, "this gateway has no timeline; start it with --history FILE (the recording of the "
                              "live mission) or --recording FILE (a recording alone)");
  }
  try {
    if (request.path == "/api/timeline") return JsonResponse(200, options_.timeline->Range());
    const auto t = QueryValue(request.query, "t");
    const auto t_s = t ? ParseNumber(*t, false) : std::nullopt;
    if (!t_s) {
      return ErrorResponse(400, "/api/at: t=" + (t ? "\"" + t->substr(0, 32) + "\"" : std::string("(missing)")) +
                                    "; expected t=<mission time in s>, e.g. /api/at?t=120.5");
    }
    std::optional<std::int64_t> since;
    if (const auto text = QueryValue(request.query, "since")) {
      const auto value = ParseNumber(*text, true);
      if (!value || *value < -1 || *value > 9e15) {
        return ErrorResponse(400, "/api/at: since=\"" + text->substr(0, 32) +
                                      "\"; expected the \"place\" of an earlier picture (an integer >= -1)");
      }
      since = static_cast<std::int64_t>(*value);
    }
    return JsonResponse(200, options_.timeline->At(*t_s, since));
  } catch (const Error& e) {
    return ErrorResponse(e.code() == ErrorCode::kNotFound ? 404 : 500, e.what());  // the file is damaged or gone
  }
}

std::optional<HttpResponse> GatewayCore::RefuseUnauthorized(const HttpRequest& request,
                                                            const std::function<void(const char*)>& count,
                                                            const std::string& what) {
  if (!OriginAllowed(request)) {
    count("bad_origin");
    return ErrorResponse(403, "origin " + request.Header("origin") + " may not send " + what +
                                  "; only this gateway's own page (or --allow-origin)");
  }
  const std::string auth = request.Header("authorization");
  if (auth.empty()) {
    count("no_token");
    HttpResponse r = ErrorResponse(401, what + " need Authorization: Bearer <operator token>");
    r.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"swarmtwin\"");
    return r;
  }
  const std::string prefix = "Bearer ";
  if (auth.rfind(prefix, 0) != 0 || !ConstantTimeEqual(Trim(auth.substr(prefix.size())), options_.operator_token)) {
    count("bad_token");
    return ErrorResponse(403, "the operator token does not match; " + what + " refused");
  }
  return std::nullopt;
}

HttpResponse GatewayCore::Events(const HttpRequest& request) {
  EventFilter filter;
  if (const auto after = QueryValue(request.query, "after")) {
    const auto value = ParseNumber(*after, true);
    if (!value || *value < 0 || *value > 9e15) {
      return ErrorResponse(400, "/api/events: after=\"" + after->substr(0, 32) +
                                    "\"; expected the id of an event seen before (an integer >= 0)");
    }
    filter.after_id = static_cast<std::uint64_t>(*value);
  }
  if (const auto limit = QueryValue(request.query, "limit")) {
    const auto value = ParseNumber(*limit, true);
    if (!value || *value < 1 || *value > 2048) {
      return ErrorResponse(400, "/api/events: limit=\"" + limit->substr(0, 32) + "\"; expected an integer in [1, 2048]");
    }
    filter.limit = static_cast<std::size_t>(*value);
  }
  if (const auto severity = QueryValue(request.query, "severity")) {
    filter.least_severity = OperationsView::SeverityRank(*severity);
    if (!filter.least_severity) {
      return ErrorResponse(400, "/api/events: severity=\"" + severity->substr(0, 32) +
                                    "\"; expected info, watch, warning or critical (the least severity shown)");
    }
  }
  if (const auto kind = QueryValue(request.query, "kind")) {
    const bool valid = !kind->empty() && kind->size() <= 32 &&
                       std::all_of(kind->begin(), kind->end(), [](char c) { return std::islower(static_cast<unsigned char>(c)) || c == '_'; });
    if (!valid) {
      return ErrorResponse(400, "/api/events: kind=\"" + kind->substr(0, 32) +
                                    "\"; expected an event kind such as robot_lost (lower case and _)");
    }
    filter.kind = *kind;
  }
  return JsonResponse(200, ops_.Events(filter));
}

HttpResponse GatewayCore::AlarmAction(const HttpRequest& request) {
  // POST /api/alarms/{id}/{ack,shelve,unshelve}
  const std::string rest = request.path.substr(std::string("/api/alarms/").size());
  const auto slash = rest.find('/');
  const std::string id_text = rest.substr(0, slash);
  const std::string action = slash == std::string::npos ? "" : rest.substr(slash + 1);
  const bool known = action == "ack" || action == "shelve" || action == "unshelve";
  auto count = [&](const char* result) {
    commands_->Add({{"command", known ? "alarm_" + action : "alarm_unknown"}, {"result", result}}).Increment();
  };
  if (request.method != "POST") {
    HttpResponse r = ErrorResponse(405, request.method + " " + request.path +
                                            ": alarm actions are POST /api/alarms/{id}/{ack,shelve,unshelve} with "
                                            "Authorization: Bearer <operator token>");
    r.headers.emplace_back("Allow", "POST");
    count("wrong_method");
    return r;
  }
  if (auto refusal = RefuseUnauthorized(request, count, "alarm actions")) return *refusal;
  const auto id = ParseNumber(id_text, true);
  if (!id || *id < 1 || !known) {
    count("bad_request");
    return ErrorResponse(404, "POST " + request.path.substr(0, 64) +
                                  ": expected /api/alarms/{id}/{ack,shelve,unshelve} with an alarm id from /api/alarms");
  }
  std::string user = "gateway operator";
  if (!request.body.empty()) {
    const json body = json::parse(request.body, nullptr, false);
    if (!body.is_object() || (body.contains("user") && (!body["user"].is_string() || body["user"].get<std::string>().empty() ||
                                                        body["user"].get<std::string>().size() > 63))) {
      count("bad_request");
      return ErrorResponse(400, "POST " + request.path.substr(0, 64) +
                                    ": the body must be a JSON object, {\"user\": \"<who acts, 1-63 characters>\"} or {}");
    }
    if (body.contains("user")) user = body["user"].get<std::string>();
  }
  try {
    json alarm = Timed("ALARM_ACTION", [&] { return twin_.AlarmAction(static_cast<std::uint64_t>(*id), action, user); });
    count("ok");
    return JsonResponse(200, {{"action", action}, {"user", user}, {"alarm", std::move(alarm)}});
  } catch (const Error& e) {
    count("twin_error");
    return ErrorResponse(HttpStatusFor(e), e.what());
  }
}

HttpResponse GatewayCore::Command(const HttpRequest& request, const std::string& kind) {
  auto count = [&](const char* result) {
    const bool known = kind == "pause" || kind == "resume" || kind == "abort";
    commands_->Add({{"command", known ? kind : "unknown"}, {"result", result}}).Increment();
  };
  if (auto refusal = RefuseUnauthorized(request, count, "commands")) return *refusal;
  if (kind != "pause" && kind != "resume" && kind != "abort") {
    count("unknown_command");
    return ErrorResponse(404, "unknown command \"" + kind + "\"; expected pause, resume or abort");
  }
  try {
    json status = Timed("COMMAND", [&] { return twin_.Command(kind); });
    count("ok");
    return JsonResponse(200, {{"command", kind}, {"status", std::move(status)}});
  } catch (const Error& e) {
    count("twin_error");
    return ErrorResponse(HttpStatusFor(e), e.what());
  }
}

// --------------------------------------------------------------------------------------------
// /metrics

std::string GatewayCore::MetricsText() {
  using prometheus::MetricType;
  std::vector<prometheus::MetricFamily> families;
  std::optional<json> status;
  try {
    status = Timed("STATUS", [&] { return twin_.Status(); });
  } catch (const Error&) {
    status.reset();
  }
  auto up = Family("swarmtwin_twin_up", "1 if the twin answered the gateway's status query at this scrape",
                   MetricType::Gauge);
  AddSample(up, status ? 1.0 : 0.0);
  families.push_back(up);
  if (status) {
    const json& s = *status;
    auto gauge = [&](const char* name, const char* help, double value) {
      auto f = Family(name, help, MetricType::Gauge);
      AddSample(f, value);
      families.push_back(std::move(f));
    };
    auto counter = [&](const char* name, const char* help, double value) {
      auto f = Family(name, help, MetricType::Counter);
      AddSample(f, value);
      families.push_back(std::move(f));
    };
    counter("swarmtwin_samples_accepted_total", "Vibration samples the twin accepted", Num(s, "samples_accepted"));
    counter("swarmtwin_samples_duplicate_total", "Vibration samples the twin had already seen",
            Num(s, "samples_duplicate"));
    counter("swarmtwin_samples_rejected_total", "Vibration samples the twin's ingest gate rejected",
            Num(s, "samples_rejected"));
    counter("swarmtwin_sample_gaps_total", "Gaps in the robots' sample sequence numbers", Num(s, "sample_gaps"));
    counter("swarmtwin_checkpoint_failures_total", "Checkpoint writes of the twin that failed",
            Num(s, "checkpoint_failures"));
    counter("swarmtwin_states_accepted_total", "Robot states the twin accepted", Num(s, "states_accepted"));
    counter("swarmtwin_states_rejected_total", "Robot states the twin's ingest gate rejected",
            Num(s, "states_rejected"));
    counter("swarmtwin_reports_accepted_total", "Source reports the twin accepted", Num(s, "reports_accepted"));
    counter("swarmtwin_reports_rejected_total", "Source reports the twin's ingest gate rejected",
            Num(s, "reports_rejected"));
    counter("swarmtwin_robot_restarts_total", "Robots heard under a new incarnation (a restarted process)",
            Num(s, "robot_restarts"));
    counter("swarmtwin_records_old_incarnation_total",
            "Records ignored because they came from a restarted robot's old process",
            Num(s, "records_old_incarnation"));
    counter("swarmtwin_dds_samples_lost_total", "Samples the middleware lost before the twin read them",
            Num(s, "dds_samples_lost"));
    counter("swarmtwin_dds_samples_rejected_total",
            "Samples the middleware refused for a resource limit (e.g. the 4096-instance limit)",
            Num(s, "dds_samples_rejected"));
    counter("swarmtwin_dds_incompatible_writers_total",
            "Writers that can never match the twin's readers (QoS or data representation)",
            Num(s, "dds_incompatible_writers"));
    auto by_reason = Family("swarmtwin_records_rejected_total",
                            "Records (samples, states, reports) the twin's ingest gate rejected, by reason",
                            MetricType::Counter);
    const json reasons = s.value("rejected_by_reason", json::object());
    for (const auto& [reason, n] : reasons.items()) {
      AddSample(by_reason, n.is_number() ? n.get<double>() : 0.0, {{"reason", reason}});
    }
    families.push_back(by_reason);
    gauge("swarmtwin_coverage_fraction", "Covered area / inspectable area (cells weighted by the surface they hold)", Num(s, "coverage_fraction"));
    gauge("swarmtwin_coverage_threshold", "The coverage fraction at which the mission completes",
          Num(s, "coverage_threshold"));
    gauge("swarmtwin_mean_certainty", "Area-weighted mean coverage certainty over the inspectable surface", Num(s, "mean_certainty"));
    gauge("swarmtwin_covered_cells", "Cells whose certainty reached the covered threshold", Num(s, "covered_cells"));
    gauge("swarmtwin_inspectable_cells", "Inspectable cells of the surface", Num(s, "total_cells"));
    gauge("swarmtwin_covered_area_square_metres", "Surface area whose certainty reached the covered threshold",
          Num(s, "covered_area_m2"));
    gauge("swarmtwin_inspectable_area_square_metres", "The inspectable surface", Num(s, "total_area_m2"));
    gauge("swarmtwin_sources_confirmed", "Failure sources the twin confirmed", Num(s, "sources_confirmed"));
    gauge("swarmtwin_robots_alive", "Robots heard within the lease", Num(s, "robots_alive"));
    gauge("swarmtwin_robots_lost", "Robots not heard within the lease (LOST)", Num(s, "robots_lost"));
    gauge("swarmtwin_mission_elapsed_seconds", "Mission time", Num(s, "elapsed_s"));
    gauge("swarmtwin_mission_id", "The mission the twin keeps", Num(s, "mission_id"));
    auto by_state = Family("swarmtwin_robots", "Robots by control state", MetricType::Gauge);
    const json states = s.value("robots_by_state", json::object());
    for (const auto& [state, n] : states.items()) {
      AddSample(by_state, n.is_number() ? n.get<double>() : 0.0, {{"state", state}});
    }
    families.push_back(by_state);
    auto phase = Family("swarmtwin_mission_phase", "1 for the mission's current phase", MetricType::Gauge);
    for (const char* p : {"PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"}) {
      AddSample(phase, s.value("phase", "") == p ? 1.0 : 0.0, {{"phase", p}});
    }
    families.push_back(phase);
  }
  auto matched = Family("swarmtwin_gateway_dds_matched_endpoints",
                        "Remote DDS endpoints matched with the gateway's readers and writers", MetricType::Gauge);
  for (const auto& m : twin_.MatchedEndpoints()) {
    AddSample(matched, m.count, {{"endpoint", m.endpoint}, {"topic", m.topic}});
  }
  families.push_back(matched);

  SendQueueCounters total;
  std::size_t queued_bytes = 0;
  // Each open client's own: a slow one shows here, and falls behind alone.
  auto client_dropped = Family("swarmtwin_gateway_client_frames_dropped_total",
                               "Frames dropped from one open client's full send queue, by frame class",
                               MetricType::Counter);
  auto client_queued = Family("swarmtwin_gateway_client_queued_bytes", "Bytes waiting in one open client's send queue",
                              MetricType::Gauge);
  {
    std::lock_guard lock(mutex_);
    total = closed_sessions_;
    for (const auto& session : sessions_) {
      const SendQueueCounters c = session->queue_.counters();
      const std::string client = std::to_string(session->id());
      total.pushed += c.pushed;
      total.coalesced += c.coalesced;
      for (std::size_t i = 0; i < kFrameClassCount; ++i) {
        total.dropped[i] += c.dropped[i];
        AddSample(client_dropped, static_cast<double>(c.dropped[i]),
                  {{"class", FrameClassName(static_cast<FrameClass>(i))}, {"client", client}});
      }
      queued_bytes += session->queue_.bytes();
      AddSample(client_queued, static_cast<double>(session->queue_.bytes()), {{"client", client}});
    }
  }
  families.push_back(client_dropped);
  families.push_back(client_queued);
  auto dropped = Family("swarmtwin_gateway_frames_dropped_total",
                        "Frames dropped from full client send queues, by frame class", MetricType::Counter);
  for (std::size_t i = 0; i < kFrameClassCount; ++i) {
    AddSample(dropped, static_cast<double>(total.dropped[i]), {{"class", FrameClassName(static_cast<FrameClass>(i))}});
  }
  families.push_back(dropped);
  auto coalesced = Family("swarmtwin_gateway_frames_coalesced_total",
                          "Queued frames replaced by a newer frame of the same tile, robot or source",
                          MetricType::Counter);
  AddSample(coalesced, static_cast<double>(total.coalesced));
  families.push_back(coalesced);
  auto queued = Family("swarmtwin_gateway_queued_bytes", "Bytes waiting in client send queues", MetricType::Gauge);
  AddSample(queued, static_cast<double>(queued_bytes));
  families.push_back(queued);

  // The twin's alarms and events, from the topics (they need no query).
  auto alarms = Family("swarmtwin_alarm_active", "Listed alarms whose condition holds, by kind and severity",
                       MetricType::Gauge);
  for (const auto& [pair, n] : ops_.ActiveAlarms()) {
    AddSample(alarms, static_cast<double>(n), {{"kind", pair.first}, {"severity", pair.second}});
  }
  families.push_back(alarms);
  const json listed = ops_.Alarms();
  auto unacknowledged = Family("swarmtwin_alarms_unacknowledged", "Listed alarms no operator acknowledged yet",
                               MetricType::Gauge);
  AddSample(unacknowledged, listed["unacknowledged"].get<double>());
  families.push_back(unacknowledged);
  auto events = Family("swarmtwin_events_total", "Mission events the gateway heard, by severity", MetricType::Counter);
  for (const auto& [severity, n] : ops_.EventCounts()) AddSample(events, static_cast<double>(n), {{"severity", severity}});
  families.push_back(events);

  for (auto& f : registry_.Collect()) families.push_back(std::move(f));
  return prometheus::TextSerializer().Serialize(families);
}

}  // namespace swarmtwin::gateway
