#include "twin/service/twin_service.hpp"

#include "services/dds/request_reply.hpp"
#include "services/dds/shutdown.hpp"
#include "twin/service/conversions.hpp"
#include "twin/service/writer_partitions.hpp"

#include <array>
#include <condition_variable>
#include <deque>
#include <thread>
#include <map>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace swarmtwin::twin {

namespace {
using Clock = std::chrono::steady_clock;

constexpr double kDefaultWindowM = 0.5;
constexpr std::size_t kMaxMapChunk = msg::MAX_MAP_BYTES_PER_REPLY;
constexpr std::size_t kRobotsPerChunk = msg::MAX_ROBOTS_PER_REPLY;

msg::MissionPhase ToMsg(MissionPhase phase) { return static_cast<msg::MissionPhase>(phase); }

msg::MissionStatus ToMsg(const MissionStatus& s) {
  msg::MissionStatus out;
  out.mission_id(s.mission_id.value());
  out.phase(ToMsg(s.phase));
  out.coverage_fraction(s.coverage_fraction);
  out.mean_certainty(s.mean_certainty);
  out.covered_cells(static_cast<std::uint32_t>(s.covered_cells));
  out.total_cells(static_cast<std::uint32_t>(s.total_cells));
  out.coverage_threshold(s.completion_coverage);
  out.sources_confirmed(static_cast<std::uint32_t>(s.sources_confirmed));
  out.robots_alive(static_cast<std::uint32_t>(s.robots_alive));
  out.robots_lost(static_cast<std::uint32_t>(s.robots_lost));
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out.robots_by_state()[i] = static_cast<std::uint32_t>(s.robots_by_state[i]);
  }
  out.elapsed_s(s.elapsed_s);
  out.time_complete_s(s.time_complete_s.value_or(-1.0));
  out.samples_accepted(s.ingest.samples_accepted);
  out.samples_duplicate(s.ingest.samples_duplicate);
  out.samples_rejected(s.ingest.samples_rejected);
  out.sample_gaps(s.ingest.sample_gaps);
  return out;
}

/// Logs the first few rejections of each reason, then one in every kEvery, so that a robot
/// sending garbage cannot flood the log.
class RejectionLog {
 public:
  void Log(const Rejection& rejection) {
    const auto i = static_cast<std::size_t>(rejection.reason);
    const std::uint64_t n = ++seen_[i];
    if (n <= kFirst || n % kEvery == 0) {
      std::fprintf(stderr, "swarmtwin-twin: rejected (%s, %llu so far): %s\n",
                   std::string(ToString(rejection.reason)).c_str(),
                   static_cast<unsigned long long>(n), rejection.message.c_str());
    }
  }

 private:
  static constexpr std::uint64_t kFirst = 5;
  static constexpr std::uint64_t kEvery = 1000;
  std::array<std::uint64_t, kRejectReasonCount> seen_{};
};

bool Finite(const Uv& uv) { return std::isfinite(uv.x()) && std::isfinite(uv.y()); }
}  // namespace

