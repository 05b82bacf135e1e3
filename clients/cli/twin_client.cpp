#include "clients/cli/twin_client.hpp"

#include "services/common/error.hpp"
#include "services/coverage/coverage_map.hpp"
#include "services/wire/shard_status.hpp"

#include <algorithm>
#include <tuple>
#include <cstdio>

namespace swarmtwin::cli {

int ResolvedDomain(const ConnectOptions& options) {
  return options.domain_id >= 0 ? options.domain_id : swarmtwin::dds::DefaultDomainId();
}

std::string ResolvedProfile(const ConnectOptions& options) {
  return options.profile_file.empty() ? swarmtwin::dds::DefaultProfileFile() : options.profile_file;
}

std::string DescribeConnection(const ConnectOptions& options) {
  return "DDS domain " + std::to_string(ResolvedDomain(options)) + " (profile " +
         ResolvedProfile(options) + ")";
}

TwinClient::TwinClient(const ConnectOptions& options) : options_(options) {
  swarmtwin::dds::ParticipantOptions participant_options;
  participant_options.profile_file = options.profile_file;
  participant_options.domain_id = options.domain_id;
  participant_options.name = "swarmtwin-cli";
  participant_ = std::make_unique<swarmtwin::dds::Participant>(participant_options);
  client_ = std::make_unique<swarmtwin::dds::QueryClient>(*participant_);
}

TwinClient::~TwinClient() {
  // The query endpoints belong to the participant: drop them first.
  client_.reset();
  participant_.reset();
}

std::vector<std::vector<msg::QueryReply>> TwinClient::Ask(msg::QueryRequest request) {
  const std::string what = swarmtwin::dds::QueryKindName(request.kind());
  auto shards = AskShards(std::move(request));
  for (const auto& replies : shards) {
    if (replies.front().error_code() != 0) Refused(replies.front(), what);
  }
  return shards;
}

std::vector<msg::QueryReply> TwinClient::AskAnyShard(msg::QueryRequest request) {
  const std::string what = swarmtwin::dds::QueryKindName(request.kind());
  auto replies = std::move(AskShards(std::move(request), false).front());
  if (replies.front().error_code() != 0) Refused(replies.front(), what);
  return replies;
}

void TwinClient::Refused(const msg::QueryReply& first, const std::string& what) {
  const int code = first.error_code();
  const ErrorCode error = code >= 1 && code <= 5 ? static_cast<ErrorCode>(code) : ErrorCode::kInternal;
  const std::string shard = first.shard_count() > 1 ? " (shard " + std::to_string(first.shard_index()) + ")" : "";
  throw TwinRefused(error, "the twin" + shard + " refused the " + what + " query (" + ToString(error) +
                               "): " + first.error_msg().to_string());
}

std::vector<std::vector<msg::QueryReply>> TwinClient::AskShards(msg::QueryRequest request, bool every_shard) {
  const std::string what = swarmtwin::dds::QueryKindName(request.kind());
  // Only reads of the model have a past: commands and the operations queries are of the present.
  const bool model_read = request.kind() < msg::QUERY_KIND_COMMAND;
  if (options_.at_mission_time_s && model_read) {
    request.at_time(true);
    request.at_mission_time_s(*options_.at_mission_time_s);
  }
  std::vector<std::vector<msg::QueryReply>> shards;
  try {
    if (every_shard) {
      shards = client_->RequestAllShards(request, options_.timeout);
    } else {
      shards.push_back(client_->Request(request, options_.timeout));
    }
  } catch (const Error& e) {
    if (e.code() != ErrorCode::kTimeout) throw;
    const double seconds = static_cast<double>(options_.timeout.count()) / 1000.0;
    char budget[32];
    std::snprintf(budget, sizeof budget, "%g s", seconds);
    // QueryClient names the environment's domain; this names the one actually used.
    const bool matched = client_->TwinMatched();
    const std::string message = e.what();
    const auto shards_at = message.find("; shards not complete");
    throw Error(ErrorCode::kTimeout,
                matched ? "a twin on " + DescribeConnection(options_) + " did not complete its reply to the " +
                              what + " query within " + budget +
                              (shards_at == std::string::npos ? "" : message.substr(shards_at))
                        : "no twin answered the " + what + " query on " + DescribeConnection(options_) +
                              " within " + budget +
                              " (is swarmtwin-twin running, on that domain and with that profile?)");
  }
  return shards;
}

msg::MissionStatus TwinClient::Status() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_STATUS);
  return MergedStatusOf(Ask(request));
}

msg::MissionStatus TwinClient::MergedStatusOf(const std::vector<std::vector<msg::QueryReply>>& shards) {
  std::vector<msg::MissionStatus> statuses;
  for (const auto& replies : shards) statuses.push_back(replies.front().status());
  // RequestAllShards returned every shard's reply, so none is missing.
  return wire::MergeShardStatuses(statuses).status;
}

// Every shard holds every robot and fuses every report (shard_status.hpp): the first shard's
// answer is the mission's, also while another shard is down (a gateway's robots' LOST flags stay
// current through a shard's outage).
TwinClient::Robots TwinClient::RobotList() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_ROBOTS);
  Robots out;
  for (const auto& chunk : AskAnyShard(request)) {
    for (std::size_t i = 0; i < chunk.robots().size(); ++i) {
      out.robots.push_back(chunk.robots()[i]);
      out.lost.push_back(i < chunk.robots_lost().size() && chunk.robots_lost()[i]);
    }
  }
  return out;
}

