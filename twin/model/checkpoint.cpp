#include "twin/model/checkpoint.hpp"

#include "services/common/atomic_file.hpp"
#include "services/common/error.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

namespace swarmtwin {
namespace {

constexpr std::array<char, 8> kMagic{'S', 'W', 'T', 'W', 'I', 'N', 'C', 'K'};
constexpr std::size_t kHeaderBytes = kMagic.size() + 4 + 8;
constexpr std::size_t kTrailerBytes = 4;
constexpr const char* kSuffix = ".ckpt";
constexpr const char* kTempSuffix = ".tmp";

std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? (0xEDB88320U ^ (c >> 1)) : (c >> 1);
    table[i] = c;
  }
  return table;
}

// ---------------------------------------------------------------------------------------------
// Little-endian writer and bounds-checked reader.

class Writer {
 public:
  void U8(std::uint8_t x) { bytes_.push_back(x); }
  void U32(std::uint32_t x) {
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void U64(std::uint64_t x) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void F64(double x) { U64(std::bit_cast<std::uint64_t>(x)); }
  void Bool(bool x) { U8(x ? 1 : 0); }
  void Str(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  void Vec2(const Eigen::Vector2d& v) { F64(v.x()); F64(v.y()); }
  void Vec3(const Eigen::Vector3d& v) { F64(v.x()); F64(v.y()); F64(v.z()); }
  void Robot(RobotId id) { U32(id.value()); }
  void Count(std::size_t n) { U64(static_cast<std::uint64_t>(n)); }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

class Reader {
 public:
  Reader(std::span<const std::uint8_t> bytes, std::size_t base, const std::string& name)
      : bytes_(bytes), base_(base), name_(name) {}

  std::uint8_t U8(const char* what) { return Take(1, what)[0]; }
  std::uint32_t U32(const char* what) {
    const auto b = Take(4, what);
    std::uint32_t x = 0;
    for (int i = 0; i < 4; ++i) x |= static_cast<std::uint32_t>(b[i]) << (8 * i);
    return x;
  }
  std::uint64_t U64(const char* what) {
    const auto b = Take(8, what);
    std::uint64_t x = 0;
    for (int i = 0; i < 8; ++i) x |= static_cast<std::uint64_t>(b[i]) << (8 * i);
    return x;
  }
  double F64(const char* what) { return std::bit_cast<double>(U64(what)); }
  bool Bool(const char* what) {
    const std::size_t at = offset_;
    const std::uint8_t x = U8(what);
    if (x > 1) Fail(at, what, "value " + std::to_string(x) + " is not a bool (0 or 1)");
    return x == 1;
  }
  std::string Str(const char* what) {
    const std::uint32_t n = U32(what);
    const auto b = Take(n, what);
    return std::string(b.begin(), b.end());
  }
  Eigen::Vector2d Vec2(const char* what) {
    const double x = F64(what);
    return Eigen::Vector2d(x, F64(what));
  }
  Eigen::Vector3d Vec3(const char* what) {
    const double x = F64(what);
    const double y = F64(what);
    return Eigen::Vector3d(x, y, F64(what));
  }
  RobotId Robot(const char* what) { return RobotId(U32(what)); }
  /// A count of elements of at least min_element_bytes each: bounded by what remains.
  std::size_t Count(const char* what, std::size_t min_element_bytes) {
    const std::size_t at = offset_;
    const std::uint64_t n = U64(what);
    if (n > remaining() / std::max<std::size_t>(min_element_bytes, 1)) {
      Fail(at, what, "count " + std::to_string(n) + " exceeds the " +
                         std::to_string(remaining()) + " bytes left");
    }
    return static_cast<std::size_t>(n);
  }
  std::size_t remaining() const { return bytes_.size() - offset_; }
  std::size_t offset() const { return offset_; }

  [[noreturn]] void Fail(std::size_t at, const char* what, const std::string& why) const {
    throw Error(ErrorCode::kInvalidArgument, name_ + ": byte " + std::to_string(base_ + at) +
                                                 " (" + what + "): " + why);
  }

 private:
  std::span<const std::uint8_t> Take(std::size_t n, const char* what) {
    if (n > remaining()) {
      Fail(offset_, what, "truncated: needs " + std::to_string(n) + " bytes, " +
                              std::to_string(remaining()) + " left");
    }
    const auto out = bytes_.subspan(offset_, n);
    offset_ += n;
    return out;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t base_;
  const std::string& name_;
  std::size_t offset_{0};
};

// ---------------------------------------------------------------------------------------------
// Payload, field by field. The decoder mirrors the encoder line by line.

void WriteTracker(Writer& w, const SequenceTracker::State& t) {
  w.U64(t.next);
  w.Count(t.holes.size());
  for (const auto& [begin, end] : t.holes) {
    w.U64(begin);
    w.U64(end);
  }
}

SequenceTracker::State ReadTracker(Reader& r) {
  SequenceTracker::State t;
  t.next = r.U64("tracker.next");
  const std::size_t holes = r.Count("tracker.holes", 16);
  t.holes.reserve(holes);
  for (std::size_t i = 0; i < holes; ++i) {
    const std::uint64_t begin = r.U64("tracker.hole.begin");
    t.holes.emplace_back(begin, r.U64("tracker.hole.end"));
  }
  return t;
}

void WriteCounters(Writer& w, const IngestCounters& c) {
  for (const std::uint64_t x :
       {c.samples_accepted, c.samples_late, c.samples_duplicate, c.sample_gaps, c.samples_skipped,
        c.samples_missing, c.samples_forgotten, c.samples_rejected, c.states_accepted,
        c.states_stale, c.states_rejected, c.reports_accepted, c.reports_duplicate,
        c.reports_rejected, c.robot_restarts, c.records_old_incarnation}) {
    w.U64(x);
  }
  w.Count(c.rejected_by_reason.size());
  for (const std::uint64_t x : c.rejected_by_reason) w.U64(x);
}

IngestCounters ReadCounters(Reader& r) {
  IngestCounters c;
  for (std::uint64_t* x :
       {&c.samples_accepted, &c.samples_late, &c.samples_duplicate, &c.sample_gaps,
        &c.samples_skipped, &c.samples_missing, &c.samples_forgotten, &c.samples_rejected,
        &c.states_accepted, &c.states_stale, &c.states_rejected, &c.reports_accepted,
        &c.reports_duplicate, &c.reports_rejected, &c.robot_restarts,
        &c.records_old_incarnation}) {
    *x = r.U64("ingest counter");
  }
  const std::size_t at = r.offset();
  const std::size_t reasons = r.Count("rejected_by_reason", 8);
  if (reasons != kRejectReasonCount) {
    r.Fail(at, "rejected_by_reason", std::to_string(reasons) + " reasons; expected " +
                                         std::to_string(kRejectReasonCount));
  }
  for (std::uint64_t& x : c.rejected_by_reason) x = r.U64("rejected_by_reason");
  return c;
}

void WriteState(Writer& w, const RobotStateRecord& s) {
  w.Robot(s.robot_id);
  w.U32(s.mission_id.value());
  w.U64(s.seq);
  w.F64(s.mission_time_s);
  w.Vec3(s.p_W);
  w.Vec2(s.uv_S);
  w.F64(s.heading_rad);
  w.U8(static_cast<std::uint8_t>(s.control_state));
  w.Bool(s.niche_partner.has_value());
  w.U32(s.niche_partner ? s.niche_partner->value() : 0);
  w.Count(s.seconds_in_state.size());
  for (const double x : s.seconds_in_state) w.F64(x);
  w.U64(s.samples_sent);
  w.U64(s.incarnation);
}

RobotStateRecord ReadState(Reader& r) {
  RobotStateRecord s;
  s.robot_id = r.Robot("state.robot_id");
  s.mission_id = MissionId(r.U32("state.mission_id"));
  s.seq = r.U64("state.seq");
  s.mission_time_s = r.F64("state.mission_time_s");
  s.p_W = r.Vec3("state.p_W");
  s.uv_S = r.Vec2("state.uv_S");
  s.heading_rad = r.F64("state.heading_rad");
  const std::size_t at = r.offset();
  const std::uint8_t control_state = r.U8("state.control_state");
  if (!ControlStateFromIndex(control_state)) {
    r.Fail(at, "state.control_state", std::to_string(control_state) + " is not a control state");
  }
  s.control_state = static_cast<ControlState>(control_state);
  const bool has_partner = r.Bool("state.has_niche_partner");
  const RobotId partner = r.Robot("state.niche_partner");
  if (has_partner) s.niche_partner = partner;
  const std::size_t at_seconds = r.offset();
  const std::size_t states = r.Count("state.seconds_in_state", 8);
  if (states != kControlStateCount) {
    r.Fail(at_seconds, "state.seconds_in_state",
           std::to_string(states) + " states; expected " + std::to_string(kControlStateCount));
  }
  for (double& x : s.seconds_in_state) x = r.F64("state.seconds_in_state");
  s.samples_sent = r.U64("state.samples_sent");
  s.incarnation = r.U64("state.incarnation");
  return s;
}

void WriteRobots(Writer& w, const std::vector<RobotId>& robots) {
  w.Count(robots.size());
  for (const RobotId id : robots) w.Robot(id);
}

std::vector<RobotId> ReadRobots(Reader& r, const char* what) {
  const std::size_t n = r.Count(what, 4);
  std::vector<RobotId> robots;
  robots.reserve(n);
  for (std::size_t i = 0; i < n; ++i) robots.push_back(r.Robot(what));
  return robots;
}

void WritePayload(Writer& w, const TwinModelSnapshot& s) {
  w.U32(s.mission_id.value());
  w.Str(s.surface_kind);
  w.F64(s.u_length_m);
  w.F64(s.v_length_m);
  w.F64(s.resolution_m);
  w.U64(s.cell_count);

  w.Count(s.certainties.size());
  for (const auto& [cell, certainty] : s.certainties) {
    w.U32(cell);
    w.F64(certainty);
  }

  w.U8(static_cast<std::uint8_t>(s.phase));
  w.F64(s.elapsed_s);
  w.F64(s.latest_sample_time_s);
  w.Bool(s.time_complete_s.has_value());
  w.F64(s.time_complete_s.value_or(0.0));
  w.U64(s.version);
  w.U64(s.sources_version);

  WriteCounters(w, s.ingest.counters);
  w.Count(s.ingest.robots.size());
  for (const IngestGate::RobotSequenceState& robot : s.ingest.robots) {
    w.Robot(robot.robot_id);
    WriteTracker(w, robot.samples);
    WriteTracker(w, robot.reports);
    w.Bool(robot.last_state_seq.has_value());
    w.U64(robot.last_state_seq.value_or(0));
    w.F64(robot.last_state_time_s);
    w.U64(robot.incarnation);
    w.Count(robot.retired_incarnations.size());
    for (const std::uint64_t incarnation : robot.retired_incarnations) w.U64(incarnation);
  }
  w.Bool(s.ingest.clock_s.has_value());
  w.F64(s.ingest.clock_s.value_or(0.0));

  w.Count(s.robots.size());
  for (const RobotRegistry::RobotState& robot : s.robots) {
    WriteState(w, robot.state);
    w.U64(robot.states_received);
  }

  w.U32(s.sources.next_id);
  w.Count(s.sources.sources.size());
  for (const SourceRegistry::SourceState& entry : s.sources.sources) {
    const ConfirmedSource& source = entry.source;
    w.U32(source.id.value());
    w.Vec2(source.uv_S);
    w.Vec3(source.p_W);
    w.F64(source.uncertainty_m);
    w.F64(source.peak_mps2);
    WriteRobots(w, source.confirmed_by);
    w.F64(source.time_found_s);
    w.Count(entry.reports.size());
    for (const SourceRegistry::FusedReport& report : entry.reports) {
      w.Robot(report.robot_id);
      w.U64(report.seq);
      w.Vec2(report.uv_S);
    }
  }
  w.Count(s.sources.pending.size());
  for (const PendingReport& report : s.sources.pending) {
    w.Robot(report.robot_id);
    w.U64(report.seq);
    w.Bool(report.confirmed);
    w.F64(report.mission_time_s);
    w.Vec2(report.uv_S);
    w.F64(report.peak_mps2);
    WriteRobots(w, report.niche_members);
  }
}

TwinModelSnapshot ReadPayload(Reader& r) {
  TwinModelSnapshot s;
  s.mission_id = MissionId(r.U32("mission_id"));
  s.surface_kind = r.Str("surface_kind");
  s.u_length_m = r.F64("u_length_m");
  s.v_length_m = r.F64("v_length_m");
  s.resolution_m = r.F64("resolution_m");
  s.cell_count = r.U64("cell_count");

  const std::size_t cells = r.Count("certainties", 12);
  s.certainties.reserve(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    const std::uint32_t cell = r.U32("certainty.cell");
    s.certainties.emplace_back(cell, r.F64("certainty.value"));
  }

  const std::size_t at_phase = r.offset();
  const std::uint8_t phase = r.U8("phase");
  if (phase >= kMissionPhaseCount) {
    r.Fail(at_phase, "phase", std::to_string(phase) + " is not a mission phase");
  }
  s.phase = static_cast<MissionPhase>(phase);
  s.elapsed_s = r.F64("elapsed_s");
  s.latest_sample_time_s = r.F64("latest_sample_time_s");
  const bool has_complete = r.Bool("has_time_complete");
  const double time_complete_s = r.F64("time_complete_s");
  if (has_complete) s.time_complete_s = time_complete_s;
  s.version = r.U64("version");
  s.sources_version = r.U64("sources_version");

  s.ingest.counters = ReadCounters(r);
  const std::size_t ingest_robots = r.Count("ingest.robots", 4 + 2 * 16 + 17 + 16);
  for (std::size_t i = 0; i < ingest_robots; ++i) {
    IngestGate::RobotSequenceState robot;
    robot.robot_id = r.Robot("ingest.robot_id");
    robot.samples = ReadTracker(r);
    robot.reports = ReadTracker(r);
    const bool has_last = r.Bool("ingest.has_last_state_seq");
    const std::uint64_t last = r.U64("ingest.last_state_seq");
    if (has_last) robot.last_state_seq = last;
    robot.last_state_time_s = r.F64("ingest.last_state_time_s");
    robot.incarnation = r.U64("ingest.incarnation");
    const std::size_t retired = r.Count("ingest.retired_incarnations", 8);
    for (std::size_t k = 0; k < retired; ++k) {
      robot.retired_incarnations.push_back(r.U64("ingest.retired_incarnation"));
    }
    s.ingest.robots.push_back(std::move(robot));
  }
  const bool has_clock = r.Bool("ingest.has_clock");
  const double clock_s = r.F64("ingest.clock_s");
  if (has_clock) s.ingest.clock_s = clock_s;

  const std::size_t robots = r.Count("robots", 116);
  for (std::size_t i = 0; i < robots; ++i) {
    RobotRegistry::RobotState robot;
    robot.state = ReadState(r);
    robot.states_received = r.U64("robot.states_received");
    s.robots.push_back(std::move(robot));
  }

  s.sources.next_id = r.U32("sources.next_id");
  const std::size_t sources = r.Count("sources", 100);
  for (std::size_t i = 0; i < sources; ++i) {
    SourceRegistry::SourceState entry;
    ConfirmedSource& source = entry.source;
    source.id = SourceId(r.U32("source.id"));
    source.uv_S = r.Vec2("source.uv_S");
    source.p_W = r.Vec3("source.p_W");
    source.uncertainty_m = r.F64("source.uncertainty_m");
    source.peak_mps2 = r.F64("source.peak_mps2");
    source.confirmed_by = ReadRobots(r, "source.confirmed_by");
    source.time_found_s = r.F64("source.time_found_s");
    const std::size_t reports = r.Count("source.reports", 28);
    for (std::size_t k = 0; k < reports; ++k) {
      SourceRegistry::FusedReport report;
      report.robot_id = r.Robot("source.report.robot_id");
      report.seq = r.U64("source.report.seq");
      report.uv_S = r.Vec2("source.report.uv_S");
      entry.reports.push_back(report);
    }
    source.report_count = entry.reports.size();
    s.sources.sources.push_back(std::move(entry));
  }
  const std::size_t pending = r.Count("pending", 53);
  for (std::size_t i = 0; i < pending; ++i) {
    PendingReport report;
    report.robot_id = r.Robot("pending.robot_id");
    report.seq = r.U64("pending.seq");
    report.confirmed = r.Bool("pending.confirmed");
    report.mission_time_s = r.F64("pending.mission_time_s");
    report.uv_S = r.Vec2("pending.uv_S");
    report.peak_mps2 = r.F64("pending.peak_mps2");
    report.niche_members = ReadRobots(r, "pending.niche_members");
    s.sources.pending.push_back(std::move(report));
  }
  return s;
}

}  // namespace

std::uint32_t Crc32(std::span<const std::uint8_t> bytes) {
  static const std::array<std::uint32_t, 256> kTable = MakeCrcTable();
  std::uint32_t crc = 0xFFFFFFFFU;
  for (const std::uint8_t b : bytes) crc = kTable[(crc ^ b) & 0xFFU] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFU;
}

std::vector<std::uint8_t> EncodeCheckpoint(const TwinModelSnapshot& snapshot) {
  Writer payload;
  WritePayload(payload, snapshot);
  Writer file;
  for (const char c : kMagic) file.U8(static_cast<std::uint8_t>(c));
  file.U32(kCheckpointFormatVersion);
  file.U64(payload.bytes().size());
  std::vector<std::uint8_t>& bytes = file.bytes();
  bytes.insert(bytes.end(), payload.bytes().begin(), payload.bytes().end());
  const std::uint32_t crc = Crc32(bytes);
  file.U32(crc);
  return std::move(file.bytes());
}

TwinModelSnapshot DecodeCheckpoint(std::span<const std::uint8_t> bytes, const std::string& name) {
  const auto fail = [&](const std::string& why) {
    throw Error(ErrorCode::kInvalidArgument, name + ": " + why);
  };
  if (bytes.size() < kHeaderBytes + kTrailerBytes) {
    fail("truncated: " + std::to_string(bytes.size()) + " bytes, less than the " +
         std::to_string(kHeaderBytes + kTrailerBytes) + " of an empty checkpoint");
  }
  if (!std::equal(kMagic.begin(), kMagic.end(), bytes.begin())) {
    fail("not a swarmtwin checkpoint (magic bytes differ from \"SWTWINCK\")");
  }
  Reader header(bytes.subspan(kMagic.size(), kHeaderBytes - kMagic.size()), kMagic.size(), name);
  const std::uint32_t version = header.U32("format version");
  if (version != kCheckpointFormatVersion) {
    fail("format version " + std::to_string(version) + " is not supported; expected " +
         std::to_string(kCheckpointFormatVersion));
  }
  const std::uint64_t length = header.U64("payload length");
  const std::uint64_t available = bytes.size() - kHeaderBytes - kTrailerBytes;
  if (length != available) {
    fail(std::string(length > available ? "truncated" : "trailing bytes") + ": the header " +
         "gives " + std::to_string(length) + " payload bytes, the file holds " +
         std::to_string(available));
  }
  const auto covered = bytes.first(bytes.size() - kTrailerBytes);
  Reader trailer(bytes.last(kTrailerBytes), bytes.size() - kTrailerBytes, name);
  const std::uint32_t stored = trailer.U32("crc32");
  const std::uint32_t computed = Crc32(covered);
  if (stored != computed) {
    char text[80];
    std::snprintf(text, sizeof(text), "checksum mismatch: stored crc32 %08x, computed %08x",
                  stored, computed);
    fail(text);
  }
  Reader payload(bytes.subspan(kHeaderBytes, static_cast<std::size_t>(length)), kHeaderBytes,
                 name);
  TwinModelSnapshot snapshot = ReadPayload(payload);
  if (payload.remaining() != 0) {
    fail(std::to_string(payload.remaining()) + " payload bytes left after the last field");
  }
  return snapshot;
}

// ---------------------------------------------------------------------------------------------
// CheckpointStore

CheckpointStore::CheckpointStore(std::filesystem::path directory, CheckpointStoreParams params)
    : directory_(std::move(directory)), params_(std::move(params)) {
  if (params_.keep == 0) {
    throw Error(ErrorCode::kInvalidArgument,
                "CheckpointStore: CheckpointStoreParams.keep = 0 is not valid; expected >= 1");
  }
  if (params_.prefix.empty() || params_.prefix.find('/') != std::string::npos) {
    throw Error(ErrorCode::kInvalidArgument,
                "CheckpointStore: CheckpointStoreParams.prefix = \"" + params_.prefix +
                    "\" is not valid; expected a non-empty file name part without '/'");
  }
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error) {
    throw Error(ErrorCode::kInternal, "CheckpointStore: create_directories(" +
                                          directory_.string() + ") failed: " + error.message());
  }
}

std::optional<std::uint64_t> CheckpointStore::SequenceOf(const std::filesystem::path& path) const {
  const std::string file = path.filename().string();
  const std::string head = params_.prefix + "-";
  const std::string suffix = kSuffix;
  if (file.size() <= head.size() + suffix.size() || !file.starts_with(head) ||
      !file.ends_with(suffix)) {
    return std::nullopt;
  }
  const std::string digits = file.substr(head.size(), file.size() - head.size() - suffix.size());
  if (digits.size() > 19 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return std::stoull(digits);
}

std::vector<std::filesystem::path> CheckpointStore::List() const {
  std::vector<std::pair<std::uint64_t, std::filesystem::path>> found;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory_, error)) {
    if (const auto seq = SequenceOf(entry.path())) found.emplace_back(*seq, entry.path());
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::filesystem::path> paths;
  for (auto& [seq, path] : found) paths.push_back(std::move(path));
  return paths;
}

std::filesystem::path CheckpointStore::Save(const TwinModel& model) {
  return Save(model.Snapshot());
}

std::filesystem::path CheckpointStore::Save(const TwinModelSnapshot& snapshot) {
  const std::vector<std::uint8_t> bytes = EncodeCheckpoint(snapshot);
  const std::vector<std::filesystem::path> existing = List();
  const std::uint64_t seq = existing.empty() ? 1 : *SequenceOf(existing.front()) + 1;
  char number[24];
  std::snprintf(number, sizeof(number), "%012llu", static_cast<unsigned long long>(seq));
  const std::string file = params_.prefix + "-" + number + kSuffix;
  const std::filesystem::path final_path = directory_ / file;
  WriteFileAtomically(final_path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  // Prune: old checkpoints beyond `keep`, and temporary files a crash left behind.
  std::vector<std::filesystem::path> all = List();
  std::error_code error;
  for (std::size_t i = params_.keep; i < all.size(); ++i) std::filesystem::remove(all[i], error);
  const std::string temp_head = "." + params_.prefix + "-";
  for (const auto& entry : std::filesystem::directory_iterator(directory_, error)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(temp_head) && name.ends_with(kTempSuffix)) {
      std::filesystem::remove(entry.path(), error);
    }
  }
  return final_path;
}

CheckpointLoadReport CheckpointStore::LoadNewest(TwinModel& model) const {
  CheckpointLoadReport report;
  for (const std::filesystem::path& path : List()) {
    const std::string name = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      report.skipped.push_back(name + ": cannot be opened: " + std::strerror(errno));
      continue;
    }
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                          std::istreambuf_iterator<char>()};
    if (in.bad()) {
      report.skipped.push_back(name + ": read failed");
      continue;
    }
    try {
      model.Restore(DecodeCheckpoint(bytes, name));
    } catch (const Error& error) {
      const std::string message = error.what();
      report.skipped.push_back(message.starts_with(name) ? message : name + ": " + message);
      continue;
    }
    report.loaded = path;
    return report;
  }
  return report;
}

}  // namespace swarmtwin