class TwinService::Impl {
 public:
  Impl(dds::Participant& participant, const Surface& surface, TwinModelParams params,
       TwinServiceOptions options, TwinServiceCounters& counters)
      : options_(std::move(options)),
        counters_(counters),
        participant_(participant),
        partitions_(participant.secure()),
        model_(surface, std::move(params)),
        status_writer_(participant),
        source_writer_(participant),
        tile_writer_(participant),
        command_writer_(participant),
        reply_writer_(participant) {
    if (options_.state_dir) {
      store_.emplace(*options_.state_dir);
      if (options_.restore) {
        const CheckpointLoadReport report = store_->LoadNewest(model_);
        for (const auto& skipped : report.skipped) {
          std::fprintf(stderr, "swarmtwin-twin: checkpoint skipped: %s\n", skipped.c_str());
        }
        if (report.loaded) {
          std::fprintf(stderr, "swarmtwin-twin: resumed from %s (coverage %.1f %%)\n",
                       report.loaded->c_str(), 100.0 * model_.status().coverage_fraction);
        }
      }
    }
    ingest_thread_ = std::thread([this] { IngestLoop(); });
    try {
      // Readers last: their callbacks use everything above.
      state_reader_ = std::make_unique<dds::Reader<msg::RobotState>>(
          participant, [this](const msg::RobotState& s, const auto& info) {
            if (Admitted(partitions_.CheckState(WriterOf(info), s.robot_id()))) OnState(s);
          });
      sample_reader_ = std::make_unique<dds::Reader<msg::VibrationSampleBatch>>(
          participant, [this](const msg::VibrationSampleBatch& b, const auto& info) {
            if (Admitted(partitions_.CheckSamples(WriterOf(info), b.robot_id(), b.samples().size()))) {
              OnSamples(b);
            }
          });
      report_reader_ = std::make_unique<dds::Reader<msg::SourceReport>>(
          participant, [this](const msg::SourceReport& r, const auto& info) {
            if (Admitted(partitions_.CheckReport(WriterOf(info), r.robot_id()))) OnReport(r);
          });
      command_reader_ = std::make_unique<dds::Reader<msg::MissionCommand>>(
          participant, [this](const msg::MissionCommand& c, const auto& info) {
            // The twin forwards commands to the robots on the same topic: skip its own.
            if (info.sample_identity.writer_guid() == command_writer_.get()->guid()) return;
            OnCommand(c);
          });
      request_reader_ = std::make_unique<dds::Reader<msg::QueryRequest>>(
          participant, [this](const msg::QueryRequest& q, const auto& info) {
            if (q.kind() == msg::QUERY_KIND_COMMAND) {
              if (auto refusal = partitions_.CheckCommand(WriterOf(info))) {
                Admitted(refusal);
                ++counters_.query_errors;
                reply_writer_.Write(ErrorReply(q, ErrorCode::kInvalidArgument, refusal->message));
                return;
              }
            }
            OnQuery(q);
          });
    } catch (...) {
      StopIngest();  // a thread must not outlive a failed constructor
      throw;
    }
  }

  ~Impl() {
    // Stop the callbacks before the model and writers go, then apply what is still queued.
    request_reader_.reset();
    command_reader_.reset();
    report_reader_.reset();
    sample_reader_.reset();
    state_reader_.reset();
    StopIngest();
  }

  /// Applies every queued sample batch before returning (for the final checkpoint).
  void FlushIngest() {
    std::unique_lock lock(queue_mutex_);
    queue_space_.wait(lock, [&] { return (queue_.empty() && !applying_) || stopping_; });
  }

  void Poll(Clock::time_point now) {
    std::unique_lock lock(mutex_);
    model_.Tick(now);
    const std::uint64_t version = model_.version();
    const bool status_due = version != status_version_ || now - last_status_ >= options_.status_keepalive;
    std::optional<msg::MissionStatus> status;
    if (status_due) {
      status = StatusMsg();
      status_version_ = version;
      last_status_ = now;
    }
    std::vector<msg::ConfirmedSource> sources;
    if (model_.sources_version() != sources_version_) {
      sources = SourcesMsg();
      sources_version_ = model_.sources_version();
    }
    std::vector<CoverageTile> tiles;
    if (now - last_tiles_ >= options_.tile_period) {
      tiles = model_.TilesChangedSince(tile_version_);
      tile_version_ = version;
      last_tiles_ = now;
    }
    const bool checkpoint_due = store_ && version != checkpoint_version_ &&
                                now - last_checkpoint_ >= options_.checkpoint_period;
    lock.unlock();

    for (const auto& s : sources) source_writer_.Write(s);
    for (const auto& t : tiles) {
      tile_writer_.Write(TileMsg(t));
      ++counters_.tiles_published;
    }
    if (status) {
      status_writer_.Write(*status);
      ++counters_.status_published;
    }
    if (checkpoint_due) Checkpoint();
  }

  void Checkpoint() {
    if (!store_) return;
    std::lock_guard lock(mutex_);
    store_->Save(model_);
    checkpoint_version_ = model_.version();
    last_checkpoint_ = Clock::now();
    ++counters_.checkpoints;
  }

  MissionStatus status() const {
    std::lock_guard lock(mutex_);
    return model_.status();
  }

  const TwinServiceOptions& options() const { return options_; }

  /// Waits until something changed since the last call, or the timeout passes.
  void WaitForChange(std::chrono::milliseconds timeout) {
    std::unique_lock lock(change_mutex_);
    change_cv_.wait_for(lock, timeout, [&] { return changed_; });
    changed_ = false;
  }

