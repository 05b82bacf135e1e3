#include "clients/gateway/dds_adapter.hpp"

#include "clients/cli/wire_json.hpp"

#include <cstdio>

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;
constexpr auto kLostPollPeriod = std::chrono::seconds(1);
// The status thread reads at least this often: a writer's liveliness running out wakes nothing.
constexpr auto kStatusReadPeriod = std::chrono::milliseconds(100);

// The writer's source timestamp, ns since the Unix epoch (0 if the writer sent none).
std::uint64_t SourceNs(const eprosima::fastdds::dds::SampleInfo& info) {
  const auto& t = info.source_timestamp;
  if (t.seconds() <= 0) return 0;
  return static_cast<std::uint64_t>(t.seconds()) * 1'000'000'000ull + t.nanosec();
}

}  // namespace

TileData ToTileData(const msg::CoverageTile& t) {
  return {.tile_id = t.tile_id(),
          .mission_id = t.mission_id(),
          .tile_u = t.tile_u(),
          .tile_v = t.tile_v(),
          .cells_u = t.cells_u(),
          .cells_v = t.cells_v(),
          .cell_m = t.cell_m(),
          .version = t.version(),
          .certainty = t.certainty()};
}

DdsTwinAdapter::DdsTwinAdapter(const cli::ConnectOptions& options) : client_(options) {}

DdsTwinAdapter::~DdsTwinAdapter() { Detach(); }

void DdsTwinAdapter::Attach(GatewayCore& core) {
  core_ = &core;
  auto& participant = client_.participant();
  status_ = std::make_unique<wire::StatusTopicReader>(participant);
  robots_ = std::make_unique<dds::Reader<msg::RobotState>>(
      participant, [&core](const msg::RobotState& r, const auto& info) {
        core.OnRobot(r.robot_id(), cli::ToJson(r, false), SourceNs(info));
      });
  sources_ = std::make_unique<dds::Reader<msg::ConfirmedSource>>(
      participant, [&core](const msg::ConfirmedSource& s, const auto& info) {
        core.OnSource(s.source_id(), cli::ToJson(s), SourceNs(info));
      });
  tiles_ = std::make_unique<dds::Reader<msg::CoverageTile>>(
      participant, [this, &core](const msg::CoverageTile& t, const auto& info) {
        if (const auto merged = view_.OnTile(t)) core.OnTile(ToTileData(*merged), SourceNs(info));
      });
  events_ = std::make_unique<dds::Reader<msg::MissionEvent>>(
      participant, [&core](const msg::MissionEvent& e, const auto&) { core.OnEvent(cli::ToJson(e)); });
  alarms_ = std::make_unique<dds::Reader<msg::AlarmList>>(
      participant, [&core](const msg::AlarmList& list, const auto&) {
        json alarms = json::array();
        for (const auto& a : list.alarms()) alarms.push_back(cli::ToJson(a));
        core.OnAlarms(list.shard_index(), std::move(alarms), list.alarms_suppressed());
      });
  commands_ = std::make_unique<dds::Reader<msg::CommandProgress>>(
      participant, [&core](const msg::CommandProgress& p, const auto&) { core.OnCommandProgress(cli::ToJson(p)); });
  {
    std::lock_guard lock(poll_mutex_);
    stop_ = false;
  }
  poll_ = std::thread([this] { PollLost(); });
  status_stop_ = false;
  status_thread_ = std::thread([this] { FollowStatus(); });
}

void DdsTwinAdapter::FollowStatus() {
  while (!status_stop_) {
    try {
      for (const auto& instance : status_->Read(kStatusReadPeriod)) {
        try {
          if (instance.fresh) core_->OnStatus(cli::ToJson(view_.OnStatus(instance.status)), instance.source_ns);
          if (const auto merged = view_.OnAlive(instance.status, instance.alive)) core_->OnStatus(cli::ToJson(*merged), 0);
        } catch (const Error& e) {
          std::fprintf(stderr, "swarmtwin-gateway: status ignored: %s\n", e.what());
        }
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "swarmtwin-gateway: reading the status topic: %s\n", e.what());
    }
  }
}

