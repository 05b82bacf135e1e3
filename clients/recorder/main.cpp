// swarmtwin-recorder: records every swarmtwin topic of a mission to MCAP. See clients/recorder/README.md.
#include "clients/recorder/recording.hpp"
#include "services/common/command_line.hpp"
#include "services/common/error.hpp"
#include "services/dds/participant.hpp"
#include "services/dds/raw_endpoint.hpp"
#include "services/dds/shutdown.hpp"

#include "idl/idl_text.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

using namespace swarmtwin;

namespace {

std::uint64_t WallNs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

/// "01.0f.…|0.0.1.3": the writer GUID as Fast DDS prints it.
std::string GuidText(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::string out;
  char byte[4];
  for (std::size_t i = 0; i < guid.guidPrefix.size; ++i) {
    std::snprintf(byte, sizeof byte, i == 0 ? "%02x" : ".%02x", guid.guidPrefix.value[i]);
    out += byte;
  }
  out += '|';
  for (std::size_t i = 0; i < guid.entityId.size; ++i) {
    std::snprintf(byte, sizeof byte, i == 0 ? "%x" : ".%x", guid.entityId.value[i]);
    out += byte;
  }
  return out;
}

struct Item {
  swarmtwin::dds::TopicId topic;
  std::string guid;
  std::uint64_t sequence;
  std::uint64_t receive_ns;
  std::uint64_t source_ns;
  std::vector<std::uint8_t> bytes;
};

/// Between the middleware's listener threads and the one writer thread, bounded in bytes: a
/// recorder that cannot keep up drops (and counts) rather than slow the mission's writers down.
class Queue {
 public:
  explicit Queue(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  void Push(Item item) {
    std::lock_guard lock(mutex_);
    if (bytes_ + item.bytes.size() > max_bytes_) {
      ++dropped_;
      return;
    }
    bytes_ += item.bytes.size();
    items_.push_back(std::move(item));
    cv_.notify_one();
  }
  /// Everything queued, waiting up to `timeout` for the first item.
  std::deque<Item> PopAll(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return !items_.empty(); });
    std::deque<Item> out;
    out.swap(items_);
    bytes_ = 0;
    return out;
  }
  std::uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> items_;
  std::size_t bytes_{0};
  std::size_t max_bytes_;
  std::uint64_t dropped_{0};
};

}  // namespace