 private:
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
  // Caller holds mutex_. Refused samples count as rejected on the wire.
  msg::MissionStatus StatusMsg() const {
    msg::MissionStatus out = ToMsg(model_.status());
    out.samples_rejected(out.samples_rejected() + partitions_.samples_refused());
    return out;
  }

  void OnState(const msg::RobotState& wire) {
    const auto record = FromMsg(wire);
    std::lock_guard lock(mutex_);
    if (!record) {
      log_.Log({RejectReason::kInvalidValue,
                "state robot " + std::to_string(wire.robot_id()) + ": control state " +
                    std::to_string(static_cast<int>(wire.state())) + " is not in [0, 6]"});
      return;
    }
    const IngestResult result = model_.IngestState(*record, Clock::now());
    if (result.rejection) log_.Log(*result.rejection);
    NotifyChanged();
  }

  // Under load, samples are applied on an ingest thread of their own, so that Fast DDS's receive
  // thread only converts and queues: it then keeps draining the transport while the map is
  // stamped. When nothing is queued or being applied, the receive thread applies the batch itself:
  // at robot rates that saves a thread handoff (latency) per batch. Only one thread applies at a
  // time (applying_), and queued batches wait for it, so batches are applied in arrival order.
  void OnSamples(const msg::VibrationSampleBatch& batch) {
    ++counters_.batches;
    auto records = FromMsg(batch);
    std::unique_lock lock(queue_mutex_);
    // Backpressure, never loss: a full queue holds the receive thread (and so the reliable
    // writer) back until the ingest thread catches up.
    queue_space_.wait(lock, [&] { return queue_.size() < kMaxQueuedBatches || stopping_; });
    if (stopping_) return;
    if (queue_.empty() && !applying_) {
      applying_ = true;
      lock.unlock();
      Apply(records);
      lock.lock();
      applying_ = false;
      const bool wake = !queue_.empty() || stopping_;
      lock.unlock();
      if (wake) queue_ready_.notify_one();
      queue_space_.notify_all();
      NotifyChanged();
      return;
    }
    queue_.push_back(std::move(records));
    lock.unlock();
    queue_ready_.notify_one();
  }

  void Apply(const std::vector<SampleRecord>& records) {
    const auto now = Clock::now();
    // One model lock per batch: a query waits for one batch at most, not the whole queue.
    std::lock_guard lock(mutex_);
    for (const auto& record : records) {
      const IngestResult result = model_.IngestSample(record, now);
      if (result.rejection) log_.Log(*result.rejection);
    }
  }

  void IngestLoop() {
    while (true) {
      std::vector<std::vector<SampleRecord>> batches;
      {
        std::unique_lock lock(queue_mutex_);
        queue_ready_.wait(lock, [&] { return !applying_ && (!queue_.empty() || stopping_); });
        if (queue_.empty()) return;  // stopping, and everything queued was applied
        batches.assign(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.end()));
        queue_.clear();
        applying_ = true;
      }
      queue_space_.notify_all();
      for (const auto& records : batches) Apply(records);
      {
        std::lock_guard lock(queue_mutex_);
        applying_ = false;
      }
      queue_space_.notify_all();
      NotifyChanged();
    }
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
  std::mutex change_mutex_;
  std::condition_variable change_cv_;
  bool changed_{false};

  void StopIngest() {
    {
      std::lock_guard lock(queue_mutex_);
      stopping_ = true;
    }
    queue_ready_.notify_all();
    queue_space_.notify_all();
    if (ingest_thread_.joinable()) ingest_thread_.join();
  }

  static constexpr std::size_t kMaxQueuedBatches = 1024;
  std::mutex queue_mutex_;
  std::condition_variable queue_ready_;
  std::condition_variable queue_space_;
  std::deque<std::vector<SampleRecord>> queue_;
  bool stopping_{false};
  bool applying_{false};  // a thread (ingest, or receive inline) is applying batches
  std::thread ingest_thread_;

  void OnReport(const msg::SourceReport& wire) {
    const auto record = FromMsg(wire);
    std::lock_guard lock(mutex_);
    const ReportIngestResult result = model_.IngestReport(record, Clock::now());
    if (result.ingest.rejection) log_.Log(*result.ingest.rejection);
    NotifyChanged();
  }

