// Writes the binary seed inputs of the fuzz corpus (tests/fuzz/corpus/<harness>/seed-*): files the
// real writers produce — an .ot export, the region shards' .ot files, checkpoints, CDR samples of
// the robot topics and of query requests — plus a few broken variants of each. Deterministic: the
// committed seeds are this program's output (rerun it after a wire or file format change):
//   fuzz_make_seeds tests/fuzz/corpus
#include "services/coverage/coverage_map.hpp"
#include "services/mcap/writer.hpp"
#include "services/wire/twin_wire.hpp"
#include "tests/fuzz/cdr.hpp"
#include "tests/fuzz/fixtures.hpp"
#include "twin/model/checkpoint.hpp"

#include <octomap/OcTree.h>

#include "idl/queryPubSubTypes.h"
#include "idl/robotPubSubTypes.h"
#include "idl/twinPubSubTypes.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {
using namespace swarmtwin;
using Bytes = std::vector<std::uint8_t>;
namespace fs = std::filesystem;

fs::path g_root;

void WriteFile(const fs::path& dir, const std::string& file, const Bytes& bytes) {
  fs::create_directories(dir);
  std::ofstream out(dir / file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "make_seeds: cannot write %s\n", (dir / file).c_str());
    std::exit(1);
  }
}

void Write(const std::string& harness, const std::string& name, const Bytes& bytes) {
  WriteFile(g_root / harness, "seed-" + name, bytes);
}

/// A regression input (tests/fuzz/regressions/HARNESS/NAME, beside the corpus root), written by
/// the real encoder so that a format change cannot leave it stopped before the code it once broke.
void WriteRegression(const std::string& harness, const std::string& name, const Bytes& bytes) {
  WriteFile(g_root.parent_path() / "regressions" / harness, name, bytes);
}

Bytes Of(const std::string& s) { return Bytes(s.begin(), s.end()); }
Bytes Truncated(Bytes b, std::size_t n) {
  b.resize(std::min(n, b.size()));
  return b;
}
Bytes Flipped(Bytes b, std::size_t at) {
  if (at < b.size()) b[at] ^= 0x40;
  return b;
}

template <typename PubSubType, typename T>
Bytes Cdr(const T& value) {
  const auto bytes = fuzz::ToCdr<PubSubType>(value);
  if (!bytes) {
    std::fprintf(stderr, "make_seeds: a seed message does not serialize\n");
    std::exit(1);
  }
  return *bytes;
}

// ingest records: kind (u8), length (u16 LE), CDR bytes.
void Append(Bytes& stream, std::uint8_t kind, const Bytes& cdr) {
  stream.push_back(kind);
  stream.push_back(static_cast<std::uint8_t>(cdr.size() & 0xff));
  stream.push_back(static_cast<std::uint8_t>(cdr.size() >> 8));
  stream.insert(stream.end(), cdr.begin(), cdr.end());
}

msg::VibrationSample WireSample(std::uint64_t seq, Uv uv, double amplitude) {
  msg::VibrationSample s;
  s.seq(seq);
  s.mission_time_s(1.0 + static_cast<double>(seq));
  const Eigen::Vector3d p = fuzz::Surface().PointAt(uv);
  s.p_W().x(p.x());
  s.p_W().y(p.y());
  s.p_W().z(p.z());
  s.uv().u_m(uv.x());
  s.uv().v_m(uv.y());
  s.amplitude_mps2(amplitude);
  return s;
}

msg::VibrationSampleBatch Batch(std::uint32_t robot, std::uint64_t batch_seq, std::vector<msg::VibrationSample> samples) {
  msg::VibrationSampleBatch b;
  b.robot_id(robot);
  b.mission_id(fuzz::kMission.value());
  b.batch_seq(batch_seq);
  b.samples(std::move(samples));
  return b;
}

msg::RobotState WireState(std::uint32_t robot, std::uint64_t seq, double t, Uv uv) {
  msg::RobotState s;
  s.robot_id(robot);
  s.mission_id(fuzz::kMission.value());
  s.seq(seq);
  s.mission_time_s(t);
  const Eigen::Vector3d p = fuzz::Surface().PointAt(uv);
  s.p_W().x(p.x());
  s.p_W().y(p.y());
  s.p_W().z(p.z());
  s.uv().u_m(uv.x());
  s.uv().v_m(uv.y());
  s.heading_rad(0.5);
  s.state(msg::CONTROL_STATE_RANDOM_WALK);
  s.niche_partner(msg::NO_ROBOT);
  s.seconds_in_state()[0] = t;
  return s;
}

