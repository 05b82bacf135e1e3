#include "twin/model/twin_model.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <cmath>
#include <sstream>

namespace swarmtwin {
namespace {

TwinModelParams Validated(const Surface& surface, TwinModelParams params) {
  if (!std::isfinite(params.completion_coverage) || params.completion_coverage <= 0.0 ||
      params.completion_coverage > 1.0) {
    ThrowInvalidArgument("TwinModel: TwinModelParams.completion_coverage = " +
                         FormatNumber(params.completion_coverage) + " is not valid; expected a fraction in (0, 1]");
  }
  for (std::size_t i = 0; i < params.ground_truth_uv_S.size(); ++i) {
    const Uv& uv = params.ground_truth_uv_S[i];
    if (!surface.Contains(uv)) {
      ThrowInvalidArgument("TwinModel: TwinModelParams.ground_truth_uv_S[" + std::to_string(i) + "] = " +
                           FormatVector(uv) + " is not valid; expected a finite point of the patch [0, " +
                           FormatNumber(surface.u_length_m()) + "] x [0, " +
                           FormatNumber(surface.v_length_m()) + "]");
    }
  }
  return params;
}

}  // namespace

std::string_view ToString(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::kPending: return "PENDING";
    case MissionPhase::kRunning: return "RUNNING";
    case MissionPhase::kPaused: return "PAUSED";
    case MissionPhase::kComplete: return "COMPLETE";
    case MissionPhase::kAborted: return "ABORTED";
  }
  return "UNKNOWN";
}

TwinModel::TwinModel(const Surface& surface, TwinModelParams params)
    : surface_(surface),
      params_(Validated(surface, std::move(params))),
      map_(surface_, params_.coverage),
      gate_(surface_, params_.mission_id, params_.ingest),
      sources_(surface_, params_.fusion),
      robots_(params_.robots),
      tiler_(map_, params_.tiles, version_) {
  // Cells whose certainty a sample can raise have representative points within the sensor
  // cutoff; a pixel reads the cell whose voxel holds its centre, at most a voxel diagonal
  // (√3·resolution) from that point, plus half a pixel of rounding: 2 resolutions + a pixel.
  tile_refresh_radius_m_ = params_.coverage.sensor.cutoff_m() +
                           2.0 * params_.coverage.resolution_m + tiler_.layout().pixel_m;
}

void TwinModel::Accepted(double mission_time_s) {
  if (phase_ == MissionPhase::kPending) phase_ = MissionPhase::kRunning;
  elapsed_s_ = std::max(elapsed_s_, mission_time_s);
}

void TwinModel::CheckCompletion() {
  if (phase_ != MissionPhase::kRunning && phase_ != MissionPhase::kPaused) return;
  if (map_.covered_fraction() < params_.completion_coverage) return;
  phase_ = MissionPhase::kComplete;
  time_complete_s_ = latest_sample_time_s_;
}

IngestResult TwinModel::IngestSample(const SampleRecord& sample, SteadyTime now) {
  IngestResult result = gate_.AdmitSample(sample);
  Bump();
  if (result.outcome == IngestOutcome::kRejected) return result;
  robots_.Heard(sample.robot_id, now);
  if (!result.accepted()) return result;
  const Uv uv_S = surface_.Normalize(sample.uv_S);
  Accepted(sample.mission_time_s);
  latest_sample_time_s_ = std::max(latest_sample_time_s_, sample.mission_time_s);
  if (map_.Observe(uv_S) > 0) {
    tiler_.RefreshAround(map_, uv_S, tile_refresh_radius_m_, version_);
  }
  CheckCompletion();
  return result;
}