  CommandResult OnCommand(const msg::MissionCommand& wire) {
    ++counters_.commands;
    const auto command = FromMsg(wire);
    std::lock_guard lock(mutex_);
    if (!command) {
      return {.applied = false, .phase = model_.phase(),
              .message = "command kind " + std::to_string(static_cast<int>(wire.kind())) +
                         " is not one of START(0), PAUSE(1), RESUME(2), ABORT(3)"};
    }
    CommandResult result = model_.Apply(*command);
    std::fprintf(stderr, "swarmtwin-twin: command %d: %s\n", static_cast<int>(wire.kind()),
                 result.message.c_str());
    NotifyChanged();
    return result;
  }

  void OnQuery(const msg::QueryRequest& request) {
    {
      // A client repeats a request it got no reply to: answer it from the cache, never twice.
      std::lock_guard lock(answered_mutex_);
      const auto it = answered_.find(request.client_id());
      if (it != answered_.end() && request.request_id() <= it->second.request_id) {
        if (request.request_id() == it->second.request_id) {
          for (const auto& reply : it->second.replies) reply_writer_.Write(reply);
        }
        return;
      }
    }
    ++counters_.queries;
    std::vector<msg::QueryReply> replies;
    try {
      replies = Answer(request);
    } catch (const Error& e) {
      replies = {ErrorReply(request, e.code(), e.what())};
    } catch (const std::exception& e) {
      replies = {ErrorReply(request, ErrorCode::kInternal, e.what())};
    }
    if (replies.front().error_code() != 0) ++counters_.query_errors;
    for (auto& reply : replies) reply_writer_.Write(reply);
    std::lock_guard lock(answered_mutex_);
    if (answered_.size() >= kMaxAnsweredClients) answered_.clear();
    answered_[request.client_id()] = {request.request_id(), std::move(replies)};
  }

  struct Answered {
    std::uint64_t request_id{0};
    std::vector<msg::QueryReply> replies;
  };
  static constexpr std::size_t kMaxAnsweredClients = 64;  // bounds the memory of cached map exports
  std::mutex answered_mutex_;
  std::map<std::uint32_t, Answered> answered_;  // the last answer to each client

  static msg::QueryReply BaseReply(const msg::QueryRequest& request) {
    msg::QueryReply reply;
    reply.client_id(request.client_id());
    reply.request_id(request.request_id());
    reply.kind(request.kind());
    reply.chunk_index(0);
    reply.chunk_count(1);
    reply.error_code(0);
    return reply;
  }

  static msg::QueryReply ErrorReply(const msg::QueryRequest& request, ErrorCode code,
                                    const std::string& message) {
    msg::QueryReply reply = BaseReply(request);
    reply.error_code(static_cast<std::int32_t>(code));
    // The wire bound is 256 characters; keep the start, which names what was wrong.
    reply.error_msg(message.substr(0, 255));
    return reply;
  }

  static void Chunked(std::vector<msg::QueryReply>& replies) {
    for (std::size_t i = 0; i < replies.size(); ++i) {
      replies[i].chunk_index(static_cast<std::uint32_t>(i));
      replies[i].chunk_count(static_cast<std::uint32_t>(replies.size()));
    }
  }

