#include "twin/service/twin_service.hpp"

#include "services/dds/middleware_log.hpp"
#include "services/dds/request_reply.hpp"
#include "services/dds/shutdown.hpp"
#include "services/wire/shard_status.hpp"
#include "services/wire/twin_wire.hpp"
#include "twin/history/mission_history.hpp"
#include "twin/service/query_answers.hpp"
#include "twin/service/reply_cache.hpp"
#include "twin/service/status_wire.hpp"
#include "twin/service/writer_partitions.hpp"

#include <array>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

namespace swarmtwin::twin {

namespace {
using Clock = std::chrono::steady_clock;

// How long a thread of ours sleeps when no listener woke it (a bound, not a poll rate).
constexpr std::chrono::milliseconds kIdleWait{50};
// Sample batches taken per pass, so that states and reports interleave with a flood of samples.
constexpr std::int32_t kBatchesPerPass = 64;
// The twin's sample reader is KEEP_ALL with this bound per robot: its history is the ingest queue;
// when a robot's share is full the reliable protocol holds that robot's writer back instead of
// dropping (idl/README.md). Fast DDS requires max_samples >= instances x per instance.
constexpr std::int32_t kIngestQueueBatchesPerRobot = 256;
// Clients whose last answer is kept for repeated requests (bounds the memory of map exports).
constexpr std::size_t kReplyCacheClients = 64;

eprosima::fastdds::dds::DataReaderQos IngestQueueQos() {
  auto qos = dds::ReaderQos(dds::TopicId::kSamples);
  qos.history().kind = eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_samples_per_instance = kIngestQueueBatchesPerRobot;
  qos.resource_limits().max_samples =
      qos.resource_limits().max_instances * kIngestQueueBatchesPerRobot;
  return qos;
}

// The shards of a sharded twin number their alarms apart, so that an operator's alarm id names
// one alarm of the mission: shard K counts from K * 10^9 + 1.
OperationsParams OfShard(OperationsParams params, const ShardId& shard) {
  params.first_alarm_id = static_cast<std::uint64_t>(shard.index) * 1'000'000'000ULL + 1;
  params.shard = shard;
  return params;
}

/// Logs the first few rejections of each record kind and reason, then one in every kEvery, so
/// that a robot sending garbage cannot flood the log, and a flood of bad samples cannot hide the
/// first bad state. Called under the model mutex.
enum class RecordKind : std::size_t { kSample, kState, kReport };
class RejectionLog {
 public:
  void Log(RecordKind kind, const Rejection& rejection) {
    const std::uint64_t n =
        ++seen_[static_cast<std::size_t>(kind)][static_cast<std::size_t>(rejection.reason)];
    if (n <= kFirst || n % kEvery == 0) {
      std::fprintf(stderr, "swarmtwin-twin: rejected (%s, %llu so far): %s\n",
                   std::string(ToString(rejection.reason)).c_str(),
                   static_cast<unsigned long long>(n), rejection.message.c_str());
    }
  }

 private:
  static constexpr std::uint64_t kFirst = 5;
  static constexpr std::uint64_t kEvery = 1000;
  std::array<std::array<std::uint64_t, kRejectReasonCount>, 3> seen_{};
};
}  // namespace

class TwinService::Impl {
 public:
  Impl(dds::Participant& participant, const Surface& surface, TwinModelParams params,
       TwinServiceOptions options)
      : options_(std::move(options)),
        participant_(participant),
        partitions_(participant.secure()),
        surface_(surface),
        model_(surface, std::move(params)),
        status_writer_(participant),
        source_writer_(participant),
        tile_writer_(participant),
        command_writer_(participant),
        reply_writer_(participant),
        event_writer_(participant),
        alarm_writer_(participant),
        progress_writer_(participant),
        ops_(OfShard(options_.operations, model_.params().coverage.shard)) {
    if (options_.state_dir) {
      checkpointer_.emplace(*options_.state_dir,
                            CheckpointerParams{.period = options_.checkpoint_period}, Clock::now());
      if (options_.restore) Restore();
    }
    dds::CountMiddlewareDrops();
    // Each shard of a sharded twin watches its successor on the status topic (Watched()). A
    // secure twin whose permissions do not let it read that topic serves on without watching.
    if (model_.params().coverage.shard.count > 1) {
      try {
        peers_ = std::make_unique<wire::StatusTopicReader>(participant);
      } catch (const Error& e) {
        std::fprintf(stderr, "swarmtwin-twin: not watching the other shards (no shard_not_heard alarm): %s\n", e.what());
      }
    }
    // Readers, then the threads that take from them: both use everything above.
    state_reader_ = std::make_unique<dds::Reader<msg::RobotState>>(
        participant, dds::ReaderQos(dds::TopicId::kRobotState), ingest_signal_);
    sample_reader_ = std::make_unique<dds::Reader<msg::VibrationSampleBatch>>(
        participant, IngestQueueQos(), ingest_signal_);
    report_reader_ = std::make_unique<dds::Reader<msg::SourceReport>>(
        participant, dds::ReaderQos(dds::TopicId::kSourceReport), ingest_signal_);
    command_reader_ = std::make_unique<dds::Reader<msg::MissionCommand>>(
        participant, dds::ReaderQos(dds::TopicId::kCommand), query_signal_);
    request_reader_ = std::make_unique<dds::Reader<msg::QueryRequest>>(
        participant, dds::ReaderQos(dds::TopicId::kQueryRequest), query_signal_);
    ingest_thread_ = std::thread([this] { Serve(ingest_signal_, [this] { return DrainIngest(); }); });
    query_thread_ = std::thread([this] { Serve(query_signal_, [this] { return DrainQueries(); }); });
  }

