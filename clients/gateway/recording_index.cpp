#include "clients/gateway/recording_index.hpp"

#include "clients/cli/wire_json.hpp"
#include "clients/gateway/dds_adapter.hpp"
#include "services/common/error.hpp"
#include "services/dds/raw_endpoint.hpp"
#include "services/history/recording_file.hpp"

#include <algorithm>

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;
using Kind = IndexedMessage::Kind;

// What a kept message costs in memory, roughly: a JSON document takes about six times its CDR
// bytes (nodes and strings; a robot state of 150 B is about 1 KB), a tile its cells; plus the entry.
std::size_t CostOf(const IndexedMessage& m, std::size_t cdr_bytes) {
  return sizeof(IndexedMessage) + (m.kind == Kind::kTile ? m.tile.certainty.size() : 6 * cdr_bytes);
}
}  // namespace

bool RecordingIndex::Refresh() {
  std::lock_guard lock(mutex_);
  const std::size_t before = messages_.size();
  if (complete_) return false;
  RefreshLocked();
  return messages_.size() != before;
}

void RecordingIndex::RefreshLocked() {
  const history::RecordingFile recording(file_);
  const auto& reader = recording.reader();
  if (messages_.empty() && chunks_read_ == 0) {
    scenario_ = recording.Header("scenario");
    try {
      mission_id_ = static_cast<std::uint32_t>(std::stoul(recording.Header("mission_id")));
    } catch (const std::exception&) {
      mission_id_ = 0;  // the status carries it as well
    }
  }
  complete_ = reader.complete();
  const std::size_t chunks = reader.chunks().size();
  if (chunks <= chunks_read_) return;
  std::vector<IndexedMessage> added;
  std::size_t added_bytes = 0;
  double clock = clock_s_;
  recording.ForEach(
      [&](const history::Recorded& r) {
        clock = r.mission_time_s;
        IndexedMessage m;
        const auto bytes = r.message->data;
        switch (r.channel->topic) {
          case dds::TopicId::kStatus: {
            const auto s = dds::DecodeRaw<msg::MissionStatus>(bytes);
            if (!s) return true;
            m.kind = Kind::kStatus;
            m.json = cli::ToJson(view_.OnStatus(*s));
            break;
          }
          case dds::TopicId::kRobotState: {
            const auto* robot = std::get_if<msg::RobotState>(r.decoded);
            if (!robot) return true;
            m.kind = Kind::kRobot;
            m.key = robot->robot_id();
            m.json = cli::ToJson(*robot, false);
            break;
          }
          case dds::TopicId::kConfirmedSource: {
            const auto s = dds::DecodeRaw<msg::ConfirmedSource>(bytes);
            if (!s) return true;
            m.kind = Kind::kSource;
            m.key = s->source_id();
            m.json = cli::ToJson(*s);
            break;
          }
          case dds::TopicId::kCoverageTile: {
            const auto t = dds::DecodeRaw<msg::CoverageTile>(bytes);
            if (!t) return true;
            const auto merged = view_.OnTile(*t);
            if (!merged) return true;
            m.kind = Kind::kTile;
            m.key = merged->tile_id();
            m.tile = ToTileData(*merged);
            break;
          }
          default: return true;  // samples, niche messages, reports, commands, queries
        }
        // Both clocks run forward in file order (a listener thread's receive time can trail
        // another's by microseconds).
        last_log_ns_ = std::max(last_log_ns_, r.message->log_time_ns);
        last_mission_s_ = std::max(last_mission_s_, m.kind == Kind::kStatus ? m.json.value("elapsed_s", 0.0) : clock);
        m.log_ns = last_log_ns_;
        m.mission_s = last_mission_s_;
        added_bytes += CostOf(m, bytes.size());
        if (bytes_ + added_bytes > max_bytes_) {
          ThrowInvalidArgument(file_.string() + ": the timeline's messages need more than " +
                               std::to_string(max_bytes_ >> 20) +
                               " MiB (--max-timeline-mib); expected a larger bound or a shorter recording part");
        }
        added.push_back(std::move(m));
        return true;
      },
      mcap::Position{chunks_read_, 0}, clock_s_);
  // Only now, so that a damaged chunk leaves the index as it was.
  for (auto& m : added) {
    const std::size_t at = messages_.size();
    if (m.kind == Kind::kStatus) {
      statuses_.push_back(at);
      mission_id_ = m.json.value("mission_id", mission_id_);
    }
    by_key_[{m.kind, m.key}].push_back(at);
    messages_.push_back(std::move(m));
  }
  bytes_ += added_bytes;
  chunks_read_ = chunks;
  clock_s_ = clock;
}

