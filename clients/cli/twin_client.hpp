#pragma once
/// The CLI's connection to a running twin: one DDS participant (profile and domain from the
/// command line or the environment) and one QueryClient, with typed calls for every QueryKind.
/// Every call is bounded by the timeout given at construction.

#include "services/dds/participant.hpp"
#include "services/common/error.hpp"
#include "services/dds/request_reply.hpp"

#include <chrono>
#include <map>
#include <optional>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace swarmtwin::cli {

/// An error reply of the twin (error_code != 0): code and message are the twin's.
class TwinRefused : public Error {
 public:
  using Error::Error;
};

/// How to reach the twin. Empty / negative fields fall back to the environment
/// ($SWARMTWIN_DDS_PROFILE, $SWARMTWIN_DOMAIN_ID) and then to the loopback defaults.
struct ConnectOptions {
  std::string profile_file;
  int domain_id{-1};
  std::chrono::milliseconds timeout{std::chrono::seconds(5)};
  /// Read queries ask for this mission time (s) instead of the present: the twin answers from
  /// its recording (swarmtwin-twin --history FILE). Commands are never sent with it.
  std::optional<double> at_mission_time_s;
};

/// The domain id that options resolve to.
/// @throws swarmtwin::Error (kInvalidArgument) if $SWARMTWIN_DOMAIN_ID is malformed.
int ResolvedDomain(const ConnectOptions& options);
/// The profile file that options resolve to.
std::string ResolvedProfile(const ConnectOptions& options);
/// "DDS domain 0 (profile /path/fastdds-loopback.xml)": names where the CLI looked.
std::string DescribeConnection(const ConnectOptions& options);

/// A twin sharded by region (swarmtwin-twin --shard K/M) is one twin to every call: each asks
/// every shard and merges the answers (the status by services/wire/shard_status.hpp, the map
/// export by MergeShardOt, a point's certainty from the shard that holds its cell, a region's
/// coverage by MergeRegionCoverage); robots and sources, which every shard holds alike, come
/// from the first shard to answer (so also while another is down). The least-covered windows of a sharded twin are each shard's own ranking of
/// the windows over its cells, merged: a window across a strip boundary is ranked by the part of
/// it each shard holds.
/// Not thread-safe (one command uses it from one thread).
class TwinClient {
 public:
  /// Creates the participant. @throws swarmtwin::Error (kNotFound, kMiddleware) as
  /// dds::Participant.
  explicit TwinClient(const ConnectOptions& options);
  ~TwinClient();

  msg::MissionStatus Status();
  /// Every robot the twin knows, with `robots_lost` folded in as the parallel vector `lost`.
  struct Robots {
    std::vector<msg::RobotState> robots;
    std::vector<bool> lost;
  };
  Robots RobotList();
  std::vector<msg::ConfirmedSource> Sources();
  /// certainty_known and certainty of the CERTAINTY_AT reply.
  struct Certainty {
    bool known{false};
    double certainty{0.0};
  };
  Certainty CertaintyAt(double u_m, double v_m);
  msg::RegionCoverage RegionCoverage(double u_min_m, double u_max_m, double v_min_m, double v_max_m);
  /// window_m 0: the twin's default window.
  std::vector<msg::RegionCoverage> LeastCovered(std::uint32_t k, double window_m);
  /// The MAP_EXPORT chunks concatenated in chunk order: an OctoMap .ot file.
  std::string MapExport();
  /// Applies a command; returns the status after it.
  msg::MissionStatus Command(msg::CommandKind kind);
  /// Applies a command as `user` (empty: the twin names the client); returns the status after it
  /// and every shard's progress record of it (its id, the stages passed so far).
  struct Issued {
    msg::MissionStatus status;
    std::vector<msg::CommandProgress> progress;
  };
  Issued Issue(msg::CommandKind kind, const std::string& user);
  /// Every shard's progress of command `command_id` (0: every shard's latest commands, newest first).
  std::vector<msg::CommandProgress> Commands(std::uint64_t command_id);
  /// The events every shard keeps with seq > after_seq[shard] (0 for a shard not in the map),
  /// ordered by wall time, then shard, then seq.
  std::vector<msg::MissionEvent> Events(const std::map<std::uint16_t, std::uint64_t>& after_seq);
  /// Every shard's listed alarms, by alarm id (a sharded twin's shards number them apart).
  std::vector<msg::Alarm> Alarms();
  /// Acknowledges, shelves or unshelves alarm `alarm_id` as `user`; returns the alarm after it.
  /// @throws TwinRefused with the twin's reason (no such alarm, not an operator, ...) when no
  /// shard applied it.
  msg::Alarm AlarmAction(std::uint64_t alarm_id, msg::AlarmAction action, const std::string& user);

  swarmtwin::dds::Participant& participant() { return *participant_; }
  const ConnectOptions& options() const { return options_; }

 private:
  /// Sends the request and returns every chunk of every shard's reply (one shard for a twin that
  /// is not sharded), by shard.
  /// @throws swarmtwin::Error (kTimeout) naming the query, where the CLI looked and the shards
  /// missing, when the twin did not answer in time; TwinRefused (the reply's code) with the
  /// twin's message for an error reply of any shard.
  std::vector<std::vector<msg::QueryReply>> Ask(msg::QueryRequest request);
  /// Ask for what every shard holds alike (robots, sources): the first shard's reply to complete,
  /// so that a shard that is down holds nothing up. @throws as Ask.
  std::vector<msg::QueryReply> AskAnyShard(msg::QueryRequest request);
  /// Ask (every_shard) or AskAnyShard without turning error replies into exceptions.
  std::vector<std::vector<msg::QueryReply>> AskShards(msg::QueryRequest request, bool every_shard = true);
  /// @throws TwinRefused for the error reply `first`.
  [[noreturn]] static void Refused(const msg::QueryReply& first, const std::string& what);
  static msg::MissionStatus MergedStatusOf(const std::vector<std::vector<msg::QueryReply>>& shards);

  ConnectOptions options_;
  std::unique_ptr<swarmtwin::dds::Participant> participant_;
  std::unique_ptr<swarmtwin::dds::QueryClient> client_;
};

}  // namespace swarmtwin::cli