  std::vector<msg::QueryReply> Answer(const msg::QueryRequest& request) {
    const std::string kind = dds::QueryKindName(request.kind());
    msg::QueryReply reply = BaseReply(request);
    switch (request.kind()) {
      case msg::QUERY_KIND_STATUS: {
        std::lock_guard lock(mutex_);
        reply.status(StatusMsg());
        return {reply};
      }
      case msg::QUERY_KIND_ROBOTS: {
        std::vector<RobotView> robots;
        {
          std::lock_guard lock(mutex_);
          robots = model_.robots();
        }
        std::vector<msg::QueryReply> replies;
        for (std::size_t i = 0; i < robots.size() || replies.empty(); i += kRobotsPerChunk) {
          msg::QueryReply chunk = BaseReply(request);
          for (std::size_t j = i; j < std::min(robots.size(), i + kRobotsPerChunk); ++j) {
            chunk.robots().push_back(twin::ToMsg(robots[j].state));
            chunk.robots_lost().push_back(robots[j].lost);
          }
          replies.push_back(std::move(chunk));
        }
        Chunked(replies);
        return replies;
      }
      case msg::QUERY_KIND_SOURCES: {
        std::lock_guard lock(mutex_);
        const auto sources = SourcesMsg();
        const std::size_t n = std::min<std::size_t>(sources.size(), msg::MAX_SOURCES_PER_REPLY);
        reply.sources(std::vector<msg::ConfirmedSource>(sources.begin(), sources.begin() + n));
        return {reply};
      }
      case msg::QUERY_KIND_CERTAINTY_AT: {
        const Uv uv = FromMsg(request.point());
        if (!Finite(uv)) throw Error(ErrorCode::kInvalidArgument, kind + ": point must be finite");
        std::lock_guard lock(mutex_);
        if (!model_.surface().Contains(uv)) {
          std::ostringstream msg;
          msg << kind << ": point (" << uv.x() << ", " << uv.y() << ") is outside the surface, u in [0, "
              << model_.surface().u_length_m() << "], v in [0, " << model_.surface().v_length_m() << "]";
          throw Error(ErrorCode::kInvalidArgument, msg.str());
        }
        const auto certainty = model_.CertaintyAtUv(uv);
        reply.certainty_known(certainty.has_value());
        reply.certainty(certainty.value_or(0.0));
        return {reply};
      }
      case msg::QUERY_KIND_REGION_COVERAGE: {
        std::lock_guard lock(mutex_);
        reply.regions().push_back(RegionMsg(model_.CoverageOf(FromMsg(request.region()))));
        return {reply};
      }
      case msg::QUERY_KIND_LEAST_COVERED: {
        const double window = request.window_m() > 0.0 ? request.window_m() : kDefaultWindowM;
        const std::size_t k = request.k() == 0 ? 5 : request.k();
        if (k > msg::MAX_REGIONS_PER_REPLY) {
          throw Error(ErrorCode::kInvalidArgument,
                      kind + ": k = " + std::to_string(k) + " is outside [1, " +
                          std::to_string(msg::MAX_REGIONS_PER_REPLY) + "]");
        }
        std::lock_guard lock(mutex_);
        for (const auto& region : model_.LeastCovered(window, window / 2.0, k)) {
          reply.regions().push_back(RegionMsg(region));
        }
        return {reply};
      }
      case msg::QUERY_KIND_MAP_EXPORT: {
        std::string bytes;
        {
          std::lock_guard lock(mutex_);
          bytes = model_.ExportOt();
        }
        std::vector<msg::QueryReply> replies;
        for (std::size_t offset = 0; offset < bytes.size(); offset += kMaxMapChunk) {
          msg::QueryReply chunk = BaseReply(request);
          const std::size_t n = std::min(kMaxMapChunk, bytes.size() - offset);
          chunk.map_bytes().assign(bytes.begin() + static_cast<std::ptrdiff_t>(offset),
                                   bytes.begin() + static_cast<std::ptrdiff_t>(offset + n));
          replies.push_back(std::move(chunk));
        }
        Chunked(replies);
        return replies;
      }
      case msg::QUERY_KIND_COMMAND: {
        msg::MissionCommand command;
        command.mission_id(model_.params().mission_id.value());
        command.command_id(request.request_id());
        command.kind(request.command());
        command.issued_by("query client " + std::to_string(request.client_id()));
        const CommandResult result = OnCommand(command);
        if (!result.applied) throw Error(ErrorCode::kInvalidArgument, kind + ": " + result.message);
        // The robots act on the command topic; the reply confirms that the twin applied it.
        command_writer_.Write(command);
        std::lock_guard lock(mutex_);
        reply.status(StatusMsg());
        return {reply};
      }
    }
    throw Error(ErrorCode::kInvalidArgument,
                "query kind " + std::to_string(static_cast<int>(request.kind())) +
                    " is unknown; valid kinds are 0 (STATUS) to 7 (COMMAND)");
  }