RecordingRange RecordingIndex::range() const {
  std::lock_guard lock(mutex_);
  RecordingRange r{.mission_id = mission_id_, .scenario = scenario_, .complete = complete_, .messages = messages_.size()};
  if (!messages_.empty()) {
    r.start_ns = messages_.front().log_ns;
    r.end_ns = messages_.back().log_ns;
    r.start_s = messages_.front().mission_s;
    r.end_s = messages_.back().mission_s;
  }
  return r;
}

std::ptrdiff_t RecordingIndex::PlaceAtMissionTime(double t_s) const {
  std::lock_guard lock(mutex_);
  const auto it = std::upper_bound(messages_.begin(), messages_.end(), t_s,
                                   [](double t, const IndexedMessage& m) { return t < m.mission_s; });
  return (it - messages_.begin()) - 1;
}

std::ptrdiff_t RecordingIndex::PlaceAtLogTime(std::uint64_t t_ns) const {
  std::lock_guard lock(mutex_);
  const auto it = std::upper_bound(messages_.begin(), messages_.end(), t_ns,
                                   [](std::uint64_t t, const IndexedMessage& m) { return t < m.log_ns; });
  return (it - messages_.begin()) - 1;
}

std::vector<std::size_t> RecordingIndex::LatestLocked(std::ptrdiff_t place, std::ptrdiff_t since) const {
  std::vector<std::size_t> out;
  if (place < 0) return out;
  const auto last = static_cast<std::size_t>(std::min<std::ptrdiff_t>(place, std::ssize(messages_) - 1));
  for (const auto& [key, indices] : by_key_) {
    const auto it = std::upper_bound(indices.begin(), indices.end(), last);
    if (it == indices.begin()) continue;
    const std::size_t latest = *std::prev(it);
    if (static_cast<std::ptrdiff_t>(latest) > since) out.push_back(latest);
  }
  std::sort(out.begin(), out.end());
  return out;
}

json RecordingIndex::Picture(std::ptrdiff_t place, std::optional<std::ptrdiff_t> since) const {
  std::lock_guard lock(mutex_);
  json out{{"status", nullptr}, {"robots", json::array()}, {"sources", json::array()}, {"tiles", json::array()}};
  // The status is always the latest: it is what the page's figures show.
  const auto status = std::upper_bound(statuses_.begin(), statuses_.end(), place,
                                       [](std::ptrdiff_t p, std::size_t i) { return p < static_cast<std::ptrdiff_t>(i); });
  if (status != statuses_.begin()) out["status"] = messages_[*std::prev(status)].json;
  for (const std::size_t i : LatestLocked(place, since.value_or(-1))) {
    const IndexedMessage& m = messages_[i];
    switch (m.kind) {
      case Kind::kStatus: break;
      case Kind::kRobot: out["robots"].push_back(m.json); break;
      case Kind::kSource: out["sources"].push_back(m.json); break;
      case Kind::kTile: out["tiles"].push_back(ToJson(m.tile)); break;
    }
  }
  return out;
}