  ~Impl() { StopReading(); }

  /// Stops both threads after they took and applied everything available (idempotent).
  void StopReading() {
    ingest_signal_.Stop();
    query_signal_.Stop();
    if (ingest_thread_.joinable()) ingest_thread_.join();
    if (query_thread_.joinable()) query_thread_.join();
  }

  // Publishing is serialized: two passes never interleave, so an older status is never written
  // after a newer one.
  void Publish(Clock::time_point now) {
    std::lock_guard publishing(publish_mutex_);
    const ServiceStatus service = Service();
    // Read outside the model's lock: it asks the middleware.
    const std::optional<WatchedShard> watched =
        now - last_observed_ >= options_.operations_period ? Watched() : std::nullopt;
    std::unique_lock lock(mutex_);
    model_.Tick(now);
    const std::uint64_t version = model_.version();
    std::optional<msg::MissionStatus> status;
    const bool persistence_changed = service.persistence.checkpoint_failures != published_failures_;
    if (version != status_version_ || persistence_changed ||
        now - last_status_ >= options_.status_keepalive) {
      status = StatusMsg(model_.status(), service);
      status_version_ = version;
      published_failures_ = service.persistence.checkpoint_failures;
      last_status_ = now;
    }
    std::vector<msg::ConfirmedSource> sources;
    if (model_.sources_version() != sources_version_) {
      sources = SourcesMsg(model_);
      sources_version_ = model_.sources_version();
    }
    std::vector<msg::CoverageTile> tiles;
    if (now - last_tiles_ >= options_.tile_period) {
      for (const CoverageTile& tile : model_.TilesChangedSince(tile_version_)) {
        tiles.push_back(TileMsg(tile, model_.tile_layout(), model_.params().mission_id, model_.params().coverage.shard));
      }
      tile_version_ = version;
      last_tiles_ = now;
    }
    std::optional<TwinModelSnapshot> snapshot;
    if (checkpointer_ && checkpointer_->Due(now, version)) snapshot = model_.Snapshot();
    if (now - last_observed_ >= options_.operations_period) {
      const MissionStatus picture = model_.status();
      const std::vector<RobotView> robots = model_.robots();
      ops_.Observe({picture, robots, model_.sources(), service.persistence.checkpoint_failures,
                    service.persistence.last_error, watched},
                   now, WallNs());
      last_observed_ = now;
    }
    const std::vector<MissionEvent> events = ops_.events().Since(event_seq_, ops_.events().capacity());
    if (!events.empty()) event_seq_ = events.back().seq;
    std::vector<msg::CommandProgress> progress;
    for (const CommandProgress& p : ops_.commands().ChangedSince(command_version_)) {
      progress.push_back(CommandProgressMsg(p, model_.params().mission_id, model_.params().coverage.shard));
    }
    command_version_ = ops_.commands().version();
    std::optional<msg::AlarmList> alarms;
    if (ops_.alarms_version() != alarms_version_) {
      alarms = AlarmListMsg(ops_, model_.params().mission_id, model_.params().coverage.shard);
      alarms_version_ = ops_.alarms_version();
    }
    lock.unlock();

    for (const auto& e : events) Send(event_writer_, EventMsg(e, model_.params().mission_id, model_.params().coverage.shard));
    if (alarms) Send(alarm_writer_, *alarms);
    for (const auto& p : progress) Send(progress_writer_, p);

    for (const auto& s : sources) Send(source_writer_, s);
    for (const auto& t : tiles) {
      if (Send(tile_writer_, t)) ++counters_.tiles_published;
    }
    if (status) {
      if (Send(status_writer_, *status)) ++counters_.status_published;
    }
    if (snapshot) checkpointer_->Write(*snapshot, version, now);
  }