IngestResult TwinModel::IngestState(const RobotStateRecord& state, SteadyTime now) {
  const RobotView* known = robots_.Find(state.robot_id);
  IngestResult result = gate_.AdmitState(state, known != nullptr ? &known->state : nullptr);
  Bump();
  if (result.outcome == IngestOutcome::kRejected) return result;
  if (!result.accepted()) {
    robots_.Heard(state.robot_id, now);
    return result;
  }
  RobotStateRecord normalized = state;
  normalized.uv_S = surface_.Normalize(state.uv_S);
  robots_.Update(normalized, now);
  Accepted(state.mission_time_s);
  return result;
}

ReportIngestResult TwinModel::IngestReport(const SourceReportRecord& report, SteadyTime now) {
  ReportIngestResult result{gate_.AdmitReport(report), std::nullopt};
  Bump();
  if (result.ingest.outcome == IngestOutcome::kRejected) return result;
  robots_.Heard(report.robot_id, now);
  if (!result.ingest.accepted()) return result;
  Accepted(report.mission_time_s);
  result.fusion = sources_.Add(report);
  if (result.fusion->outcome != FusionOutcome::kPending) ++sources_version_;
  return result;
}

CommandResult TwinModel::Apply(const MissionCommandRecord& command) {
  CommandResult result;
  const MissionPhase before = phase_;
  const auto refuse = [&](const std::string& why) {
    result.applied = false;
    result.phase = phase_;
    result.message = why;
    return result;
  };
  if (command.mission_id != params_.mission_id) {
    return refuse("MissionCommandRecord: mission_id = " + std::to_string(command.mission_id.value()) +
                  " is not this twin's mission; expected " +
                  std::to_string(params_.mission_id.value()));
  }
  const std::string phase_name(ToString(phase_));
  switch (command.kind) {
    case MissionCommandKind::kStart:
      if (phase_ != MissionPhase::kPending) {
        return refuse("start: the mission is " + phase_name + "; start applies to PENDING");
      }
      phase_ = MissionPhase::kRunning;
      break;
    case MissionCommandKind::kPause:
      if (phase_ != MissionPhase::kRunning) {
        return refuse("pause: the mission is " + phase_name + "; pause applies to RUNNING");
      }
      phase_ = MissionPhase::kPaused;
      break;
    case MissionCommandKind::kResume:
      if (phase_ != MissionPhase::kPaused) {
        return refuse("resume: the mission is " + phase_name + "; resume applies to PAUSED");
      }
      phase_ = MissionPhase::kRunning;
      break;
    case MissionCommandKind::kAbort:
      if (phase_ == MissionPhase::kComplete || phase_ == MissionPhase::kAborted) {
        return refuse("abort: the mission is already " + phase_name);
      }
      phase_ = MissionPhase::kAborted;
      break;
    default:
      return refuse("MissionCommandRecord: kind = " + std::to_string(static_cast<int>(command.kind)) +
                    " is not a command; expected 0..3 (start, pause, resume, abort)");
  }
  Bump();
  result.applied = true;
  result.phase = phase_;
  result.message = std::string(ToString(before)) + " -> " + std::string(ToString(phase_));
  return result;
}

bool TwinModel::Tick(SteadyTime now) {
  if (!robots_.ExpireLeases(now)) return false;
  Bump();
  return true;
}

MissionStatus TwinModel::status() const {
  MissionStatus s;
  s.mission_id = params_.mission_id;
  s.shard = params_.coverage.shard;
  s.phase = phase_;
  s.coverage_fraction = map_.covered_fraction();
  s.mean_certainty = map_.mean_certainty();
  s.covered_cells = map_.covered_cells();
  s.total_cells = map_.cell_count();
  s.total_area_m2 = map_.area_m2();
  s.covered_area_m2 = map_.covered_fraction() * s.total_area_m2;
  s.completion_coverage = params_.completion_coverage;
  s.covered_threshold = params_.coverage.covered_threshold;
  s.sources_confirmed = sources_.sources().size();
  s.pending_reports = sources_.pending().size();
  s.robots_total = robots_.size();
  s.robots_alive = robots_.alive_count();
  s.robots_lost = robots_.lost_count();
  s.robots_by_state = robots_.alive_by_state();
  s.seconds_by_state = robots_.seconds_by_state();
  s.elapsed_s = elapsed_s_;
  s.time_complete_s = time_complete_s_;
  s.ingest = gate_.counters();
  s.version = version_;
  return s;
}

