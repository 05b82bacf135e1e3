#include "clients/cli/twin_client.hpp"

#include "services/common/error.hpp"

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

std::vector<msg::QueryReply> TwinClient::Ask(msg::QueryRequest request) {
  const std::string what = swarmtwin::dds::QueryKindName(request.kind());
  std::vector<msg::QueryReply> replies;
  try {
    replies = client_->Request(request, options_.timeout);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::kTimeout) throw;
    const double seconds = static_cast<double>(options_.timeout.count()) / 1000.0;
    char budget[32];
    std::snprintf(budget, sizeof budget, "%g s", seconds);
    // QueryClient names the environment's domain; this names the one actually used.
    const bool matched = client_->TwinMatched();
    throw Error(ErrorCode::kTimeout,
                matched ? "a twin on " + DescribeConnection(options_) + " did not complete its reply to the " +
                              what + " query within " + budget
                        : "no twin answered the " + what + " query on " + DescribeConnection(options_) +
                              " within " + budget +
                              " (is swarmtwin-twin running, on that domain and with that profile?)");
  }
  if (replies.empty()) {
    throw Error(ErrorCode::kInternal, "the twin sent no reply chunk to the " + what + " query");
  }
  const msg::QueryReply& first = replies.front();
  if (first.error_code() != 0) {
    const int code = first.error_code();
    const ErrorCode error =
        code >= 1 && code <= 5 ? static_cast<ErrorCode>(code) : ErrorCode::kInternal;
    throw TwinRefused(error, "the twin refused the " + what + " query (" + ToString(error) +
                           "): " + first.error_msg().to_string());
  }
  return replies;
}

msg::MissionStatus TwinClient::Status() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_STATUS);
  return Ask(request).front().status();
}

TwinClient::Robots TwinClient::RobotList() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_ROBOTS);
  Robots out;
  for (const auto& chunk : Ask(request)) {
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
  return Ask(request).front().sources();
}

TwinClient::Certainty TwinClient::CertaintyAt(double u_m, double v_m) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_CERTAINTY_AT);
  request.point().u_m(u_m);
  request.point().v_m(v_m);
  const msg::QueryReply reply = Ask(request).front();
  return {.known = reply.certainty_known(), .certainty = reply.certainty()};
}

msg::RegionCoverage TwinClient::RegionCoverage(double u_min_m, double u_max_m, double v_min_m,
                                               double v_max_m) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_REGION_COVERAGE);
  request.region().u_min_m(u_min_m);
  request.region().u_max_m(u_max_m);
  request.region().v_min_m(v_min_m);
  request.region().v_max_m(v_max_m);
  const msg::QueryReply reply = Ask(request).front();
  if (reply.regions().empty()) {
    throw Error(ErrorCode::kInternal, "the twin's REGION_COVERAGE reply holds no region");
  }
  return reply.regions().front();
}

std::vector<msg::RegionCoverage> TwinClient::LeastCovered(std::uint32_t k, double window_m) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_LEAST_COVERED);
  request.k(k);
  request.window_m(window_m);
  return Ask(request).front().regions();
}

std::string TwinClient::MapExport() {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_MAP_EXPORT);
  std::string bytes;
  for (const auto& chunk : Ask(request)) {
    bytes.append(reinterpret_cast<const char*>(chunk.map_bytes().data()), chunk.map_bytes().size());
  }
  return bytes;
}

msg::MissionStatus TwinClient::Command(msg::CommandKind kind) {
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_COMMAND);
  request.command(kind);
  return Ask(request).front().status();
}

}  // namespace swarmtwin::cli