  // Who raises a shard's missing / back events and its shard_not_heard alarm: its predecessor.
  // Shard K watches (K+1) mod M only, so that each shard is watched by exactly one other and every
  // event and alarm about it appears once in the merged view (each shard publishes its own), raised
  // by a shard that is up while it is down; the alternatives, every shard watching every other
  // (M-1 copies of each) or the lowest live shard reporting (a shard starting before it discovered
  // the others would report them all), do not. A shard is alive while its status writer's DDS
  // liveliness holds (services/wire/shard_status.hpp); the judgement is the model's.
  // Publish's thread only (publish_mutex_).
  std::optional<WatchedShard> Watched() {
    if (!peers_) return std::nullopt;
    const ShardId& shard = model_.params().coverage.shard;
    WatchedShard watched{.index = (shard.index + 1) % shard.count, .count = shard.count};
    try {
      for (const auto& instance : peers_->Read(std::chrono::milliseconds(0))) {
        const msg::MissionStatus& s = instance.status;
        if (s.mission_id() != model_.params().mission_id.value() || s.shard_count() != shard.count ||
            s.shard_index() != watched.index) {
          continue;
        }
        watched.heard = true;
        watched.alive = instance.alive;
      }
    } catch (const Error& e) {
      std::fprintf(stderr, "swarmtwin-twin: reading the other shards' status: %s\n", e.what());
      return std::nullopt;
    }
    return watched;
  }

  // A sample the middleware refuses (a resource limit) is counted, and the first refusal logged;
  // the twin goes on serving. Status, tiles and sources are state: the next write supersedes it.
  template <typename T>
  bool Send(dds::Writer<T>& writer, const T& sample) {
    try {
      writer.Write(sample);
      return true;
    } catch (const Error& e) {
      if (counters_.writes_refused++ == 0) std::fprintf(stderr, "swarmtwin-twin: %s (counted from now on)\n", e.what());
      return false;
    }
  }

  /// Writes a checkpoint now, whatever the period (on shutdown, and after an applied command).
  /// Serialized with Publish's periodic write (the same order of locks: publishing, then model).
  void CheckpointNow() {
    if (!checkpointer_) return;
    std::lock_guard publishing(publish_mutex_);
    std::unique_lock lock(mutex_);
    const std::uint64_t version = model_.version();
    const TwinModelSnapshot snapshot = model_.Snapshot();
    lock.unlock();
    checkpointer_->Write(snapshot, version, Clock::now());
  }

  MissionStatus status() const {
    std::lock_guard lock(mutex_);
    return model_.status();
  }

  PersistenceHealth Persistence() const {
    return checkpointer_ ? checkpointer_->health() : PersistenceHealth{};
  }

  ServiceStatus Service() const {
    dds::ReaderDrops drops = state_reader_->drops();
    drops += sample_reader_->drops();
    drops += report_reader_->drops();
    drops.samples_lost += dds::OversizedSamplesDropped();
    drops.incompatible_writers += participant_.writers().writers_without_xcdr1();
    return {Persistence(), partitions_.samples_refused(), drops};
  }

  const TwinServiceOptions& options() const { return options_; }
  const TwinServiceCounters& counters() const { return counters_; }

  /// Waits until something changed since the last call, or the timeout passes.
  void WaitForChange(std::chrono::milliseconds timeout) {
    std::unique_lock lock(change_mutex_);
    change_cv_.wait_for(lock, timeout, [&] { return changed_; });
    changed_ = false;
  }

