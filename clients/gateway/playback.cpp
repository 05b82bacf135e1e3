#include "clients/gateway/playback.hpp"

#include "services/common/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;
using Clock = std::chrono::steady_clock;
constexpr auto kRefreshPeriod = std::chrono::seconds(1);
}  // namespace

// --------------------------------------------------------------------------------------------
// RecordingTimeline

void RecordingTimeline::MaybeRefresh() {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  if (now - refreshed_ < kRefreshPeriod) return;
  refreshed_ = now;
  try {
    index_.Refresh();
    error_.clear();
  } catch (const Error& e) {
    if (error_ != e.what()) std::fprintf(stderr, "swarmtwin-gateway: timeline: %s\n", e.what());
    error_ = e.what();
  }
}

// The log times go out as decimal strings: a JavaScript number holds 53 bits, not 64.
json RecordingTimeline::Range() {
  MaybeRefresh();
  const RecordingRange r = index_.range();
  std::lock_guard lock(mutex_);
  return {{"recording", true},              {"file", index_.file().string()}, {"live", live_},           {"mission_id", r.mission_id},
          {"scenario", r.scenario},         {"complete", r.complete},  {"start_s", r.start_s},
          {"end_s", r.end_s},               {"start_ns", std::to_string(r.start_ns)},  {"end_ns", std::to_string(r.end_ns)},
          {"messages", r.messages},         {"error", error_}};
}

json RecordingTimeline::At(double t_s, std::optional<std::int64_t> since) {
  MaybeRefresh();
  const std::ptrdiff_t place = index_.PlaceAtMissionTime(t_s);
  // A `since` after the picture (the page went back in time) gets the whole picture.
  if (since && *since > place) since.reset();
  json out = index_.Picture(place, since);
  out["time_s"] = t_s;
  out["place"] = place;
  if (!since) out["chart"] = index_.Chart(place);
  return out;
}

namespace {
IndexedMessage::Kind KindOf(const TelemetryKey& key) {
  return key.subject == TelemetryKey::Subject::kMission ? IndexedMessage::Kind::kStatus : IndexedMessage::Kind::kRobot;
}

std::optional<TelemetryPoint> PointOf(const TelemetryKey& key, const IndexedMessage& m) {
  const auto value = TelemetryValue(key, m.json);
  if (!value) return std::nullopt;
  return TelemetryPoint{.utc_ms = static_cast<double>(m.log_ns) / 1e6, .value = *value, .mission_s = m.mission_s};
}
}  // namespace

std::size_t RecordingTimeline::Points(const TelemetryKey& key, std::uint64_t start_ns, std::uint64_t end_ns,
                                      std::size_t max, std::vector<TelemetryPoint>* out) {
  MaybeRefresh();
  return index_.ForEachOfKeyInLogRange(KindOf(key), key.robot_id, start_ns, end_ns, max, [&](const IndexedMessage& m) {
    if (const auto p = PointOf(key, m)) out->push_back(*p);
  });
}

std::optional<TelemetryPoint> RecordingTimeline::Latest(const TelemetryKey& key, std::uint64_t end_ns) {
  MaybeRefresh();
  std::optional<TelemetryPoint> point;
  index_.LatestOfKeyAtLogTime(KindOf(key), key.robot_id, end_ns,
                              [&](const IndexedMessage& m) { point = PointOf(key, m); });
  return point;
}

// --------------------------------------------------------------------------------------------
// RecordingPlayback

RecordingPlayback::RecordingPlayback(RecordingIndex& index) : index_(index) { clock_ns_ = index_.range().start_ns; }

RecordingPlayback::~RecordingPlayback() { Detach(); }

void RecordingPlayback::Attach(GatewayCore& core) {
  std::lock_guard lock(mutex_);
  core_ = &core;
  stop_ = false;
  place_ = index_.PlaceAtLogTime(clock_ns_);
  index_.ForEachLatest(place_, [this](const IndexedMessage& m) { Send(m); });
  thread_ = std::thread([this] { Run(); });
}

void RecordingPlayback::Detach() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  core_ = nullptr;
}

void RecordingPlayback::Send(const IndexedMessage& m) {
  switch (m.kind) {
    case IndexedMessage::Kind::kStatus: core_->OnStatus(m.json, m.log_ns); break;
    case IndexedMessage::Kind::kRobot: core_->OnRobot(m.key, m.json, m.log_ns); break;
    case IndexedMessage::Kind::kSource: core_->OnSource(m.key, m.json, m.log_ns); break;
    case IndexedMessage::Kind::kTile: core_->OnTile(m.tile, m.log_ns); break;
  }
}

