#include "tests/interop/fastdds_json.hpp"

#include <string>

namespace swarmtwin::interop {

using nlohmann::json;

namespace {
template <typename E>
json Enum(E value) {
  return static_cast<std::int64_t>(value);
}

template <typename Container>
json Array(const Container& values) {
  json out = json::array();
  for (const auto& v : values) out.push_back(v);
  return out;
}

template <typename Container>
json ObjectArray(const Container& values) {
  json out = json::array();
  for (const auto& v : values) out.push_back(ToJson(v));
  return out;
}
}  // namespace

json ToJson(const msg::Vec3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

json ToJson(const msg::SurfacePoint& p) { return {{"u_m", p.u_m()}, {"v_m", p.v_m()}}; }

json ToJson(const msg::SurfaceRect& r) {
  return {{"u_min_m", r.u_min_m()}, {"u_max_m", r.u_max_m()}, {"v_min_m", r.v_min_m()},
          {"v_max_m", r.v_max_m()}};
}

json ToJson(const msg::RobotState& s) {
  return {{"robot_id", s.robot_id()},
          {"mission_id", s.mission_id()},
          {"seq", s.seq()},
          {"mission_time_s", s.mission_time_s()},
          {"p_W", ToJson(s.p_W())},
          {"uv", ToJson(s.uv())},
          {"heading_rad", s.heading_rad()},
          {"state", Enum(s.state())},
          {"niche_partner", s.niche_partner()},
          {"seconds_in_state", Array(s.seconds_in_state())},
          {"samples_sent", s.samples_sent()}};
}

json ToJson(const msg::VibrationSample& s) {
  return {{"seq", s.seq()},
          {"mission_time_s", s.mission_time_s()},
          {"p_W", ToJson(s.p_W())},
          {"uv", ToJson(s.uv())},
          {"amplitude_mps2", s.amplitude_mps2()}};
}

json ToJson(const msg::VibrationSampleBatch& b) {
  return {{"robot_id", b.robot_id()},
          {"mission_id", b.mission_id()},
          {"batch_seq", b.batch_seq()},
          {"samples", ObjectArray(b.samples())}};
}

json ToJson(const msg::SourceReport& r) {
  return {{"robot_id", r.robot_id()},
          {"mission_id", r.mission_id()},
          {"seq", r.seq()},
          {"kind", Enum(r.kind())},
          {"mission_time_s", r.mission_time_s()},
          {"p_W", ToJson(r.p_W())},
          {"uv", ToJson(r.uv())},
          {"peak_mps2", r.peak_mps2()},
          {"niche_members", Array(r.niche_members())},
          {"refines_seq", r.refines_seq()}};
}

json ToJson(const msg::NicheMessage& m) {
  return {{"mission_id", m.mission_id()},
          {"kind", Enum(m.kind())},
          {"from_robot", m.from_robot()},
          {"to_robot", m.to_robot()},
          {"niche_id", m.niche_id()},
          {"target_uv", ToJson(m.target_uv())},
          {"mission_time_s", m.mission_time_s()}};
}

json ToJson(const msg::ConfirmedSource& s) {
  return {{"source_id", s.source_id()},
          {"mission_id", s.mission_id()},
          {"uv", ToJson(s.uv())},
          {"p_W", ToJson(s.p_W())},
          {"uncertainty_m", s.uncertainty_m()},
          {"peak_mps2", s.peak_mps2()},
          {"confirmed_by", Array(s.confirmed_by())},
          {"time_found_s", s.time_found_s()},
          {"has_ground_truth", s.has_ground_truth()},
          {"error_m", s.error_m()}};
}

json ToJson(const msg::MissionStatus& s) {
  return {{"mission_id", s.mission_id()},
          {"shard_index", s.shard_index()},
          {"shard_count", s.shard_count()},
          {"phase", Enum(s.phase())},
          {"coverage_fraction", s.coverage_fraction()},
          {"mean_certainty", s.mean_certainty()},
          {"covered_cells", s.covered_cells()},
          {"total_cells", s.total_cells()},
          {"covered_area_m2", s.covered_area_m2()},
          {"total_area_m2", s.total_area_m2()},
          {"coverage_threshold", s.coverage_threshold()},
          {"sources_confirmed", s.sources_confirmed()},
          {"robots_alive", s.robots_alive()},
          {"robots_lost", s.robots_lost()},
          {"robots_by_state", Array(s.robots_by_state())},
          {"elapsed_s", s.elapsed_s()},
          {"time_complete_s", s.time_complete_s()},
          {"samples_accepted", s.samples_accepted()},
          {"samples_duplicate", s.samples_duplicate()},
          {"samples_rejected", s.samples_rejected()},
          {"sample_gaps", s.sample_gaps()},
          {"checkpoint_failures", s.checkpoint_failures()},
          {"persistence_error", s.persistence_error().to_string()},
          {"states_accepted", s.states_accepted()},
          {"states_rejected", s.states_rejected()},
          {"reports_accepted", s.reports_accepted()},
          {"reports_rejected", s.reports_rejected()},
          {"rejected_by_reason", Array(s.rejected_by_reason())},
          {"robot_restarts", s.robot_restarts()},
          {"records_old_incarnation", s.records_old_incarnation()},
          {"dds_samples_lost", s.dds_samples_lost()},
          {"dds_samples_rejected", s.dds_samples_rejected()},
          {"dds_incompatible_writers", s.dds_incompatible_writers()}};
}

json ToJson(const msg::CoverageTile& t) {
  return {{"tile_id", t.tile_id()},     {"shard_index", t.shard_index()},
          {"mission_id", t.mission_id()}, {"tile_u", t.tile_u()},
          {"tile_v", t.tile_v()},       {"cells_u", t.cells_u()},       {"cells_v", t.cells_v()},
          {"cell_m", t.cell_m()},       {"version", t.version()},
          {"certainty", Array(t.certainty())}};
}

json ToJson(const msg::MissionCommand& c) {
  return {{"mission_id", c.mission_id()},
          {"command_id", c.command_id()},
          {"kind", Enum(c.kind())},
          {"issued_by", c.issued_by().to_string()}};
}

json ToJson(const msg::QueryRequest& r) {
  return {{"request_id", r.request_id()}, {"client_id", r.client_id()},
          {"kind", Enum(r.kind())},       {"point", ToJson(r.point())},
          {"region", ToJson(r.region())}, {"k", r.k()},
          {"window_m", r.window_m()},     {"command", Enum(r.command())},
          {"at_time", r.at_time()},       {"at_mission_time_s", r.at_mission_time_s()}};
}

json ToJson(const msg::RegionCoverage& r) {
  return {{"region", ToJson(r.region())},
          {"covered_fraction", r.covered_fraction()},
          {"mean_certainty", r.mean_certainty()},
          {"cells", r.cells()},
          {"area_m2", r.area_m2()}};
}

json ToJson(const msg::QueryReply& r) {
  return {{"request_id", r.request_id()},
          {"client_id", r.client_id()},
          {"chunk_index", r.chunk_index()},
          {"chunk_count", r.chunk_count()},
          {"shard_index", r.shard_index()},
          {"shard_count", r.shard_count()},
          {"kind", Enum(r.kind())},
          {"error_code", r.error_code()},
          {"error_msg", r.error_msg().to_string()},
          {"status", ToJson(r.status())},
          {"robots", ObjectArray(r.robots())},
          {"sources", ObjectArray(r.sources())},
          {"certainty_known", r.certainty_known()},
          {"certainty", r.certainty()},
          {"regions", ObjectArray(r.regions())},
          {"map_bytes", Array(r.map_bytes())}};
}

namespace {
// Test values: both signs, many magnitudes' worth of mantissa bits, always finite (JSON).
class Gen {
 public:
  Gen(std::mt19937_64& rng, std::uint32_t index) : rng_(rng), index_(index) {}
  double Value() { return std::uniform_real_distribution<double>(-1000.0, 1000.0)(rng_); }
  std::uint64_t U64() { return rng_(); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(rng_()); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(rng_()); }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }
  bool Bool() { return (rng_() & 1u) != 0; }
  std::uint32_t Below(std::uint32_t n) { return static_cast<std::uint32_t>(rng_() % n); }
  std::uint32_t Length(std::uint32_t bound) {
    if (index_ == 0) return 0;
    if (index_ == 1) return bound;
    return Below(bound + 1);
  }
  std::string String(std::uint32_t bound) {
    static constexpr char kAlphabet[] =
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 _-/.:\"\\\t\n{}";
    std::string s(Length(bound), ' ');
    for (char& c : s) c = kAlphabet[Below(sizeof kAlphabet - 1)];
    return s;
  }
  msg::Vec3 Vec3() {
    msg::Vec3 v;
    v.x(Value());
    v.y(Value());
    v.z(Value());
    return v;
  }
  msg::SurfacePoint Point() {
    msg::SurfacePoint p;
    p.u_m(Value());
    p.v_m(Value());
    return p;
  }
  msg::SurfaceRect Rect() {
    msg::SurfaceRect r;
    r.u_min_m(Value());
    r.u_max_m(Value());
    r.v_min_m(Value());
    r.v_max_m(Value());
    return r;
  }
  std::vector<std::uint32_t> U32s(std::uint32_t bound) {
    std::vector<std::uint32_t> out(Length(bound));
    for (auto& v : out) v = U32();
    return out;
  }
  std::vector<std::uint8_t> Octets(std::uint32_t bound) {
    std::vector<std::uint8_t> out(Length(bound));
    for (auto& v : out) v = static_cast<std::uint8_t>(rng_());
    return out;
  }

  msg::RobotState RobotState(std::uint32_t robot_id) {
    msg::RobotState s;
    s.robot_id(robot_id);
    s.mission_id(U32());
    s.seq(U64());
    s.mission_time_s(Value());
    s.p_W(Vec3());
    s.uv(Point());
    s.heading_rad(Value());
    s.state(static_cast<msg::ControlState>(Below(msg::CONTROL_STATE_COUNT)));
    s.niche_partner(I32());
    for (auto& t : s.seconds_in_state()) t = Value();
    s.samples_sent(U64());
    return s;
  }
  msg::ConfirmedSource Source(std::uint32_t source_id) {
    msg::ConfirmedSource s;
    s.source_id(source_id);
    s.mission_id(U32());
    s.uv(Point());
    s.p_W(Vec3());
    s.uncertainty_m(Value());
    s.peak_mps2(Value());
    s.confirmed_by(U32s(msg::MAX_NICHE_MEMBERS));
    s.time_found_s(Value());
    s.has_ground_truth(Bool());
    s.error_m(Value());
    return s;
  }
  msg::MissionStatus Status(std::uint32_t mission_id) {
    msg::MissionStatus s;
    s.mission_id(mission_id);
    s.shard_index(U16());
    s.shard_count(U16());
    s.phase(static_cast<msg::MissionPhase>(Below(5)));
    s.coverage_fraction(Value());
    s.mean_certainty(Value());
    s.covered_cells(U32());
    s.total_cells(U32());
    s.covered_area_m2(Value());
    s.total_area_m2(Value());
    s.coverage_threshold(Value());
    s.sources_confirmed(U32());
    s.robots_alive(U32());
    s.robots_lost(U32());
    for (auto& n : s.robots_by_state()) n = U32();
    s.elapsed_s(Value());
    s.time_complete_s(Value());
    s.samples_accepted(U64());
    s.samples_duplicate(U64());
    s.samples_rejected(U64());
    s.sample_gaps(U64());
    s.checkpoint_failures(U64());
    s.persistence_error(String(msg::MAX_PERSISTENCE_ERROR));
    s.states_accepted(U64());
    s.states_rejected(U64());
    s.reports_accepted(U64());
    s.reports_rejected(U64());
    for (auto& n : s.rejected_by_reason()) n = U64();
    s.robot_restarts(U64());
    s.records_old_incarnation(U64());
    s.dds_samples_lost(U64());
    s.dds_samples_rejected(U64());
    s.dds_incompatible_writers(U64());
    return s;
  }

 private:
  std::mt19937_64& rng_;
  std::uint32_t index_;
};
}  // namespace

template <>
msg::RobotState MakeSample<msg::RobotState>(std::mt19937_64& rng, std::uint32_t index) {
  return Gen(rng, index).RobotState(index + 1);
}

template <>
msg::VibrationSampleBatch MakeSample<msg::VibrationSampleBatch>(std::mt19937_64& rng,
                                                                std::uint32_t index) {
  Gen g(rng, index);
  msg::VibrationSampleBatch b;
  b.robot_id(index + 1);
  b.mission_id(g.U32());
  b.batch_seq(g.U64());
  b.samples().resize(g.Length(msg::MAX_SAMPLES_PER_BATCH));
  for (auto& s : b.samples()) {
    s.seq(g.U64());
    s.mission_time_s(g.Value());
    s.p_W(g.Vec3());
    s.uv(g.Point());
    s.amplitude_mps2(g.Value());
  }
  return b;
}

template <>
msg::SourceReport MakeSample<msg::SourceReport>(std::mt19937_64& rng, std::uint32_t index) {
  Gen g(rng, index);
  msg::SourceReport r;
  r.robot_id(g.U32());
  r.mission_id(g.U32());
  r.seq(index + 1);
  r.kind(static_cast<msg::SourceReportKind>(g.Below(3)));
  r.mission_time_s(g.Value());
  r.p_W(g.Vec3());
  r.uv(g.Point());
  r.peak_mps2(g.Value());
  r.niche_members(g.U32s(msg::MAX_NICHE_MEMBERS));
  r.refines_seq(index);
  return r;
}

template <>
msg::NicheMessage MakeSample<msg::NicheMessage>(std::mt19937_64& rng, std::uint32_t index) {
  Gen g(rng, index);
  msg::NicheMessage m;
  m.mission_id(g.U32());
  m.kind(static_cast<msg::NicheMessageKind>(g.Below(4)));
  m.from_robot(g.U32());
  m.to_robot(g.U32());
  m.niche_id(index + 1);
  m.target_uv(g.Point());
  m.mission_time_s(g.Value());
  return m;
}

template <>
msg::ConfirmedSource MakeSample<msg::ConfirmedSource>(std::mt19937_64& rng, std::uint32_t index) {
  return Gen(rng, index).Source(index + 1);
}

template <>
msg::MissionStatus MakeSample<msg::MissionStatus>(std::mt19937_64& rng, std::uint32_t index) {
  return Gen(rng, index).Status(index + 1);
}

template <>
msg::CoverageTile MakeSample<msg::CoverageTile>(std::mt19937_64& rng, std::uint32_t index) {
  Gen g(rng, index);
  msg::CoverageTile t;
  t.tile_id(index + 1);
  t.shard_index(g.U16());
  t.mission_id(g.U32());
  t.tile_u(g.U16());
  t.tile_v(g.U16());
  t.cells_u(g.U16());
  t.cells_v(g.U16());
  t.cell_m(g.Value());
  t.version(g.U64());
  t.certainty(g.Octets(msg::TILE_CELLS));
  return t;
}

template <>
msg::MissionCommand MakeSample<msg::MissionCommand>(std::mt19937_64& rng, std::uint32_t index) {
  Gen g(rng, index);
  msg::MissionCommand c;
  c.mission_id(g.U32());
  c.command_id(index + 1);
  c.kind(static_cast<msg::CommandKind>(g.Below(4)));
  c.issued_by(g.String(64));
  return c;
}

template <>
msg::QueryRequest MakeSample<msg::QueryRequest>(std::mt19937_64& rng, std::uint32_t index) {
  Gen g(rng, index);
  msg::QueryRequest r;
  r.request_id(index + 1);
  r.client_id(g.U32());
  r.kind(static_cast<msg::QueryKind>(g.Below(8)));
  r.point(g.Point());
  r.region(g.Rect());
  r.k(g.U32());
  r.window_m(g.Value());
  r.command(static_cast<msg::CommandKind>(g.Below(4)));
  r.at_time(g.Bool());
  r.at_mission_time_s(g.Value());
  return r;
}

template <>
msg::QueryReply MakeSample<msg::QueryReply>(std::mt19937_64& rng, std::uint32_t index) {
  Gen g(rng, index);
  msg::QueryReply r;
  r.request_id(index + 1);
  r.client_id(g.U32());
  r.chunk_index(g.U32());
  r.chunk_count(g.U32());
  r.shard_index(g.U16());
  r.shard_count(g.U16());
  r.kind(static_cast<msg::QueryKind>(g.Below(8)));
  r.error_code(g.I32());
  r.error_msg(g.String(256));
  r.status(g.Status(g.U32()));
  r.robots().resize(g.Length(msg::MAX_ROBOTS_PER_REPLY));
  for (auto& s : r.robots()) s = g.RobotState(g.U32());
  r.sources().resize(g.Length(msg::MAX_SOURCES_PER_REPLY));
  for (auto& s : r.sources()) s = g.Source(g.U32());
  r.certainty_known(g.Bool());
  r.certainty(g.Value());
  r.regions().resize(g.Length(msg::MAX_REGIONS_PER_REPLY));
  for (auto& c : r.regions()) {
    c.region(g.Rect());
    c.covered_fraction(g.Value());
    c.mean_certainty(g.Value());
    c.cells(g.U32());
    c.area_m2(g.Value());
  }
  r.map_bytes(g.Octets(msg::MAX_MAP_BYTES_PER_REPLY));
  return r;
}

template <> const char* IdentityOf<msg::RobotState>() { return "robot_id"; }
template <> const char* IdentityOf<msg::VibrationSampleBatch>() { return "robot_id"; }
template <> const char* IdentityOf<msg::SourceReport>() { return "seq"; }
template <> const char* IdentityOf<msg::NicheMessage>() { return "niche_id"; }
template <> const char* IdentityOf<msg::ConfirmedSource>() { return "source_id"; }
template <> const char* IdentityOf<msg::MissionStatus>() { return "mission_id"; }
template <> const char* IdentityOf<msg::CoverageTile>() { return "tile_id"; }
template <> const char* IdentityOf<msg::MissionCommand>() { return "command_id"; }
template <> const char* IdentityOf<msg::QueryRequest>() { return "request_id"; }
template <> const char* IdentityOf<msg::QueryReply>() { return "request_id"; }

}  // namespace swarmtwin::interop