 private:
  void Restore() {
    std::lock_guard lock(mutex_);
    const CheckpointLoadReport report = checkpointer_->store().LoadNewest(model_);
    for (const auto& skipped : report.skipped) {
      std::fprintf(stderr, "swarmtwin-twin: checkpoint skipped: %s\n", skipped.c_str());
    }
    if (report.loaded) {
      std::fprintf(stderr, "swarmtwin-twin: resumed from %s (coverage %.1f %%)\n",
                   report.loaded->c_str(), 100.0 * model_.status().coverage_fraction);
    } else if (!report.skipped.empty()) {
      std::fprintf(stderr,
                   "swarmtwin-twin: no valid checkpoint in %s (%zu skipped); starting empty, the "
                   "robots' transient-local history replays what they still hold\n",
                   checkpointer_->store().directory().c_str(), report.skipped.size());
    }
  }

  // The loop of both threads: drain when woken (or after kIdleWait, in case a wake-up raced with
  // the reader's creation); once stopped, drain what is left and return.
  template <typename Drain>
  static void Serve(dds::DataSignal& signal, Drain drain) {
    while (signal.Wait(kIdleWait)) {
      while (drain() > 0) {
      }
    }
    while (drain() > 0) {
    }
  }

  std::size_t DrainIngest() {
    std::size_t taken = state_reader_->TakeEach(
        [this](const msg::RobotState& wire, const auto& info) {
          if (Admitted(partitions_.CheckState(WriterOf(info), wire.robot_id()))) {
            Ingest(wire, dds::IncarnationOf(info));
          }
        },
        kBatchesPerPass);
    taken += sample_reader_->TakeEach(
        [this](const msg::VibrationSampleBatch& batch, const auto& info) {
          const auto refusal =
              partitions_.CheckSamples(WriterOf(info), batch.robot_id(), batch.samples().size());
          if (Admitted(refusal)) Ingest(batch, dds::IncarnationOf(info));
        },
        kBatchesPerPass);
    taken += report_reader_->TakeEach(
        [this](const msg::SourceReport& wire, const auto& info) {
          if (Admitted(partitions_.CheckReport(WriterOf(info), wire.robot_id()))) {
            Ingest(wire, dds::IncarnationOf(info));
          }
        },
        kBatchesPerPass);
    if (taken > 0) NotifyChanged();
    return taken;
  }

  std::size_t DrainQueries() {
    std::size_t taken = command_reader_->TakeEach(
        [this](const msg::MissionCommand& command, const eprosima::fastdds::dds::SampleInfo& info) {
          // The twin forwards commands to the robots on the same topic: skip its own.
          if (info.sample_identity.writer_guid() == command_writer_.get()->guid()) return;
          OnCommand(command);
        },
        kBatchesPerPass);
    taken += request_reader_->TakeEach(
        [this](const msg::QueryRequest& request, const auto& info) {
          if (request.kind() == msg::QUERY_KIND_COMMAND || request.kind() == msg::QUERY_KIND_ALARM_ACTION) {
            if (auto refusal = partitions_.CheckCommand(WriterOf(info))) {
              Admitted(refusal);
              if (request.kind() == msg::QUERY_KIND_COMMAND) OnCommand(CommandOf(request), refusal->message);
              ++counters_.query_errors;
              reply_writer_.Write(OfThisShard(ErrorReply(request, ErrorCode::kInvalidArgument, refusal->message)));
              return;
            }
          }
          OnQuery(request);
        },
        kBatchesPerPass);
    return taken;
  }

  // The identity binding (writer_partitions.hpp): the partitions the record's writer was
  // discovered with, and whether the record may pass (a refusal is counted and logged).
  WriterPartitionList WriterOf(const eprosima::fastdds::dds::SampleInfo& info) const {
    return participant_.writers().PartitionsOf(info.sample_identity.writer_guid());
  }
  bool Admitted(const std::optional<Refusal>& refusal) {
    if (!refusal) return true;
    const std::uint64_t n = partitions_.refused(refusal->reason);
    if (WriterPartitions::ShouldLog(n)) {
      std::fprintf(stderr, "swarmtwin-twin: refused (%s, %llu so far): %s\n",
                   std::string(ToString(refusal->reason)).c_str(), static_cast<unsigned long long>(n),
                   refusal->message.c_str());
    }
    NotifyChanged();
    return false;
  }

  void Ingest(const msg::RobotState& wire, std::uint64_t incarnation) {
    RobotStateRecord record = wire::FromMsg(wire);
    record.incarnation = incarnation;
    std::lock_guard lock(mutex_);
    const IngestResult result = model_.IngestState(record, Clock::now());
    if (result.rejection) log_.Log(RecordKind::kState, *result.rejection);
  }