json RecordingIndex::Chart(std::ptrdiff_t place, std::size_t max_points) const {
  std::lock_guard lock(mutex_);
  const auto end = std::upper_bound(statuses_.begin(), statuses_.end(), place,
                                    [](std::ptrdiff_t p, std::size_t i) { return p < static_cast<std::ptrdiff_t>(i); });
  const std::size_t n = static_cast<std::size_t>(end - statuses_.begin());
  const std::size_t step = std::max<std::size_t>(1, (n + max_points - 1) / std::max<std::size_t>(1, max_points));
  json points = json::array();
  for (std::size_t k = 0; k < n; k += step) {
    const json& s = messages_[statuses_[k]].json;
    points.push_back({s.value("elapsed_s", 0.0), s.value("coverage_fraction", 0.0), s.value("sources_confirmed", 0)});
  }
  if (n > 0 && (n - 1) % step != 0) {  // the chart ends at the picture's own status
    const json& s = messages_[statuses_[n - 1]].json;
    points.push_back({s.value("elapsed_s", 0.0), s.value("coverage_fraction", 0.0), s.value("sources_confirmed", 0)});
  }
  return {{"mission_id", mission_id_},
          {"columns", {"elapsed_s", "coverage_fraction", "sources_confirmed"}},
          {"points", std::move(points)}};
}

void RecordingIndex::ForEach(std::ptrdiff_t from, std::ptrdiff_t to,
                             const std::function<void(const IndexedMessage&)>& visit) const {
  std::lock_guard lock(mutex_);
  const std::ptrdiff_t last = std::min<std::ptrdiff_t>(to, std::ssize(messages_) - 1);
  for (std::ptrdiff_t i = std::max<std::ptrdiff_t>(from + 1, 0); i <= last; ++i) visit(messages_[static_cast<std::size_t>(i)]);
}

void RecordingIndex::ForEachLatest(std::ptrdiff_t place, const std::function<void(const IndexedMessage&)>& visit) const {
  std::lock_guard lock(mutex_);
  for (const std::size_t i : LatestLocked(place, -1)) visit(messages_[i]);
}

std::size_t RecordingIndex::ForEachOfKeyInLogRange(Kind kind, std::uint32_t key, std::uint64_t start_ns,
                                                   std::uint64_t end_ns, std::size_t max,
                                                   const std::function<void(const IndexedMessage&)>& visit) const {
  std::lock_guard lock(mutex_);
  const auto found = by_key_.find({kind, key});
  if (found == by_key_.end() || start_ns > end_ns) return 0;
  const auto& indices = found->second;
  // A key's log times are non-decreasing (the running maximum of RefreshLocked), so both ends
  // are binary searches.
  const auto first = std::lower_bound(indices.begin(), indices.end(), start_ns,
                                      [&](std::size_t i, std::uint64_t t) { return messages_[i].log_ns < t; });
  const auto last = std::upper_bound(first, indices.end(), end_ns,
                                     [&](std::uint64_t t, std::size_t i) { return t < messages_[i].log_ns; });
  const auto count = static_cast<std::size_t>(last - first);
  const auto visited = std::min(count, max);
  for (auto it = first; it != first + static_cast<std::ptrdiff_t>(visited); ++it) visit(messages_[*it]);
  return count;
}

bool RecordingIndex::LatestOfKeyAtLogTime(Kind kind, std::uint32_t key, std::uint64_t end_ns,
                                          const std::function<void(const IndexedMessage&)>& visit) const {
  std::lock_guard lock(mutex_);
  const auto found = by_key_.find({kind, key});
  if (found == by_key_.end()) return false;
  const auto& indices = found->second;
  const auto after = std::upper_bound(indices.begin(), indices.end(), end_ns,
                                      [&](std::uint64_t t, std::size_t i) { return t < messages_[i].log_ns; });
  if (after == indices.begin()) return false;
  visit(messages_[*std::prev(after)]);
  return true;
}

}  // namespace swarmtwin::gateway