void DdsTwinAdapter::Detach() {
  {
    std::lock_guard lock(poll_mutex_);
    stop_ = true;
  }
  poll_cv_.notify_all();
  if (poll_.joinable()) poll_.join();
  status_stop_ = true;
  if (status_thread_.joinable()) status_thread_.join();
  // Readers first: their callbacks use the core.
  commands_.reset();
  alarms_.reset();
  events_.reset();
  tiles_.reset();
  sources_.reset();
  robots_.reset();
  status_.reset();
  core_ = nullptr;
}

void DdsTwinAdapter::PollLost() {
  std::unique_lock lock(poll_mutex_);
  while (!poll_cv_.wait_for(lock, kLostPollPeriod, [&] { return stop_; })) {
    lock.unlock();
    // A twin (or shard) that stopped sends no status: its silence is noticed here.
    if (const auto merged = view_.OnClock()) core_->OnStatus(cli::ToJson(*merged), 0);
    try {
      const auto list = client_.RobotList();
      std::map<std::uint32_t, bool> lost;
      for (std::size_t i = 0; i < list.robots.size(); ++i) lost[list.robots[i].robot_id()] = list.lost[i];
      core_->OnRobotsLost(lost);
    } catch (const std::exception&) {
      // No twin right now: the flags stay as they were; /metrics shows swarmtwin_twin_up 0.
    }
    lock.lock();
  }
}

json DdsTwinAdapter::Status() {
  // A sharded twin with a shard missing (its status writer not alive, shard_view.hpp) cannot
  // answer a whole STATUS query: that would wait out the timeout for a shard that is gone and
  // fail. The status topic's view answers at once instead, naming it in shards_missing.
  if (auto merged = view_.Current(); merged && merged->status.shard_count() > 1 && !merged->missing_shards.empty()) {
    return cli::ToJson(*merged);
  }
  return cli::ToJson(client_.Status());
}

json DdsTwinAdapter::Robots() {
  const auto list = client_.RobotList();
  json out = json::array();
  for (std::size_t i = 0; i < list.robots.size(); ++i) out.push_back(cli::ToJson(list.robots[i], list.lost[i]));
  return out;
}

json DdsTwinAdapter::Sources() {
  json out = json::array();
  for (const auto& s : client_.Sources()) out.push_back(cli::ToJson(s));
  return out;
}

std::string DdsTwinAdapter::MapExport() { return client_.MapExport(); }

json DdsTwinAdapter::Command(const std::string& kind) {
  const msg::CommandKind command = kind == "pause"    ? msg::COMMAND_KIND_PAUSE
                                   : kind == "resume" ? msg::COMMAND_KIND_RESUME
                                                      : msg::COMMAND_KIND_ABORT;
  if (kind != "pause" && kind != "resume" && kind != "abort") {
    throw Error(ErrorCode::kInvalidArgument, "Command: \"" + kind + "\"; expected pause, resume or abort");
  }
  return cli::ToJson(client_.Issue(command, "gateway operator").status);
}

json DdsTwinAdapter::AlarmAction(std::uint64_t alarm_id, const std::string& action, const std::string& user) {
  const msg::AlarmAction wire = action == "ack"      ? msg::ALARM_ACTION_ACKNOWLEDGE
                                : action == "shelve" ? msg::ALARM_ACTION_SHELVE
                                                     : msg::ALARM_ACTION_UNSHELVE;
  if (action != "ack" && action != "shelve" && action != "unshelve") {
    throw Error(ErrorCode::kInvalidArgument, "AlarmAction: \"" + action + "\"; expected ack, shelve or unshelve");
  }
  return cli::ToJson(client_.AlarmAction(alarm_id, wire, user));
}

std::vector<TwinPort::Matched> DdsTwinAdapter::MatchedEndpoints() {
  std::vector<Matched> out;
  if (status_) out.push_back({"swarmtwin/twin/status", "reader", status_->matched()});
  if (robots_) out.push_back({"swarmtwin/robot/state", "reader", robots_->matched()});
  if (sources_) out.push_back({"swarmtwin/twin/source", "reader", sources_->matched()});
  if (tiles_) out.push_back({"swarmtwin/twin/coverage_tile", "reader", tiles_->matched()});
  if (events_) out.push_back({"swarmtwin/twin/event", "reader", events_->matched()});
  if (alarms_) out.push_back({"swarmtwin/twin/alarms", "reader", alarms_->matched()});
  if (commands_) out.push_back({"swarmtwin/twin/command_progress", "reader", commands_->matched()});
  return out;
}

}  // namespace swarmtwin::gateway