  // Caller holds mutex_.
  std::vector<msg::ConfirmedSource> SourcesMsg() const {
    const TruthEvaluation truth = model_.Evaluate();
    std::vector<msg::ConfirmedSource> out;
    const auto& sources = model_.sources();
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const ConfirmedSource& s = sources[i];
      msg::ConfirmedSource m;
      m.source_id(s.id.value());
      m.mission_id(model_.params().mission_id.value());
      m.uv(twin::ToMsg(s.uv_S));
      m.p_W(twin::ToMsg(s.p_W));
      m.uncertainty_m(s.uncertainty_m);
      m.peak_mps2(s.peak_mps2);
      for (std::size_t j = 0; j < std::min<std::size_t>(s.confirmed_by.size(), msg::MAX_NICHE_MEMBERS); ++j) {
        m.confirmed_by().push_back(s.confirmed_by[j].value());
      }
      m.time_found_s(s.time_found_s);
      m.has_ground_truth(i < truth.per_source.size());
      m.error_m(i < truth.per_source.size() ? truth.per_source[i].error_m : 0.0);
      out.push_back(std::move(m));
    }
    return out;
  }

  static msg::RegionCoverage RegionMsg(const RegionCoverage& r) {
    msg::RegionCoverage out;
    out.region(twin::ToMsg(r.region));
    out.covered_fraction(r.covered_fraction);
    out.mean_certainty(r.mean_certainty);
    out.cells(static_cast<std::uint32_t>(r.cells));
    return out;
  }

  msg::CoverageTile TileMsg(const CoverageTile& tile) const {
    const TileLayout& layout = model_.tile_layout();
    msg::CoverageTile out;
    out.tile_id(tile.tile_id);
    out.mission_id(model_.params().mission_id.value());
    out.tile_u(static_cast<std::uint16_t>(tile.tile_u));
    out.tile_v(static_cast<std::uint16_t>(tile.tile_v));
    out.cells_u(static_cast<std::uint16_t>(layout.tile_pixels));
    out.cells_v(static_cast<std::uint16_t>(layout.tile_pixels));
    out.cell_m(layout.pixel_m);
    out.version(tile.version);
    out.certainty(tile.levels);
    return out;
  }

  TwinServiceOptions options_;
  TwinServiceCounters& counters_;
  dds::Participant& participant_;
  WriterPartitions partitions_;
  mutable std::mutex mutex_;
  TwinModel model_;
  std::optional<CheckpointStore> store_;
  RejectionLog log_;
  std::uint64_t status_version_{0};
  std::uint64_t sources_version_{0};
  std::uint64_t tile_version_{0};
  std::uint64_t checkpoint_version_{0};
  Clock::time_point last_status_{};
  Clock::time_point last_tiles_{};
  Clock::time_point last_checkpoint_{Clock::now()};

  dds::Writer<msg::MissionStatus> status_writer_;
  dds::Writer<msg::ConfirmedSource> source_writer_;
  dds::Writer<msg::CoverageTile> tile_writer_;
  dds::Writer<msg::MissionCommand> command_writer_;
  dds::Writer<msg::QueryReply> reply_writer_;
  std::unique_ptr<dds::Reader<msg::RobotState>> state_reader_;
  std::unique_ptr<dds::Reader<msg::VibrationSampleBatch>> sample_reader_;
  std::unique_ptr<dds::Reader<msg::SourceReport>> report_reader_;
  std::unique_ptr<dds::Reader<msg::MissionCommand>> command_reader_;
  std::unique_ptr<dds::Reader<msg::QueryRequest>> request_reader_;
};

TwinService::TwinService(dds::Participant& participant, const Surface& surface,
                         TwinModelParams params, TwinServiceOptions options)
    : impl_(std::make_unique<Impl>(participant, surface, std::move(params), std::move(options),
                                   counters_)) {}

TwinService::~TwinService() = default;

void TwinService::Poll(std::chrono::steady_clock::time_point now) { impl_->Poll(now); }

void TwinService::Checkpoint() { impl_->Checkpoint(); }

MissionStatus TwinService::status() const { return impl_->status(); }

void TwinService::RunUntilShutdown() {
  const TwinServiceOptions& options = impl_->options();
  while (!ShutdownSignal::requested()) {
    impl_->WaitForChange(options.status_check_period);
    if (ShutdownSignal::requested()) break;
    Poll(Clock::now());
    // Under load something changes all the time: publish at most once per min interval.
    if (ShutdownSignal::WaitFor(options.status_min_interval)) break;
  }
  impl_->FlushIngest();
  Poll(Clock::now());
  Checkpoint();
}

}  // namespace swarmtwin::twin
