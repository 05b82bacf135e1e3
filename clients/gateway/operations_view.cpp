#include "clients/gateway/operations_view.hpp"

#include <algorithm>
#include <array>

namespace swarmtwin::gateway {

namespace {
using json = nlohmann::json;
constexpr std::array<const char*, 4> kSeverities{"info", "watch", "warning", "critical"};

std::tuple<std::uint16_t, std::uint64_t, std::string> KeyOf(const json& event) {
  return {event.value("shard", std::uint16_t{0}), event.value("seq", std::uint64_t{0}),
          event.value("wall_time_ns", std::string())};
}
}  // namespace

std::optional<int> OperationsView::SeverityRank(const std::string& name) {
  for (std::size_t i = 0; i < kSeverities.size(); ++i) {
    if (name == kSeverities[i]) return static_cast<int>(i);
  }
  return std::nullopt;
}

bool OperationsView::OnEvent(json event) {
  std::lock_guard lock(mutex_);
  if (!seen_.insert(KeyOf(event)).second) return false;
  ++counts_[event.value("severity", std::string("info"))];
  event["id"] = next_id_++;
  events_.push_back(std::move(event));
  if (events_.size() > capacity_) {
    seen_.erase(KeyOf(events_.front()));
    events_.pop_front();
    ++evicted_;
  }
  return true;
}

void OperationsView::OnAlarms(std::uint16_t shard, json alarms, std::uint64_t suppressed) {
  std::lock_guard lock(mutex_);
  for (auto& alarm : alarms) {
    alarm["shard"] = shard;
    alarm_kinds_.insert({alarm.value("kind", std::string()), alarm.value("severity", std::string())});
  }
  alarms_[shard] = std::move(alarms);
  suppressed_[shard] = suppressed;
}

void OperationsView::OnCommandProgress(json progress) {
  constexpr std::size_t kCommandsKept = 64;
  std::lock_guard lock(mutex_);
  const auto same = [&](const json& c) {
    return c.value("command_id", std::string()) == progress.value("command_id", std::string()) &&
           c.value("shard", 0) == progress.value("shard", 0);
  };
  const auto it = std::find_if(commands_.begin(), commands_.end(), same);
  if (it != commands_.end()) {
    *it = std::move(progress);
    return;
  }
  commands_.push_back(std::move(progress));
  if (commands_.size() > kCommandsKept) commands_.pop_front();
}

json OperationsView::Commands() const {
  std::lock_guard lock(mutex_);
  json out = json::object();  // (a one-pair brace list would make an array)
  out["commands"] = json(std::vector<json>(commands_.rbegin(), commands_.rend()));
  return out;
}

json OperationsView::Events(const EventFilter& filter) const {
  std::lock_guard lock(mutex_);
  json out = json::array();
  for (auto it = events_.rbegin(); it != events_.rend() && out.size() < filter.limit; ++it) {
    if ((*it)["id"].get<std::uint64_t>() <= filter.after_id) break;  // ids grow along the deque
    if (filter.least_severity && SeverityRank(it->value("severity", std::string())).value_or(0) < *filter.least_severity) {
      continue;
    }
    if (filter.kind && it->value("kind", std::string()) != *filter.kind) continue;
    out.push_back(*it);
  }
  return {{"events", std::move(out)}, {"last_id", next_id_ - 1}, {"kept", events_.size()}, {"evicted", evicted_}};
}

json OperationsView::Alarms() const {
  std::lock_guard lock(mutex_);
  json all = json::array();
  std::uint64_t suppressed = 0;
  for (const auto& [shard, alarms] : alarms_) {
    for (const auto& alarm : alarms) all.push_back(alarm);
    suppressed += suppressed_.at(shard);
  }
  std::sort(all.begin(), all.end(), [](const json& a, const json& b) {
    return a.value("alarm_id", std::uint64_t{0}) < b.value("alarm_id", std::uint64_t{0});
  });
  const auto unacknowledged =
      std::count_if(all.begin(), all.end(), [](const json& a) { return !a.value("acknowledged", false); });
  return {{"alarms", std::move(all)}, {"suppressed", suppressed}, {"unacknowledged", unacknowledged}};
}

std::map<std::pair<std::string, std::string>, std::size_t> OperationsView::ActiveAlarms() const {
  std::lock_guard lock(mutex_);
  std::map<std::pair<std::string, std::string>, std::size_t> out;
  for (const auto& pair : alarm_kinds_) out[pair] = 0;
  for (const auto& [shard, alarms] : alarms_) {
    for (const auto& alarm : alarms) {
      if (alarm.value("active", false)) ++out[{alarm.value("kind", std::string()), alarm.value("severity", std::string())}];
    }
  }
  return out;
}

std::map<std::string, std::uint64_t> OperationsView::EventCounts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

}  // namespace swarmtwin::gateway