TruthEvaluation TwinModel::Evaluate() const { return sources_.Evaluate(params_.ground_truth_uv_S); }

std::optional<double> TwinModel::CertaintyAt(const Eigen::Vector3d& p_W) const {
  if (!p_W.allFinite()) {
    ThrowInvalidArgument("TwinModel::CertaintyAt: p_W = " + FormatVector(p_W) + " is not finite");
  }
  return map_.CertaintyAt(p_W);
}

std::optional<double> TwinModel::CertaintyAtUv(const Uv& uv_S) const {
  if (!uv_S.allFinite()) {
    ThrowInvalidArgument("TwinModel::CertaintyAtUv: uv_S = " + FormatVector(uv_S) + " is not finite");
  }
  return map_.CertaintyAtUv(surface_.Normalize(uv_S));
}

RegionCoverage TwinModel::CoverageOf(const RectUv& region) const {
  const bool finite = std::isfinite(region.u_min_m) && std::isfinite(region.u_max_m) &&
                      std::isfinite(region.v_min_m) && std::isfinite(region.v_max_m);
  if (!finite || region.u_min_m >= region.u_max_m || region.v_min_m >= region.v_max_m) {
    ThrowInvalidArgument("TwinModel::CoverageOf: region [" + FormatNumber(region.u_min_m) + ", " +
                         FormatNumber(region.u_max_m) + "] x [" + FormatNumber(region.v_min_m) + ", " +
                         FormatNumber(region.v_max_m) +
                         "] is not valid; expected finite bounds with u_min < u_max and v_min < v_max");
  }
  return map_.CoverageOf(region);
}

std::vector<RegionCoverage> TwinModel::LeastCovered(double window_m, double stride_m,
                                                    std::size_t k) const {
  if (!std::isfinite(window_m) || window_m <= 0.0) {
    ThrowInvalidArgument("TwinModel::LeastCovered: window_m = " + FormatNumber(window_m) +
                         " is not valid; expected a finite value > 0");
  }
  if (!std::isfinite(stride_m) || stride_m <= 0.0) {
    ThrowInvalidArgument("TwinModel::LeastCovered: stride_m = " + FormatNumber(stride_m) +
                         " is not valid; expected a finite value > 0");
  }
  if (k == 0) ThrowInvalidArgument("TwinModel::LeastCovered: k = 0 is not valid; expected k >= 1");
  return map_.LeastCovered(window_m, stride_m, k);
}

void TwinModel::WriteOt(std::ostream& out) const { map_.WriteOt(out); }

std::string TwinModel::ExportOt() const {
  std::ostringstream out(std::ios::binary);
  map_.WriteOt(out);
  return std::move(out).str();
}

TwinModelSnapshot TwinModel::Snapshot() const {
  TwinModelSnapshot s;
  s.mission_id = params_.mission_id;
  s.surface_kind = surface_.kind();
  s.u_length_m = surface_.u_length_m();
  s.v_length_m = surface_.v_length_m();
  s.resolution_m = params_.coverage.resolution_m;
  s.cell_count = map_.cell_count();
  for (std::size_t i = 0; i < map_.cell_count(); ++i) {
    const double c = map_.certainty(i);
    if (c > 0.0) s.certainties.emplace_back(static_cast<std::uint32_t>(i), c);
  }
  s.phase = phase_;
  s.elapsed_s = elapsed_s_;
  s.latest_sample_time_s = latest_sample_time_s_;
  s.time_complete_s = time_complete_s_;
  s.version = version_;
  s.sources_version = sources_version_;
  s.ingest = gate_.state();
  s.robots = robots_.state();
  s.sources = sources_.state();
  return s;
}

