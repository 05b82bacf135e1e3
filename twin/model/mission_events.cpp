#include "twin/model/mission_events.hpp"

#include "services/common/error.hpp"

#include <algorithm>
#include <array>

namespace swarmtwin {

namespace {
constexpr std::array<std::string_view, kSeverityCount> kSeverityNames{"info", "watch", "warning", "critical"};

// Cuts at kMaxEventText bytes without splitting a UTF-8 sequence.
std::string Bounded(std::string text) {
  if (text.size() <= kMaxEventText) return text;
  std::size_t end = kMaxEventText;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  text.resize(end);
  return text;
}
}  // namespace

std::string_view ToString(Severity severity) {
  const auto i = static_cast<std::size_t>(severity);
  return i < kSeverityNames.size() ? kSeverityNames[i] : "unknown";
}

std::optional<Severity> SeverityNamed(std::string_view name) {
  for (std::size_t i = 0; i < kSeverityNames.size(); ++i) {
    if (kSeverityNames[i] == name) return static_cast<Severity>(i);
  }
  return std::nullopt;
}

EventLog::EventLog(std::size_t capacity) : capacity_(capacity) {
  if (capacity == 0) ThrowInvalidArgument("EventLog: capacity = 0 is not valid; expected at least 1 event");
}

const MissionEvent& EventLog::Append(double mission_time_s, std::int64_t wall_time_ns, Severity severity,
                                     std::string kind, std::uint64_t subject, std::string message) {
  if (events_.size() == capacity_) {
    events_.pop_front();
    ++evicted_;
  }
  events_.push_back({.seq = next_seq_++,
                     .mission_time_s = mission_time_s,
                     .wall_time_ns = wall_time_ns,
                     .severity = severity,
                     .kind = std::move(kind),
                     .subject = subject,
                     .message = Bounded(std::move(message))});
  return events_.back();
}

std::vector<MissionEvent> EventLog::Since(std::uint64_t after_seq, std::size_t max) const {
  // Seqs are consecutive: the first kept event with seq > after_seq is found by arithmetic.
  std::vector<MissionEvent> out;
  if (events_.empty() || after_seq >= events_.back().seq) return out;
  const std::uint64_t first = events_.front().seq;
  const std::size_t begin = after_seq < first ? 0 : static_cast<std::size_t>(after_seq - first + 1);
  const std::size_t end = std::min(events_.size(), begin + max);
  out.assign(events_.begin() + static_cast<std::ptrdiff_t>(begin), events_.begin() + static_cast<std::ptrdiff_t>(end));
  return out;
}

}  // namespace swarmtwin