msg::SourceReport WireReport(std::uint32_t robot, std::uint64_t seq, bool confirmed, Uv uv) {
  msg::SourceReport r;
  r.robot_id(robot);
  r.mission_id(fuzz::kMission.value());
  r.seq(seq);
  r.kind(confirmed ? msg::SOURCE_REPORT_KIND_CONFIRMED : msg::SOURCE_REPORT_KIND_CANDIDATE);
  r.mission_time_s(6.0);
  const Eigen::Vector3d p = fuzz::Surface().PointAt(uv);
  r.p_W().x(p.x());
  r.p_W().y(p.y());
  r.p_W().z(p.z());
  r.uv().u_m(uv.x());
  r.uv().v_m(uv.y());
  r.peak_mps2(5e-4);
  r.niche_members({robot, robot + 1});
  return r;
}

// Robot `robot`'s report `seq` moving its report `refines` to uv.
msg::SourceReport WireRefinement(std::uint32_t robot, std::uint64_t seq, std::uint64_t refines, Uv uv) {
  msg::SourceReport r = WireReport(robot, seq, true, uv);
  r.kind(msg::SOURCE_REPORT_KIND_REFINED);
  r.refines_seq(refines);
  return r;
}

msg::MissionCommand WireCommand(msg::CommandKind kind) {
  msg::MissionCommand c;
  c.mission_id(fuzz::kMission.value());
  c.command_id(1);
  c.kind(kind);
  c.issued_by("operator");
  return c;
}

void IngestSeeds() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Bytes good;
  Append(good, 0, Cdr<msg::RobotStatePubSubType>(WireState(1, 1, 1.0, Uv(0.2, 0.3))));
  Append(good, 1, Cdr<msg::VibrationSampleBatchPubSubType>(
                      Batch(1, 0, {WireSample(0, Uv(0.2, 0.3), 2e-4), WireSample(1, Uv(0.25, 0.3), 3e-4)})));
  Append(good, 1, Cdr<msg::VibrationSampleBatchPubSubType>(Batch(1, 0, {WireSample(1, Uv(0.25, 0.3), 3e-4)})));
  Append(good, 0, Cdr<msg::RobotStatePubSubType>(WireState(2, 1, 2.0, Uv(0.7, 0.2))));
  Append(good, 2, Cdr<msg::SourceReportPubSubType>(WireReport(1, 0, true, Uv(0.4, 0.3))));
  Append(good, 2, Cdr<msg::SourceReportPubSubType>(WireReport(2, 0, true, Uv(0.41, 0.3))));
  Append(good, 2, Cdr<msg::SourceReportPubSubType>(WireRefinement(1, 1, 0, Uv(0.45, 0.3))));
  Append(good, 3, Cdr<msg::MissionCommandPubSubType>(WireCommand(msg::COMMAND_KIND_PAUSE)));
  Append(good, 3, Cdr<msg::MissionCommandPubSubType>(WireCommand(msg::COMMAND_KIND_RESUME)));
  Write("ingest", "mission", good);

  Bytes bad;
  Append(bad, 1, Cdr<msg::VibrationSampleBatchPubSubType>(Batch(1, 0, {WireSample(0, Uv(nan, 0.3), 2e-4)})));
  Append(bad, 1, Cdr<msg::VibrationSampleBatchPubSubType>(Batch(1, 1, {WireSample(1, Uv(3.0, 0.3), 2e-4)})));
  Append(bad, 1, Cdr<msg::VibrationSampleBatchPubSubType>(Batch(1, 2, {WireSample(2, Uv(0.2, 0.3), -1.0)})));
  msg::RobotState far = WireState(3, ~std::uint64_t{1}, 1e300, Uv(0.2, 0.3));
  far.state(static_cast<msg::ControlState>(99));
  far.niche_partner(-5);
  Append(bad, 0, Cdr<msg::RobotStatePubSubType>(far));
  msg::VibrationSampleBatch other = Batch(4, 0, {WireSample(0, Uv(0.2, 0.3), 2e-4)});
  other.mission_id(8);
  Append(bad, 1, Cdr<msg::VibrationSampleBatchPubSubType>(other));
  Append(bad, 3, Cdr<msg::MissionCommandPubSubType>(WireCommand(static_cast<msg::CommandKind>(77))));
  Write("ingest", "rejected", bad);

  // A batch whose sequence length says 1000 but whose bytes end early, and a bare header.
  Bytes cut = Truncated(Cdr<msg::VibrationSampleBatchPubSubType>(
                            Batch(1, 0, {WireSample(0, Uv(0.2, 0.3), 2e-4), WireSample(1, Uv(0.2, 0.3), 2e-4)})),
                        40);
  cut[20] = 0xe8;
  cut[21] = 0x03;
  Bytes truncated;
  Append(truncated, 1, cut);
  Append(truncated, 0, Bytes{0x00, 0x01, 0x00, 0x00});
  Write("ingest", "truncated", truncated);
}

