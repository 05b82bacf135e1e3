#pragma once
/// The gateway's view of the mission's events and alarms (swarmtwin/twin/event and
/// swarmtwin/twin/alarms, in the JSON shapes of clients/cli/wire_json.hpp), for /api/events,
/// /api/alarms and /metrics. DDS-free: the adapter feeds it.
///
/// Events of every shard are numbered by the gateway in arrival order ("id": 1, 2, ...), so that a
/// page asks for what is new with one number; the latest `capacity` are kept. An event heard twice
/// (a shard's transient-local history replayed to a reconnecting reader) is kept once: (shard,
/// seq, wall_time_ns) names it. Alarms are kept per shard, whole, as the twin last published them;
/// commands' progress as the latest record per (command_id, shard), for the latest 64 commands.
/// Thread-safe (one mutex).

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace swarmtwin::gateway {

struct EventFilter {
  std::uint64_t after_id{0};               ///< only events with a larger id
  std::optional<int> least_severity;       ///< 0 info .. 3 critical
  std::optional<std::string> kind;
  std::size_t limit{200};
};

class OperationsView {
 public:
  explicit OperationsView(std::size_t capacity = 2048) : capacity_(capacity) {}

  /// One event (ToJson(msg::MissionEvent)); returns false for one already kept.
  bool OnEvent(nlohmann::json event);
  /// A shard's whole alarm list (an array of ToJson(msg::Alarm)).
  void OnAlarms(std::uint16_t shard, nlohmann::json alarms, std::uint64_t suppressed);

  /// A command's progress (ToJson(msg::CommandProgress)): replaces the earlier record of it.
  void OnCommandProgress(nlohmann::json progress);
  /// {"commands": [newest first; each shard's record of a command]}.
  nlohmann::json Commands() const;
  /// {"events": [newest first, each with "id"], "last_id", "kept", "evicted"}.
  nlohmann::json Events(const EventFilter& filter) const;
  /// {"alarms": [by alarm_id, each with "shard"], "suppressed", "unacknowledged"}.
  nlohmann::json Alarms() const;
  /// Listed alarms whose condition holds, by (kind, severity), for swarmtwin_alarm_active; 0 for
  /// a pair listed before and no longer active (so that an alerting rule sees it resolve).
  std::map<std::pair<std::string, std::string>, std::size_t> ActiveAlarms() const;
  /// Events heard, by severity name, for swarmtwin_events_total.
  std::map<std::string, std::uint64_t> EventCounts() const;

  /// 0 for "info" .. 3 for "critical"; nullopt for another name.
  static std::optional<int> SeverityRank(const std::string& name);

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<nlohmann::json> events_;
  std::set<std::tuple<std::uint16_t, std::uint64_t, std::string>> seen_;  // of the kept events
  std::uint64_t next_id_{1};
  std::uint64_t evicted_{0};
  std::map<std::string, std::uint64_t> counts_;
  std::map<std::uint16_t, nlohmann::json> alarms_;
  std::map<std::uint16_t, std::uint64_t> suppressed_;
  std::set<std::pair<std::string, std::string>> alarm_kinds_;
  std::deque<nlohmann::json> commands_;  // oldest first, one per (command_id, shard)  // (kind, severity) ever listed: 0 when none is active
};

}  // namespace swarmtwin::gateway
