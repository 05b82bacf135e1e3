#include "twin/service/query_answers.hpp"

#include "services/common/format.hpp"
#include "services/dds/request_reply.hpp"
#include "services/wire/twin_wire.hpp"
#include "twin/service/status_wire.hpp"

#include <algorithm>
#include <cmath>

namespace swarmtwin::twin {
namespace {

constexpr double kDefaultWindowM = 0.5;
constexpr std::size_t kDefaultLeastCovered = 5;

// ErrorCode travels as the IDL's ERROR_CODE_* constants: the two lists must agree.
static_assert(msg::ERROR_CODE_OK == static_cast<int>(ErrorCode::kOk));
static_assert(msg::ERROR_CODE_INVALID_ARGUMENT == static_cast<int>(ErrorCode::kInvalidArgument));
static_assert(msg::ERROR_CODE_NOT_FOUND == static_cast<int>(ErrorCode::kNotFound));
static_assert(msg::ERROR_CODE_TIMEOUT == static_cast<int>(ErrorCode::kTimeout));
static_assert(msg::ERROR_CODE_MIDDLEWARE == static_cast<int>(ErrorCode::kMiddleware));
static_assert(msg::ERROR_CODE_INTERNAL == static_cast<int>(ErrorCode::kInternal));

/// Numbers the replies as chunks 0..n-1 of n.
std::vector<msg::QueryReply> Chunked(std::vector<msg::QueryReply> replies) {
  for (std::size_t i = 0; i < replies.size(); ++i) {
    replies[i].chunk_index(static_cast<std::uint32_t>(i));
    replies[i].chunk_count(static_cast<std::uint32_t>(replies.size()));
  }
  return replies;
}

}  // namespace

msg::QueryReply BaseReply(const msg::QueryRequest& request) {
  msg::QueryReply reply;
  reply.client_id(request.client_id());
  reply.request_id(request.request_id());
  reply.kind(request.kind());
  reply.chunk_index(0);
  reply.chunk_count(1);
  reply.error_code(msg::ERROR_CODE_OK);
  return reply;
}

msg::QueryReply ErrorReply(const msg::QueryRequest& request, ErrorCode code, const std::string& message) {
  msg::QueryReply reply = BaseReply(request);
  reply.error_code(static_cast<std::int32_t>(code));
  reply.error_msg(message.substr(0, msg::MAX_ERROR_MSG));
  return reply;
}

std::vector<msg::QueryReply> AnswerRead(const msg::QueryRequest& request, std::mutex& mutex,
                                        const TwinModel& model, const ServiceStatus& service) {
  const std::string kind = dds::QueryKindName(request.kind());
  msg::QueryReply reply = BaseReply(request);
  switch (request.kind()) {
    case msg::QUERY_KIND_STATUS: {
      std::lock_guard lock(mutex);
      reply.status(StatusMsg(model.status(), service));
      return {reply};
    }
    case msg::QUERY_KIND_ROBOTS: {
      std::vector<RobotView> robots;
      {
        std::lock_guard lock(mutex);
        robots = model.robots();
      }
      std::vector<msg::QueryReply> replies;
      for (std::size_t i = 0; i < robots.size() || replies.empty(); i += msg::MAX_ROBOTS_PER_REPLY) {
        msg::QueryReply chunk = BaseReply(request);
        for (std::size_t j = i; j < std::min<std::size_t>(robots.size(), i + msg::MAX_ROBOTS_PER_REPLY); ++j) {
          chunk.robots().push_back(wire::ToMsg(robots[j].state));
          chunk.robots_lost().push_back(robots[j].lost);
        }
        replies.push_back(std::move(chunk));
      }
      return Chunked(std::move(replies));
    }
    case msg::QUERY_KIND_SOURCES: {
      std::vector<msg::ConfirmedSource> sources;
      {
        std::lock_guard lock(mutex);
        sources = SourcesMsg(model);
      }
      sources.resize(std::min<std::size_t>(sources.size(), msg::MAX_SOURCES_PER_REPLY));
      reply.sources(std::move(sources));
      return {reply};
    }
    case msg::QUERY_KIND_CERTAINTY_AT: {
      const Uv uv = wire::FromMsg(request.point());
      if (!uv.allFinite()) {
        throw Error(ErrorCode::kInvalidArgument, kind + ": point " + FormatVector(uv) + " must be finite");
      }
      std::lock_guard lock(mutex);
      if (!model.surface().Contains(uv)) {
        throw Error(ErrorCode::kInvalidArgument,
                    kind + ": point " + FormatVector(uv) + " is outside the surface, u in [0, " +
                        FormatNumber(model.surface().u_length_m()) + "], v in [0, " +
                        FormatNumber(model.surface().v_length_m()) + "]");
      }
      const auto certainty = model.CertaintyAtUv(uv);
      reply.certainty_known(certainty.has_value());
      reply.certainty(certainty.value_or(0.0));
      return {reply};
    }
    case msg::QUERY_KIND_REGION_COVERAGE: {
      std::lock_guard lock(mutex);
      reply.regions().push_back(RegionMsg(model.CoverageOf(wire::FromMsg(request.region()))));
      return {reply};
    }
    case msg::QUERY_KIND_LEAST_COVERED: {
      const double window = request.window_m() == 0.0 ? kDefaultWindowM : request.window_m();
      // A window below one cell means nothing and, by the number of windows, holds the model lock
      // for as long as the client likes (1e-300 m: without end).
      const double min_window = model.params().coverage.resolution_m;
      if (!(window >= min_window) || !std::isfinite(window)) {
        throw Error(ErrorCode::kInvalidArgument,
                    kind + ": window_m = " + FormatNumber(request.window_m()) + " is outside [" +
                        FormatNumber(min_window) + " (the map's resolution), inf); 0 = the default " +
                        FormatNumber(kDefaultWindowM));
      }
      const std::size_t k = request.k() == 0 ? kDefaultLeastCovered : request.k();
      if (k > msg::MAX_REGIONS_PER_REPLY) {
        throw Error(ErrorCode::kInvalidArgument,
                    kind + ": k = " + std::to_string(k) + " is outside [1, " +
                        std::to_string(msg::MAX_REGIONS_PER_REPLY) + "]");
      }
      std::lock_guard lock(mutex);
      for (const auto& region : model.LeastCovered(window, window / 2.0, k)) {
        reply.regions().push_back(RegionMsg(region));
      }
      return {reply};
    }
    case msg::QUERY_KIND_MAP_EXPORT: {
      std::string bytes;
      {
        std::lock_guard lock(mutex);
        bytes = model.ExportOt();
      }
      std::vector<msg::QueryReply> replies;
      for (std::size_t offset = 0; offset < bytes.size(); offset += msg::MAX_MAP_BYTES_PER_REPLY) {
        msg::QueryReply chunk = BaseReply(request);
        const std::size_t n = std::min<std::size_t>(msg::MAX_MAP_BYTES_PER_REPLY, bytes.size() - offset);
        chunk.map_bytes().assign(bytes.begin() + static_cast<std::ptrdiff_t>(offset),
                                 bytes.begin() + static_cast<std::ptrdiff_t>(offset + n));
        replies.push_back(std::move(chunk));
      }
      if (replies.empty()) replies.push_back(reply);
      return Chunked(std::move(replies));
    }
    case msg::QUERY_KIND_COMMAND:
    case msg::QUERY_KIND_ALARM_ACTION:
      throw Error(ErrorCode::kInternal, kind + ": not a read (the service applies it)");
    case msg::QUERY_KIND_EVENTS:
    case msg::QUERY_KIND_ALARMS:
    case msg::QUERY_KIND_COMMANDS:
      throw Error(ErrorCode::kInternal, kind + ": not a read of the model (AnswerOperations)");
  }
  throw Error(ErrorCode::kInvalidArgument,
              "query kind " + std::to_string(static_cast<int>(request.kind())) +
                  " is unknown; valid kinds are 0 (STATUS) to 11 (COMMANDS)");
}

std::vector<msg::QueryReply> AnswerOperations(const msg::QueryRequest& request, std::mutex& mutex,
                                              const OperationsMonitor& monitor, MissionId mission, ShardId shard) {
  std::vector<msg::QueryReply> replies;
  if (request.kind() == msg::QUERY_KIND_ALARMS) {
    msg::QueryReply reply = BaseReply(request);
    std::lock_guard lock(mutex);
    for (const Alarm& alarm : monitor.alarms()) reply.alarms().push_back(AlarmMsg(alarm));
    return {reply};
  }
  if (request.kind() == msg::QUERY_KIND_COMMANDS) {
    msg::QueryReply reply = BaseReply(request);
    std::lock_guard lock(mutex);
    if (request.command_id() != 0) {
      const CommandProgress* p = monitor.commands().Find(request.command_id());
      if (p == nullptr) {
        throw Error(ErrorCode::kNotFound, "COMMANDS: command_id = " + std::to_string(request.command_id()) +
                                              " is not among the twin's latest commands (swarmtwin commands lists them)");
      }
      reply.commands().push_back(CommandProgressMsg(*p, mission, shard));
    } else {
      for (const auto& p : monitor.commands().Recent(msg::COMMAND_HISTORY)) reply.commands().push_back(CommandProgressMsg(p, mission, shard));
    }
    return {reply};
  }
  if (request.kind() != msg::QUERY_KIND_EVENTS) {
    throw Error(ErrorCode::kInternal, dds::QueryKindName(request.kind()) + ": not an operations read");
  }
  std::vector<MissionEvent> events;
  {
    std::lock_guard lock(mutex);
    events = monitor.events().Since(request.since_seq(), monitor.events().capacity());
  }
  for (std::size_t i = 0; i < events.size(); i += msg::MAX_EVENTS_PER_REPLY) {
    msg::QueryReply chunk = BaseReply(request);
    for (std::size_t j = i; j < std::min(events.size(), i + msg::MAX_EVENTS_PER_REPLY); ++j) {
      chunk.events().push_back(EventMsg(events[j], mission, shard));
    }
    replies.push_back(std::move(chunk));
  }
  if (replies.empty()) replies.push_back(BaseReply(request));
  return Chunked(std::move(replies));
}

}  // namespace swarmtwin::twin