msg::QueryRequest Request(msg::QueryKind kind) {
  msg::QueryRequest r;
  r.request_id(1);
  r.client_id(42);
  r.kind(kind);
  return r;
}

void QuerySeeds() {
  for (auto [kind, name] : std::vector<std::pair<msg::QueryKind, const char*>>{
           {msg::QUERY_KIND_STATUS, "status"},
           {msg::QUERY_KIND_ROBOTS, "robots"},
           {msg::QUERY_KIND_SOURCES, "sources"},
           {msg::QUERY_KIND_MAP_EXPORT, "map-export"}}) {
    Write("query", name, Cdr<msg::QueryRequestPubSubType>(Request(kind)));
  }
  msg::QueryRequest at = Request(msg::QUERY_KIND_CERTAINTY_AT);
  at.point().u_m(0.3);
  at.point().v_m(0.3);
  Write("query", "certainty-at", Cdr<msg::QueryRequestPubSubType>(at));
  at.point().u_m(std::numeric_limits<double>::quiet_NaN());
  Write("query", "certainty-at-nan", Cdr<msg::QueryRequestPubSubType>(at));
  at.point().u_m(9.0);
  Write("query", "certainty-at-outside", Cdr<msg::QueryRequestPubSubType>(at));
  msg::QueryRequest region = Request(msg::QUERY_KIND_REGION_COVERAGE);
  region.region().u_min_m(0.1);
  region.region().u_max_m(0.6);
  region.region().v_min_m(0.0);
  region.region().v_max_m(0.4);
  Write("query", "region", Cdr<msg::QueryRequestPubSubType>(region));
  region.region().u_max_m(-1.0);
  Write("query", "region-inverted", Cdr<msg::QueryRequestPubSubType>(region));
  msg::QueryRequest least = Request(msg::QUERY_KIND_LEAST_COVERED);
  least.k(3);
  least.window_m(0.2);
  Write("query", "least-covered", Cdr<msg::QueryRequestPubSubType>(least));
  least.k(1000);
  Write("query", "least-covered-k", Cdr<msg::QueryRequestPubSubType>(least));
  msg::QueryRequest command = Request(msg::QUERY_KIND_COMMAND);
  command.command(msg::COMMAND_KIND_PAUSE);
  Write("query", "command-pause", Cdr<msg::QueryRequestPubSubType>(command));
  command.command(msg::COMMAND_KIND_RESUME);
  Write("query", "command-resume", Cdr<msg::QueryRequestPubSubType>(command));
  msg::QueryRequest events = Request(msg::QUERY_KIND_EVENTS);
  events.since_seq(1);
  Write("query", "events", Cdr<msg::QueryRequestPubSubType>(events));
  Write("query", "alarms", Cdr<msg::QueryRequestPubSubType>(Request(msg::QUERY_KIND_ALARMS)));
  msg::QueryRequest commands = Request(msg::QUERY_KIND_COMMANDS);
  Write("query", "commands", Cdr<msg::QueryRequestPubSubType>(commands));
  commands.command_id(12345);
  Write("query", "commands-unknown-id", Cdr<msg::QueryRequestPubSubType>(commands));
  Write("query", "unknown-kind", Cdr<msg::QueryRequestPubSubType>(Request(static_cast<msg::QueryKind>(99))));
  Write("query", "truncated", Truncated(Cdr<msg::QueryRequestPubSubType>(at), 17));
}

