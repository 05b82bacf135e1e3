#pragma once
// One distinctive sample of every topic type, the same in every process, for round-trip tests.

#include "services/dds/topic_traits.hpp"

#include <tuple>

namespace swarmtwin::test {

inline msg::Vec3 V(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}
inline msg::SurfacePoint Uv(double u, double v) {
  msg::SurfacePoint p;
  p.u_m(u);
  p.v_m(v);
  return p;
}

template <typename T>
T MakeSample(int i);

template <>
inline msg::RobotState MakeSample(int i) {
  msg::RobotState s;
  s.robot_id(7 + i);
  s.mission_id(3);
  s.seq(1000 + i);
  s.mission_time_s(12.5 + i);
  s.p_W(V(1.0, 2.0, 3.0 + i));
  s.uv(Uv(0.25, 0.5));
  s.heading_rad(-1.25);
  s.state(msg::CONTROL_STATE_PSO);
  s.niche_partner(2);
  s.seconds_in_state({1, 2, 3, 4, 5, 6, 7.5});
  s.samples_sent(99);
  return s;
}
template <>
inline msg::VibrationSampleBatch MakeSample(int i) {
  msg::VibrationSampleBatch b;
  b.robot_id(5);
  b.mission_id(3);
  b.batch_seq(i);
  for (int k = 0; k < 200; ++k) {
    msg::VibrationSample s;
    s.seq(10 * i + k);
    s.mission_time_s(k * 0.01);
    s.p_W(V(k, -k, 0.5));
    s.uv(Uv(0.1 * k, 0.2));
    s.amplitude_mps2(4.5e-4 + k * 1e-7);
    b.samples().push_back(s);
  }
  return b;
}
template <>
inline msg::SourceReport MakeSample(int i) {
  msg::SourceReport r;
  r.robot_id(4);
  r.mission_id(3);
  r.seq(i);
  r.kind(msg::SOURCE_REPORT_KIND_CONFIRMED);
  r.mission_time_s(100.0);
  r.p_W(V(4, 0, 1));
  r.uv(Uv(2.0, 3.0));
  r.peak_mps2(5e-4);
  r.niche_members({4, 6});
  return r;
}
template <>
inline msg::NicheMessage MakeSample(int i) {
  msg::NicheMessage m;
  m.mission_id(3);
  m.kind(msg::NICHE_MESSAGE_KIND_ACCEPT);
  m.from_robot(1);
  m.to_robot(2);
  m.niche_id(77 + i);
  m.target_uv(Uv(1.0, 1.0));
  m.mission_time_s(5.0);
  return m;
}
template <>
inline msg::ConfirmedSource MakeSample(int i) {
  msg::ConfirmedSource s;
  s.source_id(i);
  s.mission_id(3);
  s.uv(Uv(3.5, 0.5));
  s.p_W(V(1, 2, 0.5));
  s.uncertainty_m(0.05);
  s.peak_mps2(4.9e-4);
  s.confirmed_by({1, 2});
  s.time_found_s(321.0);
  s.has_ground_truth(true);
  s.error_m(0.07);
  return s;
}
template <>
inline msg::MissionStatus MakeSample(int i) {
  msg::MissionStatus s;
  s.mission_id(3 + i);
  s.phase(msg::MISSION_PHASE_RUNNING);
  s.coverage_fraction(0.42);
  s.mean_certainty(0.4);
  s.covered_cells(420);
  s.total_cells(1000);
  s.coverage_threshold(0.8);
  s.sources_confirmed(2);
  s.robots_alive(8);
  s.robots_lost(0);
  s.robots_by_state({3, 2, 1, 1, 1, 0, 0});
  s.elapsed_s(640.0);
  s.time_complete_s(-1.0);
  s.samples_accepted(123456);
  s.samples_duplicate(7);
  s.samples_rejected(3);
  s.sample_gaps(1);
  return s;
}
template <>
inline msg::CoverageTile MakeSample(int i) {
  msg::CoverageTile t;
  t.tile_id(i);
  t.mission_id(3);
  t.tile_u(1);
  t.tile_v(2);
  t.cells_u(16);
  t.cells_v(16);
  t.cell_m(0.1);
  t.version(9);
  for (int k = 0; k < 256; ++k) t.certainty().push_back(static_cast<uint8_t>(k));
  return t;
}
template <>
inline msg::MissionCommand MakeSample(int i) {
  msg::MissionCommand c;
  c.mission_id(3);
  c.command_id(i);
  c.kind(msg::COMMAND_KIND_PAUSE);
  c.issued_by("operator-console");
  return c;
}
template <>
inline msg::QueryRequest MakeSample(int i) {
  msg::QueryRequest r;
  r.client_id(0xBEEF);
  r.request_id(i + 1);
  r.kind(msg::QUERY_KIND_LEAST_COVERED);
  r.point(Uv(1, 2));
  msg::SurfaceRect rect;
  rect.u_min_m(0);
  rect.u_max_m(1);
  rect.v_min_m(2);
  rect.v_max_m(3);
  r.region(rect);
  r.k(5);
  r.window_m(0.5);
  r.command(msg::COMMAND_KIND_RESUME);
  return r;
}
template <>
inline msg::QueryReply MakeSample(int i) {
  msg::QueryReply r;
  r.client_id(0xBEEF);
  r.request_id(i + 1);
  r.chunk_index(0);
  r.chunk_count(1);
  r.kind(msg::QUERY_KIND_MAP_EXPORT);
  r.error_code(0);
  r.error_msg("");
  r.status(MakeSample<msg::MissionStatus>(0));
  r.robots().push_back(MakeSample<msg::RobotState>(0));
  r.sources().push_back(MakeSample<msg::ConfirmedSource>(0));
  r.certainty_known(true);
  r.certainty(0.75);
  for (int k = 0; k < 50000; ++k) r.map_bytes().push_back(static_cast<uint8_t>(k * 31));
  return r;
}

using AllTopicTypes =
    std::tuple<msg::RobotState, msg::VibrationSampleBatch, msg::SourceReport, msg::NicheMessage,
               msg::ConfirmedSource, msg::MissionStatus, msg::CoverageTile, msg::MissionCommand,
               msg::QueryRequest, msg::QueryReply>;

}  // namespace swarmtwin::test