void RecordingPlayback::SeekLocked(std::uint64_t t_ns) {
  clock_ns_ = t_ns;
  core_->ResetPicture();
  place_ = index_.PlaceAtLogTime(clock_ns_);
  index_.ForEachLatest(place_, [this](const IndexedMessage& m) { Send(m); });
  core_->BroadcastTime(clock_ns_);
}

void RecordingPlayback::AdvanceLocked() {
  const std::ptrdiff_t to = index_.PlaceAtLogTime(clock_ns_);
  if (to > place_) index_.ForEach(place_, to, [this](const IndexedMessage& m) { Send(m); });
  place_ = std::max(place_, to);
}

PlaybackState RecordingPlayback::StateLocked(bool did_seek, const std::string& request_id) const {
  const RecordingRange r = index_.range();
  PlaybackState::Status status = playing_ ? PlaybackState::Status::kPlaying : PlaybackState::Status::kPaused;
  if (r.complete && clock_ns_ >= r.end_ns) status = PlaybackState::Status::kEnded;
  return {.status = status, .current_ns = clock_ns_, .speed = speed_, .did_seek = did_seek, .request_id = request_id};
}

void RecordingPlayback::Run() {
  std::unique_lock lock(mutex_);
  auto last = Clock::now();
  auto refreshed = last;
  while (!cv_.wait_for(lock, kTick, [&] { return stop_; })) {
    const auto now = Clock::now();
    const double wall_ns = std::chrono::duration<double, std::nano>(now - last).count();
    last = now;
    if (!playing_) continue;
    RecordingRange r = index_.range();
    const auto step = static_cast<std::uint64_t>(std::llround(wall_ns * speed_));
    if (clock_ns_ + step >= r.end_ns && !r.complete && now - refreshed >= kRefreshPeriod) {
      refreshed = now;  // a recording still being written: its end moves on
      try {
        index_.Refresh();
      } catch (const Error& e) {
        std::fprintf(stderr, "swarmtwin-gateway: %s\n", e.what());
      }
      r = index_.range();
    }
    clock_ns_ = std::min(clock_ns_ + step, r.end_ns);
    AdvanceLocked();
    core_->BroadcastTime(clock_ns_);
    if (r.complete && clock_ns_ >= r.end_ns) {
      playing_ = false;
      core_->BroadcastPlaybackState(StateLocked(false, ""));  // the end reached: Foxglove shows it
    }
  }
}

std::pair<std::uint64_t, std::uint64_t> RecordingPlayback::TimeRange() {
  const RecordingRange r = index_.range();
  return {r.start_ns, r.end_ns};
}

PlaybackState RecordingPlayback::Control(const PlaybackRequest& request) {
  std::lock_guard lock(mutex_);
  const RecordingRange r = index_.range();
  speed_ = request.speed;
  playing_ = request.play;
  // The state goes out before the picture of a seek: Foxglove clears its panels on did_seek.
  if (request.seek_ns) clock_ns_ = std::clamp(*request.seek_ns, r.start_ns, r.end_ns);
  const PlaybackState state = StateLocked(request.seek_ns.has_value(), request.request_id);
  if (core_ == nullptr) return state;
  core_->BroadcastPlaybackState(state);
  if (request.seek_ns) SeekLocked(clock_ns_);
  return state;
}

PlaybackState RecordingPlayback::State() {
  std::lock_guard lock(mutex_);
  return StateLocked(false, "");
}

json RecordingPlayback::PictureNow() {
  std::ptrdiff_t place = 0;
  {
    std::lock_guard lock(mutex_);
    place = place_;
  }
  return index_.Picture(place);
}

json RecordingPlayback::Status() {
  json status = PictureNow()["status"];
  if (status.is_null()) {
    throw Error(ErrorCode::kNotFound, "the recording holds no twin status before the playback clock; seek later");
  }
  return status;
}

json RecordingPlayback::Robots() { return PictureNow()["robots"]; }

json RecordingPlayback::Sources() { return PictureNow()["sources"]; }

std::string RecordingPlayback::MapExport() {
  throw Error(ErrorCode::kNotFound,
              "this gateway plays a recording, which holds no map; rebuild it at a time with swarmtwin map export "
              "--recording " + index_.file().string() + " --at T");
}

json RecordingPlayback::AlarmAction(std::uint64_t alarm_id, const std::string& action, const std::string&) {
  throw Error(ErrorCode::kInvalidArgument, action.substr(0, 16) + " of alarm " + std::to_string(alarm_id) +
                                               " refused: this gateway plays a recording; alarms are acknowledged on "
                                               "the gateway of a live mission");
}

json RecordingPlayback::Command(const std::string& kind) {
  throw Error(ErrorCode::kInvalidArgument, "command " + kind.substr(0, 16) +
                                               " refused: this gateway plays a recording; commands go to the "
                                               "gateway of a live mission");
}

}  // namespace swarmtwin::gateway