CoverageMap Observed() {
  CoverageMap map(fuzz::Surface(), CoverageMapParams{});
  for (const Uv& uv : {Uv(0.1, 0.1), Uv(0.5, 0.3), Uv(0.9, 0.5)}) map.Observe(uv);
  return map;
}

void OtSeeds() {
  std::ostringstream ot;
  Observed().WriteOt(ot);
  const Bytes good = Of(ot.str());
  Write("ot_import", "observed.ot", good);
  std::ostringstream empty;
  CoverageMap(fuzz::Surface(), CoverageMapParams{}).WriteOt(empty);
  Write("ot_import", "unobserved.ot", Of(empty.str()));
  Write("ot_import", "truncated.ot", Truncated(good, good.size() / 2));
  Write("ot_import", "flipped.ot", Flipped(good, good.size() - 9));
  const CylinderSurface other(4.0, 0.5, 0.6);
  std::ostringstream foreign;
  CoverageMap(other, CoverageMapParams{}).WriteOt(foreign);
  Write("ot_import", "other-surface.ot", Of(foreign.str()));
}

// merge_ot: the .ot files of region shards (WriteOt of shard maps) as the sharded export merges
// them, one "@@ shard" line before each file.
std::string OtOf(const CoverageMap& map) {
  std::ostringstream out;
  map.WriteOt(out);
  return out.str();
}

CoverageMap ObservedShard(int index, int count, double resolution_m = CoverageMapParams{}.resolution_m) {
  CoverageMapParams params;
  params.shard = ShardId{index, count};
  params.resolution_m = resolution_m;
  CoverageMap map(fuzz::Surface(), params);
  for (const Uv& uv : {Uv(0.1, 0.1), Uv(0.45, 0.3), Uv(0.55, 0.3), Uv(0.9, 0.5)}) map.Observe(uv);
  return map;
}

Bytes Shards(const std::vector<std::string>& files) {
  std::string input;
  for (const std::string& file : files) input += "@@ shard\n" + file;
  return Of(input);
}

void MergeOtSeeds() {
  const std::string first = OtOf(ObservedShard(0, 2));
  const std::string second = OtOf(ObservedShard(1, 2));
  Write("merge_ot", "two-shards", Shards({first, second}));
  Write("merge_ot", "three-shards", Shards({OtOf(ObservedShard(0, 3)), OtOf(ObservedShard(1, 3)), OtOf(ObservedShard(2, 3))}));
  Write("merge_ot", "shard-and-whole-map", Shards({first, OtOf(Observed())}));
  Write("merge_ot", "one-file", Of(OtOf(Observed())));
  std::ostringstream empty;
  octomap::OcTree(CoverageMapParams{}.resolution_m).write(empty);
  Write("merge_ot", "empty-tree-and-shard", Shards({empty.str(), first}));
  Write("merge_ot", "other-resolution", Shards({first, OtOf(ObservedShard(1, 2, 0.2))}));
  Write("merge_ot", "truncated", Shards({first, second.substr(0, second.size() / 2)}));
  const Bytes flipped = Flipped(Of(second), second.size() - 9);
  Write("merge_ot", "flipped", Shards({first, std::string(flipped.begin(), flipped.end())}));
}