void TwinModel::Restore(const TwinModelSnapshot& s) {
  const std::string where = "TwinModel::Restore: ";
  if (s.mission_id != params_.mission_id) {
    ThrowInvalidArgument(where + "the snapshot is for mission " + std::to_string(s.mission_id.value()) +
                         "; this twin runs mission " + std::to_string(params_.mission_id.value()));
  }
  if (s.surface_kind != surface_.kind() || s.u_length_m != surface_.u_length_m() ||
      s.v_length_m != surface_.v_length_m() || s.resolution_m != params_.coverage.resolution_m ||
      s.cell_count != map_.cell_count()) {
    ThrowInvalidArgument(where + "the snapshot is for a " + s.surface_kind + " of " +
                         FormatNumber(s.u_length_m) + " x " + FormatNumber(s.v_length_m) + " m at " +
                         FormatNumber(s.resolution_m) + " m (" + std::to_string(s.cell_count) +
                         " cells); this twin has a " + surface_.kind() + " of " +
                         FormatNumber(surface_.u_length_m()) + " x " + FormatNumber(surface_.v_length_m()) +
                         " m at " + FormatNumber(params_.coverage.resolution_m) + " m (" +
                         std::to_string(map_.cell_count()) + " cells)");
  }
  if (static_cast<std::size_t>(s.phase) >= kMissionPhaseCount) {
    ThrowInvalidArgument(where + "phase = " + std::to_string(static_cast<int>(s.phase)) + " is not a phase");
  }
  // Mission times are maxima from 0: a negative one is as corrupt as a non-finite one.
  auto time_ok = [](double t) { return std::isfinite(t) && t >= 0.0; };
  if (!time_ok(s.elapsed_s) || !time_ok(s.latest_sample_time_s) ||
      (s.time_complete_s && !time_ok(*s.time_complete_s))) {
    ThrowInvalidArgument(where + "a mission time is negative or not finite (elapsed_s " + FormatNumber(s.elapsed_s) +
                         ", latest_sample_time_s " + FormatNumber(s.latest_sample_time_s) + "); expected finite values >= 0");
  }
  for (const auto& robot : s.robots) {
    if (!ControlStateFromIndex(static_cast<int>(robot.state.control_state))) {
      ThrowInvalidArgument(where + "robot " + std::to_string(robot.state.robot_id.value()) +
                           " has control_state " + std::to_string(static_cast<int>(robot.state.control_state)) +
                           "; expected 0.." + std::to_string(kControlStateCount - 1));
    }
  }
  // Build and check everything aside first, so that a bad snapshot changes nothing.
  CoverageMap map(surface_, params_.coverage);
  for (const auto& [cell, certainty] : s.certainties) {
    if (cell >= map.cell_count() || !std::isfinite(certainty) || certainty < 0.0 ||
        certainty > 1.0) {
      ThrowInvalidArgument(where + "cell " + std::to_string(cell) + " certainty " + FormatNumber(certainty) +
                           " is not valid; expected a cell below " + std::to_string(map.cell_count()) +
                           " and a certainty in [0, 1]");
    }
    map.Raise(cell, certainty);
  }
  IngestGate gate(surface_, params_.mission_id, params_.ingest);
  gate.Restore(s.ingest);
  SourceRegistry sources(surface_, params_.fusion);
  sources.Restore(s.sources);
  RobotRegistry robots(params_.robots);
  robots.Restore(s.robots);

  // Commit: nothing below throws.
  map_ = std::move(map);
  gate_ = std::move(gate);
  sources_ = std::move(sources);
  robots_ = std::move(robots);
  phase_ = s.phase;
  elapsed_s_ = s.elapsed_s;
  latest_sample_time_s_ = s.latest_sample_time_s;
  time_complete_s_ = s.time_complete_s;
  version_ = std::max(version_, s.version) + 1;
  sources_version_ = std::max(sources_version_, s.sources_version) + 1;
  tiler_.RefreshAll(map_, version_);
}

}  // namespace swarmtwin
