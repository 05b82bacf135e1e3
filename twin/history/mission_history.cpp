#include "twin/history/mission_history.hpp"

#include "services/common/atomic_file.hpp"
#include "services/common/error.hpp"
#include "services/mcap/writer.hpp"
#include "services/wire/twin_wire.hpp"
#include "twin/model/checkpoint.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <variant>

namespace swarmtwin::twin {

namespace {

constexpr const char* kSeekTopic = "swarmtwin/history/seek_point";

// A seek point's head: chunk, offset, mission time (the double's bits), each a little-endian u64.
constexpr std::size_t kSeekHeadBytes = 24;
void PutU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint64_t GetU64(std::span<const std::uint8_t> in, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(in[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}

SteadyTime NowOf(const mcap::MessageView& message) {
  return SteadyTime(std::chrono::duration_cast<SteadyTime::duration>(std::chrono::nanoseconds(message.log_time_ns)));
}

/// One record into the model, as the live twin ingests it (the recording decoded it already).
/// Niche messages and the twin's own topics: the live twin ingests none of them.
void Ingest(TwinModel& model, const history::Recorded& r, FeedCounts& counts) {
  if (r.undecodable) {
    ++counts.undecodable;
    return;
  }
  const auto now = NowOf(*r.message);
  const auto incarnation = r.channel->incarnation;
  if (const auto* wire = std::get_if<msg::RobotState>(r.decoded)) {
    RobotStateRecord record = wire::FromMsg(*wire);
    record.incarnation = incarnation;
    ++counts.records;
    if (!model.IngestState(record, now).accepted()) ++counts.rejected;
  } else if (const auto* batch = std::get_if<msg::VibrationSampleBatch>(r.decoded)) {
    for (auto& record : wire::FromMsg(*batch)) {
      record.incarnation = incarnation;
      ++counts.records;
      ++counts.samples;
      if (!model.IngestSample(record, now).accepted()) ++counts.rejected;
    }
  } else if (const auto* report = std::get_if<msg::SourceReport>(r.decoded)) {
    SourceReportRecord record = wire::FromMsg(*report);
    record.incarnation = incarnation;
    ++counts.records;
    if (!model.IngestReport(record, now).ingest.accepted()) ++counts.rejected;
  } else if (const auto* command = std::get_if<msg::MissionCommand>(r.decoded)) {
    ++counts.records;
    if (!model.Apply(wire::FromMsg(*command)).applied) ++counts.rejected;
  }
}

}  // namespace

MissionHistory::MissionHistory(const history::RecordingFile& file, const Surface& surface, TwinModelParams params,
                               HistoryOptions options)
    : file_(file), surface_(surface), params_(std::move(params)), options_(options) {
  if (!(options_.seek_interval_s > 0) || !std::isfinite(options_.seek_interval_s)) {
    ThrowInvalidArgument("history: seek_interval_s " + std::to_string(options_.seek_interval_s) +
                         " is not a positive finite number of seconds");
  }
  Fresh();  // checks the params before a pass over the file
  const std::filesystem::path seek_path = file_.path().string() + ".seek";
  if (options_.use_seek_file && LoadSeekFile(seek_path)) return;
  Build();
  if (options_.use_seek_file) WriteSeekFile(seek_path);
}

std::unique_ptr<TwinModel> MissionHistory::Fresh() const { return std::make_unique<TwinModel>(surface_, params_); }

void MissionHistory::Feed(TwinModel& model, mcap::Position from, double clock_s, double t_s,
                          FeedCounts& counts) const {
  std::uint64_t last_tick_ns = 0;
  std::uint64_t last_ns = 0;
  file_.ForEach(
      [&](const history::Recorded& r) {
        if (r.mission_time_s > t_s) return false;
        ++counts.messages;
        Ingest(model, r, counts);
        last_ns = r.message->log_time_ns;
        // Leases expire as the live twin's 1 Hz tick expired them.
        if (last_ns >= last_tick_ns + 1'000'000'000ull) {
          model.Tick(NowOf(*r.message));
          last_tick_ns = last_ns;
        }
        return true;
      },
      from, clock_s);
}

std::unique_ptr<TwinModel> MissionHistory::Replay(FeedCounts* counts) const {
  FeedCounts local;
  auto model = Fresh();
  Feed(*model, {}, 0, INFINITY, counts ? *counts : local);
  return model;
}

std::unique_ptr<TwinModel> MissionHistory::At(double t_s, FeedCounts* counts) const {
  if (!std::isfinite(t_s) || t_s < 0) {
    ThrowInvalidArgument("history: mission time " + std::to_string(t_s) + " s is not in [0, " +
                         std::to_string(end_s_) + "]");
  }
  FeedCounts local;
  auto model = Fresh();
  const SeekPoint* seek = nullptr;
  for (const auto& s : seeks_) {
    if (s.mission_time_s > t_s) break;
    seek = &s;
  }
  if (seek == nullptr) {
    Feed(*model, {}, 0, t_s, counts ? *counts : local);
    return model;
  }
  model->Restore(DecodeCheckpoint(seek->checkpoint, file_.path().string() + ".seek"));
  Feed(*model, seek->position, seek->mission_time_s, t_s, counts ? *counts : local);
  return model;
}

void MissionHistory::Build() {
  auto model = Fresh();
  FeedCounts counts;
  double next_seek = options_.seek_interval_s;
  double clock = 0;
  std::uint64_t last_tick_ns = 0;
  file_.ForEach([&](const history::Recorded& r) {
    if (r.mission_time_s > next_seek) {
      // Every record so far is at or before `clock` <= next_seek, every later one after it.
      seeks_.push_back({clock, r.position, EncodeCheckpoint(model->Snapshot())});
      while (next_seek < r.mission_time_s) next_seek += options_.seek_interval_s;
    }
    clock = r.mission_time_s;
    Ingest(*model, r, counts);
    if (r.message->log_time_ns >= last_tick_ns + 1'000'000'000ull) {
      model->Tick(NowOf(*r.message));
      last_tick_ns = r.message->log_time_ns;
    }
    return true;
  });
  end_s_ = clock;
  seek_source_ = "built";
}

// The seek file: a Metadata record "recording" (the recording's readable bytes and chunk count,
// the mission id, the interval), then one message per seek point: u64 chunk, u64 offset, f64
// mission time, the checkpoint bytes; and a final Metadata "end" (end_s).
bool MissionHistory::LoadSeekFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  try {
    const mcap::File file(path);
    const mcap::Reader reader(file.bytes(), path.string());
    if (!reader.complete()) throw Error(ErrorCode::kInvalidArgument, "not closed");
    std::map<std::string, mcap::KeyValues> meta;
    for (const auto& m : reader.metadata()) meta[m.name] = m.values;
    const auto& rec = meta["recording"];
    const auto expect = [&](const std::string& key, const std::string& value) {
      const auto it = rec.find(key);
      if (it == rec.end() || it->second != value) {
        throw Error(ErrorCode::kInvalidArgument, key + " " + (it == rec.end() ? "(missing)" : it->second) +
                                                     ", the recording's " + value);
      }
    };
    expect("readable_bytes", std::to_string(file_.reader().readable_bytes()));
    expect("chunks", std::to_string(file_.reader().chunks().size()));
    expect("mission_id", std::to_string(params_.mission_id.value()));
    expect("seek_interval_s", std::to_string(options_.seek_interval_s));
    std::vector<SeekPoint> seeks;
    reader.ForEachMessage([&](const mcap::MessageView& m, const mcap::Position&) {
      if (m.data.size() < kSeekHeadBytes) throw Error(ErrorCode::kInvalidArgument, "a seek point is cut short");
      SeekPoint s;
      s.position.chunk = static_cast<std::size_t>(GetU64(m.data, 0));
      s.position.offset = GetU64(m.data, 8);
      const auto bits = GetU64(m.data, 16);
      std::memcpy(&s.mission_time_s, &bits, sizeof bits);
      if (s.position.chunk >= file_.reader().chunks().size()) {
        throw Error(ErrorCode::kInvalidArgument, "a seek point names chunk " + std::to_string(s.position.chunk));
      }
      s.checkpoint.assign(m.data.begin() + kSeekHeadBytes, m.data.end());
      // Decoding checks the checkpoint's CRC and that it fits this model.
      Fresh()->Restore(DecodeCheckpoint(s.checkpoint, path.string()));
      seeks.push_back(std::move(s));
      return true;
    });
    end_s_ = std::stod(meta["end"].at("end_s"));
    seeks_ = std::move(seeks);
    seek_source_ = "loaded " + path.string();
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin: history: %s does not fit the recording (%s); rebuilding it\n", path.c_str(),
                 e.what());
    seeks_.clear();
    return false;
  }
}

void MissionHistory::WriteSeekFile(const std::filesystem::path& path) const {
  try {
    WriteFileAtomically(path, [&](const std::filesystem::path& temporary) {
      mcap::Writer writer(temporary, mcap::WriterOptions{.profile = "", .library = "swarmtwin"});
      writer.AddMetadata({"recording",
                          {{"readable_bytes", std::to_string(file_.reader().readable_bytes())},
                           {"chunks", std::to_string(file_.reader().chunks().size())},
                           {"mission_id", std::to_string(params_.mission_id.value())},
                           {"seek_interval_s", std::to_string(options_.seek_interval_s)}}});
      const auto channel = writer.AddChannel(0, kSeekTopic, "swarmtwin-checkpoint", {});
      std::vector<std::uint8_t> data;
      for (const auto& s : seeks_) {
        data.clear();
        PutU64(data, s.position.chunk);
        PutU64(data, s.position.offset);
        std::uint64_t bits = 0;
        std::memcpy(&bits, &s.mission_time_s, sizeof bits);
        PutU64(data, bits);
        data.insert(data.end(), s.checkpoint.begin(), s.checkpoint.end());
        writer.Write({.channel_id = channel,
                      .log_time_ns = static_cast<std::uint64_t>(s.mission_time_s * 1e9),
                      .data = data});
      }
      writer.AddMetadata({"end", {{"end_s", std::to_string(end_s_)}}});
      writer.Close();
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin: history: cannot write the seek file %s (%s); time travel still works, slower\n",
                 path.c_str(), e.what());
  }
}

}  // namespace swarmtwin::twin