  void Ingest(const msg::VibrationSampleBatch& batch, std::uint64_t incarnation) {
    ++counters_.batches;
    std::vector<SampleRecord> records = wire::FromMsg(batch);
    const auto now = Clock::now();
    // One model lock per batch: a query waits for one batch at most.
    std::lock_guard lock(mutex_);
    for (auto& record : records) {
      record.incarnation = incarnation;
      const IngestResult result = model_.IngestSample(record, now);
      if (result.rejection) log_.Log(RecordKind::kSample, *result.rejection);
    }
  }

  void Ingest(const msg::SourceReport& wire, std::uint64_t incarnation) {
    SourceReportRecord record = wire::FromMsg(wire);
    record.incarnation = incarnation;
    std::lock_guard lock(mutex_);
    const ReportIngestResult result = model_.IngestReport(record, Clock::now());
    if (result.ingest.rejection) log_.Log(RecordKind::kReport, *result.ingest.rejection);
  }

  // `refused`: why the writer may not command (then the model is not asked).
  CommandResult OnCommand(const msg::MissionCommand& wire, const std::optional<std::string>& refused = std::nullopt) {
    ++counters_.commands;
    const MissionCommandRecord command = wire::FromMsg(wire);
    std::unique_lock lock(mutex_);
    const CommandResult result =
        refused ? CommandResult{.applied = false, .phase = model_.phase(), .message = *refused} : model_.Apply(command);
    ops_.CommandHandled(command, wire.issued_by().to_string(), refused, result, model_.robots(), Clock::now(),
                        model_.status().elapsed_s, WallNs());
    lock.unlock();
    if (!result.applied) ++counters_.commands_refused;
    std::fprintf(stderr, "swarmtwin-twin: command %d: %s\n", static_cast<int>(wire.kind()),
                 result.message.c_str());
    // An applied command changes the mission's phase, and nothing brings that back to a twin
    // restarted from an older checkpoint: samples and states return from the robots' writer
    // histories, the phase does not. A twin SIGKILLed within a checkpoint period of a resume came
    // back PAUSED while its robots ran, and refused the next pause (fault_restart_loop_test).
    // Commands are rare; each applied one is checkpointed at once.
    if (result.applied) CheckpointNow();
    NotifyChanged();
    return result;
  }

  void OnQuery(const msg::QueryRequest& request) {
    // A client repeats a request it got no reply to: answer it from the cache, never twice.
    const std::vector<msg::QueryReply>* cached = nullptr;
    switch (answered_.Find(request.client_id(), request.request_id(), &cached)) {
      case ReplyCache<msg::QueryReply>::Lookup::kRepeat:
        for (const auto& reply : *cached) reply_writer_.Write(reply);
        return;
      case ReplyCache<msg::QueryReply>::Lookup::kStale:
        return;
      case ReplyCache<msg::QueryReply>::Lookup::kNew:
        break;
    }
    ++counters_.queries;
    std::vector<msg::QueryReply> replies;
    try {
      if (request.kind() == msg::QUERY_KIND_COMMAND) {
        replies = AnswerCommand(request);
      } else if (request.kind() == msg::QUERY_KIND_ALARM_ACTION) {
        replies = AnswerAlarmAction(request);
      } else if (request.kind() == msg::QUERY_KIND_EVENTS || request.kind() == msg::QUERY_KIND_ALARMS ||
                 request.kind() == msg::QUERY_KIND_COMMANDS) {
        replies = AnswerOperations(request, mutex_, ops_, model_.params().mission_id, model_.params().coverage.shard);
      } else if (request.at_time()) {
        replies = AnswerAt(request);
      } else {
        replies = AnswerRead(request, mutex_, model_, Service());
      }
    } catch (const Error& e) {
      replies = {ErrorReply(request, e.code(), e.what())};
    } catch (const std::exception& e) {
      replies = {ErrorReply(request, ErrorCode::kInternal, e.what())};
    }
    if (replies.front().error_code() != msg::ERROR_CODE_OK) ++counters_.query_errors;
    for (auto& reply : replies) reply_writer_.Write(reply = OfThisShard(std::move(reply)));
    answered_.Store(request.client_id(), request.request_id(), std::move(replies));
  }