std::vector<msg::ConfirmedSource> TwinClient::Sources() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_SOURCES);
  return AskAnyShard(request).front().sources();
}

TwinClient::Certainty TwinClient::CertaintyAt(double u_m, double v_m) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_CERTAINTY_AT);
  request.point().u_m(u_m);
  request.point().v_m(v_m);
  // The point's cell is held by one shard at most: the one that knows it.
  for (const auto& replies : Ask(request)) {
    if (replies.front().certainty_known()) return {.known = true, .certainty = replies.front().certainty()};
  }
  return {};
}

msg::RegionCoverage TwinClient::RegionCoverage(double u_min_m, double u_max_m, double v_min_m,
                                               double v_max_m) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_REGION_COVERAGE);
  request.region().u_min_m(u_min_m);
  request.region().u_max_m(u_max_m);
  request.region().v_min_m(v_min_m);
  request.region().v_max_m(v_max_m);
  std::vector<msg::RegionCoverage> parts;
  for (const auto& replies : Ask(request)) {
    if (replies.front().regions().empty()) {
      throw Error(ErrorCode::kInternal, "the twin's REGION_COVERAGE reply holds no region");
    }
    parts.push_back(replies.front().regions().front());
  }
  return wire::MergeRegionCoverage(parts);
}

std::vector<msg::RegionCoverage> TwinClient::LeastCovered(std::uint32_t k, double window_m) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_LEAST_COVERED);
  request.k(k);
  request.window_m(window_m);
  const auto shards = Ask(request);
  if (shards.size() == 1) return shards.front().front().regions();
  // Each shard ranks the windows by its own cells; a window across a strip boundary is ranked
  // by each shard's part of it (SCALE.md §6).
  std::vector<msg::RegionCoverage> all;
  for (const auto& replies : shards) {
    for (const auto& region : replies.front().regions()) {
      if (region.cells() > 0) all.push_back(region);
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.covered_fraction() < b.covered_fraction();
  });
  if (all.size() > k) all.resize(k);
  return all;
}

std::string TwinClient::MapExport() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_MAP_EXPORT);
  std::vector<std::string> files;
  for (const auto& replies : Ask(request)) {
    std::string& bytes = files.emplace_back();
    for (const auto& chunk : replies) {
      bytes.append(reinterpret_cast<const char*>(chunk.map_bytes().data()), chunk.map_bytes().size());
    }
  }
  return files.size() == 1 ? files.front() : MergeShardOt(files);
}

msg::MissionStatus TwinClient::Command(msg::CommandKind kind) { return Issue(kind, "").status; }

TwinClient::Issued TwinClient::Issue(msg::CommandKind kind, const std::string& user) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_COMMAND);
  request.command(kind);
  request.user(user.substr(0, 63));
  const auto shards = Ask(request);
  Issued out{.status = MergedStatusOf(shards), .progress = {}};
  for (const auto& replies : shards) {
    for (const auto& p : replies.front().commands()) out.progress.push_back(p);
  }
  return out;
}

std::vector<msg::CommandProgress> TwinClient::Commands(std::uint64_t command_id) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_COMMANDS);
  request.command_id(command_id);
  std::vector<msg::CommandProgress> out;
  for (const auto& replies : Ask(request)) {
    for (const auto& p : replies.front().commands()) out.push_back(p);
  }
  return out;
}

std::vector<msg::MissionEvent> TwinClient::Events(const std::map<std::uint16_t, std::uint64_t>& after_seq) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_EVENTS);
  // One request for every shard: ask from the least seq any shard has, drop what a shard sent before.
  std::uint64_t since = after_seq.empty() ? 0 : UINT64_MAX;
  for (const auto& [shard, seq] : after_seq) since = std::min(since, seq);
  request.since_seq(since);
  std::vector<msg::MissionEvent> events;
  for (const auto& replies : Ask(request)) {
    const auto known = after_seq.find(replies.front().shard_index());
    const std::uint64_t after = known == after_seq.end() ? 0 : known->second;
    for (const auto& chunk : replies) {
      for (const auto& event : chunk.events()) {
        if (event.seq() > after) events.push_back(event);
      }
    }
  }
  std::stable_sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
    return std::make_tuple(a.wall_time_ns(), a.shard_index(), a.seq()) < std::make_tuple(b.wall_time_ns(), b.shard_index(), b.seq());
  });
  return events;
}

std::vector<msg::Alarm> TwinClient::Alarms() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_ALARMS);
  std::vector<msg::Alarm> alarms;
  for (const auto& replies : Ask(request)) {
    alarms.insert(alarms.end(), replies.front().alarms().begin(), replies.front().alarms().end());
  }
  std::sort(alarms.begin(), alarms.end(), [](const auto& a, const auto& b) { return a.alarm_id() < b.alarm_id(); });
  return alarms;
}

msg::Alarm TwinClient::AlarmAction(std::uint64_t alarm_id, msg::AlarmAction action, const std::string& user) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_ALARM_ACTION);
  request.alarm_id(alarm_id);
  request.alarm_action(action);
  request.user(user);
  // The shard that lists the alarm applies it; the others answer "not listed".
  const auto shards = AskShards(request);
  for (const auto& replies : shards) {
    if (replies.front().error_code() == 0 && !replies.front().alarms().empty()) return replies.front().alarms().front();
  }
  for (const auto& replies : shards) {
    if (replies.front().error_code() != msg::ERROR_CODE_NOT_FOUND) Refused(replies.front(), "ALARM_ACTION");
  }
  Refused(shards.front().front(), "ALARM_ACTION");
}

}  // namespace swarmtwin::cli
