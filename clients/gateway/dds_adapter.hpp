#pragma once
/// The gateway's one DDS adapter: it reads the twin's topics (status, coverage tiles, confirmed
/// sources) and the robots' state topic, turns each sample into the CLI's JSON shape
/// (clients/cli/wire_json.hpp) and hands it to GatewayCore; and it answers the core's queries
/// and commands through the twin's request/reply (clients/cli/twin_client.hpp), like every other
/// client. It holds no mission state of its own.
///
/// Threads: the readers' callbacks run on Fast DDS threads and only call GatewayCore::On*
/// (which never wait). The status topic is read by a thread of its own (wire::StatusTopicReader,
/// at least every 100 ms), which follows each shard's writer liveliness and re-sends the merged
/// status when a shard goes missing or is merged again. One more thread asks the twin for the
/// robots' LOST flags once per second, and re-sends the status when a shard (or the twin) falls
/// silent or is heard again. TwinPort calls come from the web server's threads (QueryClient is
/// thread-safe).

#include "clients/cli/twin_client.hpp"
#include "clients/gateway/gateway_core.hpp"
#include "clients/gateway/shard_view.hpp"
#include "services/dds/endpoint.hpp"

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

namespace swarmtwin::gateway {

/// A coverage tile of the wire in the channels' form.
TileData ToTileData(const msg::CoverageTile& tile);

class DdsTwinAdapter final : public TwinPort {
 public:
  /// Creates the participant and the query client. @throws swarmtwin::Error as cli::TwinClient.
  explicit DdsTwinAdapter(const cli::ConnectOptions& options);
  ~DdsTwinAdapter() override;
  DdsTwinAdapter(const DdsTwinAdapter&) = delete;
  DdsTwinAdapter& operator=(const DdsTwinAdapter&) = delete;

  /// Starts the topic readers and the LOST poll, all feeding core (which must outlive Detach()).
  void Attach(GatewayCore& core);
  /// Stops the readers and the poll. Idempotent; the destructor calls it.
  void Detach();

  nlohmann::json Status() override;
  nlohmann::json Robots() override;
  nlohmann::json Sources() override;
  std::string MapExport() override;
  nlohmann::json Command(const std::string& kind) override;
  std::vector<Matched> MatchedEndpoints() override;
  nlohmann::json AlarmAction(std::uint64_t alarm_id, const std::string& action, const std::string& user) override;

 private:
  void PollLost();
  void FollowStatus();

  cli::TwinClient client_;
  ShardView view_;
  GatewayCore* core_{nullptr};
  std::unique_ptr<wire::StatusTopicReader> status_;
  std::unique_ptr<dds::Reader<msg::RobotState>> robots_;
  std::unique_ptr<dds::Reader<msg::ConfirmedSource>> sources_;
  std::unique_ptr<dds::Reader<msg::CoverageTile>> tiles_;
  std::unique_ptr<dds::Reader<msg::MissionEvent>> events_;
  std::unique_ptr<dds::Reader<msg::AlarmList>> alarms_;
  std::unique_ptr<dds::Reader<msg::CommandProgress>> commands_;
  std::mutex poll_mutex_;
  std::condition_variable poll_cv_;
  bool stop_{false};  // guarded by poll_mutex_
  std::atomic<bool> status_stop_{false};
  std::thread poll_;
  std::thread status_thread_;
};

}  // namespace swarmtwin::gateway