  // Every shard of a sharded twin answers every request; clients group the chunks by shard.
  msg::QueryReply OfThisShard(msg::QueryReply reply) const {
    const ShardId& shard = model_.params().coverage.shard;
    reply.shard_index(static_cast<std::uint16_t>(shard.index));
    reply.shard_count(static_cast<std::uint16_t>(shard.count));
    return reply;
  }

  // A read query for a past mission time: the model rebuilt from the recording (twin/history).
  // Runs on the query thread; ingest goes on meanwhile.
  std::vector<msg::QueryReply> AnswerAt(const msg::QueryRequest& request) {
    if (!options_.history_file) {
      throw Error(ErrorCode::kInvalidArgument,
                  dds::QueryKindName(request.kind()) + " at mission time " + std::to_string(request.at_mission_time_s()) +
                      " s: this twin keeps no history; start swarmtwin-twin with --history FILE (the mission's "
                      "recording, swarmtwin-recorder --out FILE)");
    }
    std::error_code ec;
    const auto size = std::filesystem::file_size(*options_.history_file, ec);
    if (ec) {
      throw Error(ErrorCode::kNotFound, "history: " + options_.history_file->string() + ": " + ec.message());
    }
    if (!history_ || size != history_size_) {
      history_.reset();
      recording_ = std::make_unique<history::RecordingFile>(*options_.history_file);
      // A recording still being written gets no seek file: it would be stale at the next query.
      history_ = std::make_unique<MissionHistory>(
          *recording_, surface_, model_.params(),
          HistoryOptions{.seek_interval_s = options_.history_seek_interval_s,
                         .use_seek_file = recording_->reader().complete()});
      history_size_ = size;
    }
    const auto model = history_->At(request.at_mission_time_s());
    std::mutex unshared;
    return AnswerRead(request, unshared, *model, Service());
  }

  // The command a COMMAND query asks for. Its id names it on every shard of a sharded twin and
  // differs between clients: the client id in the high 32 bits, the request id in the low.
  msg::MissionCommand CommandOf(const msg::QueryRequest& request) const {
    msg::MissionCommand command;
    command.mission_id(model_.params().mission_id.value());
    command.command_id((static_cast<std::uint64_t>(request.client_id()) << 32) | (request.request_id() & 0xffffffffULL));
    command.kind(request.command());
    const std::string user = request.user().to_string();
    command.issued_by(user.empty() ? "query client " + std::to_string(request.client_id()) : user.substr(0, 63));
    return command;
  }

  std::vector<msg::QueryReply> AnswerCommand(const msg::QueryRequest& request) {
    const msg::MissionCommand command = CommandOf(request);
    const CommandResult result = OnCommand(command);
    if (!result.applied) {
      throw Error(ErrorCode::kInvalidArgument, dds::QueryKindName(request.kind()) + ": " + result.message);
    }
    // The robots act on the command topic; the reply confirms that the twin applied it.
    command_writer_.Write(command);
    msg::QueryReply reply = BaseReply(request);
    std::lock_guard lock(mutex_);
    reply.status(StatusMsg(model_.status(), Service()));
    if (const CommandProgress* progress = ops_.commands().Find(command.command_id())) {
      reply.commands().push_back(CommandProgressMsg(*progress, model_.params().mission_id, model_.params().coverage.shard));
    }
    return {reply};
  }

  // An operator's acknowledgement or shelving (DrainQueries admitted only the operator role).
  std::vector<msg::QueryReply> AnswerAlarmAction(const msg::QueryRequest& request) {
    const auto action = static_cast<AlarmAction>(request.alarm_action());
    if (request.alarm_action() > msg::ALARM_ACTION_UNSHELVE) {
      throw Error(ErrorCode::kInvalidArgument,
                  "ALARM_ACTION: alarm_action = " + std::to_string(static_cast<int>(request.alarm_action())) +
                      " is unknown; valid: 0 (acknowledge), 1 (shelve), 2 (unshelve)");
    }
    std::string who = request.user().to_string();
    if (who.empty()) who = "query client " + std::to_string(request.client_id());
    msg::QueryReply reply = BaseReply(request);
    {
      std::lock_guard lock(mutex_);
      const Alarm alarm = ops_.Act(request.alarm_id(), action, who, model_.status().elapsed_s, WallNs());
      reply.alarms().push_back(AlarmMsg(alarm));
    }
    std::fprintf(stderr, "swarmtwin-twin: alarm %llu: %s by %s\n", static_cast<unsigned long long>(request.alarm_id()),
                 std::string(ToString(action)).c_str(), who.c_str());
    NotifyChanged();
    return {reply};
  }