int main(int argc, char** argv) {
  ShutdownSignal::Install();
  CLI::App app{
      "swarmtwin-recorder: records every swarmtwin topic of a mission (robot states, sample batches,\n"
      "source reports, niche messages, twin status, confirmed sources, coverage tiles, mission\n"
      "commands) to an MCAP file, each message the CDR bytes as received. Stops on SIGINT/SIGTERM\n"
      "and then closes the file (summary, footer, fsync)."};
  std::string out;
  std::string scenario;
  std::uint32_t mission_id = 1;
  double max_mib = 0;
  double max_duration_s = 0;
  double chunk_kib = 1024;
  int zstd_level = 3;
  double flush_s = 1.0;
  double queue_mib = 64;
  bool with_queries = false;
  std::string security_dir;
  std::string identity = "monitor-1";
  app.add_option("--out", out, "the MCAP file to write (rotated parts get -001, -002, ... before .mcap)")->required();
  app.add_option("--scenario", scenario,
                 "the mission's scenario file (its name and absolute path go into the file's metadata, for "
                 "swarmtwin --recording), or only a name");
  app.add_option("--mission-id", mission_id, "the mission id, kept in the file's metadata")->capture_default_str();
  app.add_option("--max-mib", max_mib, "start the next file past this size (MiB; 0: never)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  app.add_option("--max-duration", max_duration_s, "start the next file after this long (s; 0: never)")
      ->check(CLI::Range(0.0, 1e7))->capture_default_str();
  app.add_option("--chunk-kib", chunk_kib, "MCAP chunk size before compression (KiB)")
      ->check(CLI::Range(1.0, 65536.0))->capture_default_str();
  app.add_option("--zstd-level", zstd_level, "zstd level of the chunks (0: uncompressed)")
      ->check(CLI::Range(0, 19))->capture_default_str();
  app.add_option("--flush-interval", flush_s,
                 "close the open chunk at least this often (s): a SIGKILL loses at most this much")
      ->check(CLI::Range(0.05, 3600.0))->capture_default_str();
  app.add_option("--queue-mib", queue_mib,
                 "bound of the received data waiting to be written (MiB); beyond it samples are dropped and counted")
      ->check(CLI::Range(1.0, 4096.0))->capture_default_str();
  app.add_flag("--with-queries", with_queries, "also record query requests and replies");
  app.add_option("--security", security_dir,
                 "DDS Security: the mission PKI (default: $SWARMTWIN_SECURITY_DIR; none: off)");
  app.add_option("--identity", identity, "the PKI identity to record as (a monitor can read every topic, write none)")
      ->capture_default_str();
  if (const auto code = ParseCommandLine(app, argc, argv)) return *code;

  try {
    recorder::RecordingOptions options;
    options.path = out;
    options.max_bytes = static_cast<std::uint64_t>(max_mib * 1024 * 1024);
    options.max_duration = std::chrono::seconds(static_cast<std::int64_t>(max_duration_s));
    options.chunk_bytes = static_cast<std::size_t>(chunk_kib * 1024);
    options.zstd_level = zstd_level;
    options.idl_text = idl::kIdlText;
    options.header = {{"version", SWARMTWIN_VERSION},
                      {"idl_sha256", idl::kIdlSha256},
                      {"scenario", std::filesystem::path(scenario).stem().string()},
                      {"mission_id", std::to_string(mission_id)}};
    if (std::error_code ec; !scenario.empty() && std::filesystem::is_regular_file(scenario, ec)) {
      options.header["scenario_file"] = std::filesystem::absolute(scenario).string();
    }
    recorder::Recording recording(options);

    Queue queue(static_cast<std::size_t>(queue_mib * 1024 * 1024));
    swarmtwin::dds::Participant participant(swarmtwin::dds::ParticipantOptions{
        .name = "swarmtwin-recorder", .security_dir = security_dir, .identity = identity});
    const bool secure = participant.secure();
    std::vector<std::unique_ptr<swarmtwin::dds::RawReader>> readers;
    for (const auto topic : swarmtwin::dds::kAllTopics) {
      if (!with_queries && (topic == swarmtwin::dds::TopicId::kQueryRequest || topic == swarmtwin::dds::TopicId::kQueryReply)) continue;
      readers.push_back(std::make_unique<swarmtwin::dds::RawReader>(participant, topic, [&queue](const swarmtwin::dds::RawReceived& r) {
        const auto& id = r.info->sample_identity;
        queue.Push(Item{r.topic, GuidText(id.writer_guid()), id.sequence_number().to64long(), WallNs(),
                        static_cast<std::uint64_t>(r.info->source_timestamp.to_ns()), r.sample->bytes});
      }));
    }
    std::fprintf(stderr, "swarmtwin-recorder: recording %zu topics to %s (domain %d%s)\n", readers.size(),
                 out.c_str(), participant.domain_id(), secure ? ", secure" : "");

    std::vector<std::string> type_names;
    for (const auto topic : swarmtwin::dds::kAllTopics) type_names.push_back(swarmtwin::dds::TypeNameOf(topic));
    auto last_flush = std::chrono::steady_clock::now();
    const auto flush_every = std::chrono::duration<double>(flush_s);
    while (true) {
      const bool stopping = ShutdownSignal::requested();
      for (const auto& item : queue.PopAll(std::chrono::milliseconds(100))) {
        const auto topic = static_cast<std::size_t>(item.topic);
        recording.Record({.topic = swarmtwin::dds::TopicName(item.topic),
                          .type_name = type_names[topic],
                          .writer_guid = item.guid,
                          .sequence = item.sequence,
                          .receive_time_ns = item.receive_ns,
                          .source_time_ns = item.source_ns,
                          .cdr = item.bytes});
      }
      if (std::chrono::steady_clock::now() - last_flush >= flush_every) {
        recording.Flush();
        last_flush = std::chrono::steady_clock::now();
      }
      if (stopping) break;
    }
    std::uint64_t middleware_lost = 0;
    for (const auto& reader : readers) middleware_lost += reader->samples_lost();
    readers.clear();
    recording.Close("recorder stopped (signal " + std::to_string(ShutdownSignal::signal_number()) + ")");
    auto c = recording.counts();
    c.lost += queue.dropped();
    std::fprintf(stderr,
                 "swarmtwin-recorder: %llu messages in %llu file(s), %.1f KiB, %llu lost (%llu not written, %llu "
                 "dropped behind; %llu lost in transit), last file %s\n",
                 static_cast<unsigned long long>(c.messages), static_cast<unsigned long long>(c.files),
                 static_cast<double>(c.bytes) / 1024.0, static_cast<unsigned long long>(c.lost),
                 static_cast<unsigned long long>(c.lost - queue.dropped()),
                 static_cast<unsigned long long>(queue.dropped()), static_cast<unsigned long long>(middleware_lost),
                 recording.files().back().c_str());
    return c.lost == 0 ? kExitOk : kExitDataLost;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-recorder: %s\n", e.what());
    return ExitCodeFor(e);
  }
}