void CheckpointSeeds() {
  TwinModel model(fuzz::Surface(), fuzz::ModelParams());
  const auto states = {WireState(1, 1, 1.0, Uv(0.2, 0.3)), WireState(2, 1, 2.0, Uv(0.7, 0.2))};
  for (const auto& s : states) model.IngestState(wire::FromMsg(s), fuzz::Now());
  for (const auto& r : wire::FromMsg(Batch(1, 0, {WireSample(0, Uv(0.2, 0.3), 2e-4), WireSample(3, Uv(0.3, 0.3), 2e-4)}))) {
    model.IngestSample(r, fuzz::Now());
  }
  model.IngestReport(wire::FromMsg(WireReport(1, 0, true, Uv(0.4, 0.3))), fuzz::Now());
  model.IngestReport(wire::FromMsg(WireReport(2, 0, true, Uv(0.41, 0.3))), fuzz::Now());
  model.IngestReport(wire::FromMsg(WireRefinement(1, 1, 0, Uv(0.45, 0.3))), fuzz::Now());
  const Bytes file = EncodeCheckpoint(model.Snapshot());
  auto moded = [](std::uint8_t mode, const Bytes& b) {
    Bytes out{mode};
    out.insert(out.end(), b.begin(), b.end());
    return out;
  };
  Write("checkpoint", "mission", moded(0, file));
  Write("checkpoint", "mission-fix-crc", moded(1, file));
  Write("checkpoint", "empty-model", moded(1, EncodeCheckpoint(TwinModel(fuzz::Surface(), fuzz::ModelParams()).Snapshot())));
  Write("checkpoint", "truncated", moded(0, Truncated(file, file.size() - 7)));
  Write("checkpoint", "flipped", moded(0, Flipped(file, file.size() / 2)));
  Write("checkpoint", "flipped-fix-crc", moded(1, Flipped(file, file.size() / 2)));
  TwinModelParams other = fuzz::ModelParams();
  other.mission_id = MissionId(8);
  Write("checkpoint", "other-mission", moded(1, EncodeCheckpoint(TwinModel(fuzz::Surface(), other).Snapshot())));
  // Once restored: a negative mission time (checkpoint_test keeps it reaching TwinModel::Restore).
  TwinModelSnapshot negative = model.Snapshot();
  negative.elapsed_s = -5.0;
  WriteRegression("checkpoint", "negative-elapsed-time-fixed-crc", moded(1, EncodeCheckpoint(negative)));
}
}  // namespace

// mcap: a small closed recording (two channels, several zstd chunks), the same uncompressed, one
// cut by a SIGKILL (no summary), and broken variants.
Bytes McapFile(int zstd_level, bool close) {
  const fs::path path = fs::temp_directory_path() / ("make_seeds_" + std::to_string(::getpid()) + ".mcap");
  {
    auto writer = std::make_unique<mcap::Writer>(
        path, mcap::WriterOptions{.chunk_size_bytes = 200, .zstd_level = zstd_level});
    const std::string idl = "module m { struct A { long x; }; };";
    const auto schema = writer->AddSchema("m::A", "omgidl", Of(idl));
    const auto a = writer->AddChannel(schema, "swarmtwin/robot/state", "cdr", {{"writer_guid", "01.02"}});
    const auto b = writer->AddChannel(schema, "swarmtwin/robot/samples", "cdr", {});
    writer->AddMetadata({"swarmtwin", {{"mission_id", "1"}}});
    for (std::uint32_t i = 0; i < 40; ++i) {
      const Bytes payload{0, 1, 0, 0, static_cast<std::uint8_t>(i), 0, 0, 0};
      writer->Write({.channel_id = i % 3 == 0 ? b : a, .sequence = i, .log_time_ns = 1000 + i,
                     .publish_time_ns = 900 + i, .data = payload});
    }
    if (close) {
      writer->Close();
    } else {
      writer->Flush();
      writer.release();  // leaks the descriptor, as a killed process would: no summary
    }
  }
  std::ifstream in(path, std::ios::binary);
  Bytes bytes((std::istreambuf_iterator<char>(in)), {});
  fs::remove(path);
  return bytes;
}

void McapSeeds() {
  const Bytes closed = McapFile(3, true);
  Write("mcap", "closed", closed);
  Write("mcap", "uncompressed", McapFile(0, true));
  const Bytes cut = McapFile(3, false);
  Write("mcap", "killed", cut);
  Write("mcap", "truncated", Truncated(closed, closed.size() / 2));
  Write("mcap", "flipped-chunk", Flipped(closed, 120));
  Write("mcap", "flipped-summary", Flipped(closed, closed.size() - 60));
  Write("mcap", "wrong-magic", Flipped(closed, 1));
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_ROOT (tests/fuzz/corpus)\n", argv[0]);
    return 2;
  }
  g_root = fs::path(argv[1]).lexically_normal();
  if (!g_root.has_filename()) g_root = g_root.parent_path();  // "tests/fuzz/corpus/"
  IngestSeeds();
  QuerySeeds();
  OtSeeds();
  MergeOtSeeds();
  CheckpointSeeds();
  McapSeeds();
  std::printf("make_seeds: wrote the binary seeds under %s\n", g_root.c_str());
  return 0;
}