  static std::int64_t WallNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  }

  // Wakes RunUntilShutdown's publisher: the status topic then follows the ingest within
  // status_min_interval instead of a whole status_check_period.
  void NotifyChanged() {
    {
      std::lock_guard lock(change_mutex_);
      changed_ = true;
    }
    change_cv_.notify_one();
  }

  // Members in the order they must live: what the threads and listeners use is constructed
  // before, and destroyed after, the readers and threads at the end.
  TwinServiceOptions options_;
  TwinServiceCounters counters_;
  dds::Participant& participant_;
  WriterPartitions partitions_;
  mutable std::mutex mutex_;  // guards model_, ops_ and log_
  const Surface& surface_;
  TwinModel model_;
  // Time travel, on the query thread only (AnswerAt).
  std::unique_ptr<history::RecordingFile> recording_;
  std::unique_ptr<MissionHistory> history_;
  std::uintmax_t history_size_{0};
  RejectionLog log_;
  std::optional<Checkpointer> checkpointer_;

  std::mutex publish_mutex_;  // serializes Publish; guards the fields below
  std::uint64_t status_version_{0};
  std::uint64_t published_failures_{0};
  std::uint64_t sources_version_{0};
  std::uint64_t tile_version_{0};
  Clock::time_point last_status_{};
  Clock::time_point last_tiles_{};
  Clock::time_point last_observed_{};
  std::uint64_t event_seq_{0};
  // None published yet: the first Publish sends the list even if empty, so that a restarted
  // shard replaces the list its killed process left in late readers and dashboards.
  std::uint64_t alarms_version_{std::numeric_limits<std::uint64_t>::max()};
  std::uint64_t command_version_{0};

  std::mutex change_mutex_;
  std::condition_variable change_cv_;
  bool changed_{false};

  ReplyCache<msg::QueryReply> answered_{kReplyCacheClients};  // query thread only

  dds::Writer<msg::MissionStatus> status_writer_;
  dds::Writer<msg::ConfirmedSource> source_writer_;
  dds::Writer<msg::CoverageTile> tile_writer_;
  dds::Writer<msg::MissionCommand> command_writer_;
  dds::Writer<msg::QueryReply> reply_writer_;
  dds::Writer<msg::MissionEvent> event_writer_;
  dds::Writer<msg::AlarmList> alarm_writer_;
  dds::Writer<msg::CommandProgress> progress_writer_;
  OperationsMonitor ops_;  // guarded by mutex_
  std::unique_ptr<wire::StatusTopicReader> peers_;  // a sharded twin's only; Publish's thread
  dds::DataSignal ingest_signal_;
  dds::DataSignal query_signal_;
  std::unique_ptr<dds::Reader<msg::RobotState>> state_reader_;
  std::unique_ptr<dds::Reader<msg::VibrationSampleBatch>> sample_reader_;
  std::unique_ptr<dds::Reader<msg::SourceReport>> report_reader_;
  std::unique_ptr<dds::Reader<msg::MissionCommand>> command_reader_;
  std::unique_ptr<dds::Reader<msg::QueryRequest>> request_reader_;
  std::thread ingest_thread_;
  std::thread query_thread_;
};

TwinService::TwinService(dds::Participant& participant, const Surface& surface,
                         TwinModelParams params, TwinServiceOptions options)
    : impl_(std::make_unique<Impl>(participant, surface, std::move(params), std::move(options))) {}

TwinService::~TwinService() = default;

MissionStatus TwinService::status() const { return impl_->status(); }

PersistenceHealth TwinService::persistence() const { return impl_->Persistence(); }

const TwinServiceCounters& TwinService::counters() const { return impl_->counters(); }

void TwinService::RunUntilShutdown() {
  const TwinServiceOptions& options = impl_->options();
  while (!ShutdownSignal::requested()) {
    impl_->WaitForChange(options.status_check_period);
    if (ShutdownSignal::requested()) break;
    impl_->Publish(Clock::now());
    // Under load something changes all the time: publish at most once per min interval.
    if (ShutdownSignal::WaitFor(options.status_min_interval)) break;
  }
  impl_->StopReading();
  impl_->Publish(Clock::now());
  impl_->CheckpointNow();
}

}  // namespace swarmtwin::twin
