#include "clients/cli/replay.hpp"

#include "services/common/error.hpp"
#include "services/dds/participant.hpp"
#include "services/dds/raw_endpoint.hpp"
#include "services/dds/shutdown.hpp"
#include "services/history/recording_file.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

namespace swarmtwin::cli {

namespace {

using Clock = std::chrono::steady_clock;

std::vector<dds::TopicId> SelectedTopics(const ReplayOptions& replay) {
  std::vector<dds::TopicId> out;
  if (replay.topics.empty()) {
    // What a twin reads: niche messages pass between robots only.
    return {dds::TopicId::kRobotState, dds::TopicId::kSamples, dds::TopicId::kSourceReport, dds::TopicId::kCommand};
  }
  for (const auto& name : replay.topics) {
    const auto topic = dds::TopicOfName(name);
    if (!topic) {
      std::string valid;
      for (const auto t : dds::kAllTopics) valid += (valid.empty() ? "" : ", ") + std::string(dds::TopicName(t));
      ThrowInvalidArgument("--topics: '" + name + "' is not a swarmtwin topic; valid: " + valid);
    }
    out.push_back(*topic);
  }
  return out;
}

}  // namespace

int RunReplay(const GlobalOptions& options, const ReplayOptions& replay) {
  if (replay.from_s && replay.to_s && *replay.from_s > *replay.to_s) {
    ThrowInvalidArgument("--from " + std::to_string(*replay.from_s) + " is after --to " +
                         std::to_string(*replay.to_s) + "; expected from <= to");
  }
  const history::RecordingFile file(replay.file);
  if (!file.reader().damage().empty()) {
    std::fprintf(stderr, "swarmtwin: %s was not closed; replaying up to its last complete chunk (%s)\n",
                 replay.file.c_str(), file.reader().damage().c_str());
  }

  dds::ParticipantOptions participant_options;
  participant_options.profile_file = options.connect.profile_file;
  participant_options.domain_id = options.connect.domain_id;
  participant_options.name = "swarmtwin-replay";
  dds::Participant participant(participant_options);
  std::map<dds::TopicId, std::unique_ptr<dds::RawWriter>> writers;
  for (const auto topic : SelectedTopics(replay)) writers[topic] = std::make_unique<dds::RawWriter>(participant, topic);

  // Wait for a reader (the twin) on every replayed topic, bounded by --timeout.
  const auto match_deadline = Clock::now() + options.connect.timeout;
  for (const auto& [topic, writer] : writers) {
    while (writer->matched() == 0) {
      if (Clock::now() >= match_deadline) {
        throw Error(ErrorCode::kTimeout, "replay: no reader of " + std::string(dds::TopicName(topic)) +
                                             " matched within --timeout on " + DescribeConnection(options.connect) +
                                             "; start swarmtwin-twin first");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  std::map<dds::TopicId, std::uint64_t> written;
  std::uint64_t refused = 0;
  bool interrupted = false;
  const auto started = Clock::now();
  std::optional<std::uint64_t> first_log_ns;
  dds::RawSample sample;
  file.ForEach([&](const history::Recorded& r) {
    if (ShutdownSignal::requested()) {
      interrupted = true;
      return false;
    }
    if (replay.to_s && r.mission_time_s > *replay.to_s) return false;
    const auto writer = writers.find(r.channel->topic);
    if (writer == writers.end()) return true;
    if (replay.from_s && r.mission_time_s < *replay.from_s) return true;
    if (!replay.max_rate) {
      // The recorded pace: receive times, relative to the first message replayed.
      const std::uint64_t log_ns = r.message->log_time_ns;
      if (!first_log_ns) first_log_ns = log_ns;
      const double offset_s = log_ns > *first_log_ns ? static_cast<double>(log_ns - *first_log_ns) * 1e-9 : 0.0;
      std::this_thread::sleep_until(started + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(offset_s / replay.rate)));
    }
    sample.bytes.assign(r.message->data.begin(), r.message->data.end());
    try {
      writer->second->Write(sample);
      ++written[r.channel->topic];
    } catch (const Error& e) {
      if (++refused == 1) std::fprintf(stderr, "swarmtwin: replay: %s\n", e.what());
    }
    return true;
  });
  bool acknowledged = true;
  for (const auto& [topic, writer] : writers) acknowledged = writer->WaitForAcknowledgments(options.connect.timeout) && acknowledged;
  const double seconds = std::chrono::duration<double>(Clock::now() - started).count();

  std::uint64_t total = 0;
  for (const auto& [topic, n] : written) total += n;
  if (options.json) {
    nlohmann::json out{{"file", replay.file}, {"messages", total}, {"refused", refused}, {"seconds", seconds},
                       {"acknowledged", acknowledged}, {"interrupted", interrupted}, {"topics", nlohmann::json::object()}};
    for (const auto& [topic, n] : written) out["topics"][std::string(dds::TopicName(topic))] = n;
    std::cout << out.dump() << '\n';
  } else {
    std::cout << "replayed " << total << " messages of " << replay.file << " in " << seconds << " s ("
              << (seconds > 0 ? static_cast<double>(total) / seconds : 0.0) << " messages/s)\n";
    for (const auto& [topic, n] : written) std::cout << "  " << dds::TopicName(topic) << ": " << n << '\n';
    if (refused > 0) std::cout << "  refused by the writer: " << refused << '\n';
    if (!acknowledged) std::cout << "  not every reader acknowledged within --timeout\n";
  }
  if (interrupted) return kExitInterrupted;
  return refused == 0 && acknowledged ? kExitOk : kExitFailed;
}

int RunRecordingInfo(const GlobalOptions& options, const std::string& path) {
  const history::RecordingFile file(path);
  const auto& reader = file.reader();
  std::map<std::string, std::uint64_t> per_topic;
  std::uint64_t messages = 0;
  double clock_s = 0;
  std::string chunk_error;
  try {
    file.ForEach([&](const history::Recorded& r) {
      ++messages;
      ++per_topic[std::string(dds::TopicName(r.channel->topic))];
      clock_s = r.mission_time_s;
      return true;
    });
  } catch (const Error& e) {
    chunk_error = e.what();
  }
  nlohmann::json metadata = nlohmann::json::object();
  for (const auto& m : reader.metadata()) metadata[m.name] = m.values;
  if (options.json) {
    std::cout << nlohmann::json{{"file", path},
                                {"complete", reader.complete()},
                                {"damage", reader.damage()},
                                {"chunk_error", chunk_error},
                                {"readable_bytes", reader.readable_bytes()},
                                {"chunks", reader.chunks().size()},
                                {"channels", reader.channels().size()},
                                {"messages", messages},
                                {"topics", per_topic},
                                {"mission_time_end_s", clock_s},
                                {"metadata", metadata}}
                     .dump()
              << '\n';
  } else {
    std::cout << path << ": " << (reader.complete() ? "closed" : "not closed (cut)") << ", " << reader.chunks().size()
              << " chunks, " << reader.channels().size() << " channels, " << messages << " messages, mission time to "
              << clock_s << " s\n";
    if (!reader.damage().empty()) std::cout << "  read up to: " << reader.damage() << '\n';
    if (!chunk_error.empty()) std::cout << "  damaged chunk: " << chunk_error << '\n';
    for (const auto& [topic, n] : per_topic) std::cout << "  " << topic << ": " << n << '\n';
    for (const auto& m : reader.metadata()) {
      std::cout << "  metadata " << m.name << ":";
      for (const auto& [k, v] : m.values) std::cout << ' ' << k << '=' << v;
      std::cout << '\n';
    }
  }
  return chunk_error.empty() ? kExitOk : kExitFailed;
}

}  // namespace swarmtwin::cli
