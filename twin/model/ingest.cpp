#include "twin/model/ingest.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace swarmtwin {
namespace {

constexpr std::uint64_t kReservedSeq = std::numeric_limits<std::uint64_t>::max();

Rejection MakeRejection(RejectReason reason, std::string message) {
  return Rejection{reason, std::move(message)};
}

void RequirePositiveParam(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument, std::string("IngestGate: IngestParams.") + name +
                                                 " = " + FormatNumber(value) +
                                                 " is not valid; expected a finite value > 0");
  }
}

}  // namespace

std::uint64_t IngestCounters::rejected_total() const {
  std::uint64_t total = 0;
  for (const std::uint64_t count : rejected_by_reason) total += count;
  return total;
}

// ----------------------------------------------------------------------------------------------
// SequenceTracker

SequenceTracker::SequenceTracker(std::uint64_t first_seq, std::size_t max_holes)
    : next_(first_seq), max_holes_(max_holes) {
  SWARMTWIN_DEMAND(max_holes_ > 0);
}

SequenceTracker::Result SequenceTracker::Observe(std::uint64_t seq) {
  SWARMTWIN_DEMAND(seq != kReservedSeq);
  Result result;
  if (seq >= next_) {
    result.mark = Mark::kNew;
    result.gap = seq - next_;
    if (result.gap > 0) {
      holes_.emplace(next_, seq);
      missing_ += result.gap;
      while (holes_.size() > max_holes_) {
        const auto oldest = holes_.begin();
        const std::uint64_t length = oldest->second - oldest->first;
        missing_ -= length;
        result.forgotten += length;
        holes_.erase(oldest);
      }
    }
    next_ = seq + 1;
    return result;
  }
  auto it = holes_.upper_bound(seq);
  if (it == holes_.begin()) {
    result.mark = Mark::kDuplicate;
    return result;
  }
  --it;
  const std::uint64_t begin = it->first;
  const std::uint64_t end = it->second;
  if (seq >= end) {
    result.mark = Mark::kDuplicate;
    return result;
  }
  result.mark = Mark::kLate;
  --missing_;
  holes_.erase(it);
  if (begin < seq) holes_.emplace(begin, seq);
  if (seq + 1 < end) holes_.emplace(seq + 1, end);
  return result;
}

bool SequenceTracker::Seen(std::uint64_t seq) const {
  if (seq >= next_) return false;
  auto it = holes_.upper_bound(seq);
  if (it == holes_.begin()) return true;
  --it;
  return seq >= it->second;
}

SequenceTracker::State SequenceTracker::state() const {
  State out;
  out.next = next_;
  out.holes.assign(holes_.begin(), holes_.end());
  return out;
}

SequenceTracker SequenceTracker::FromState(const State& state, std::size_t max_holes) {
  SequenceTracker tracker(0, max_holes);
  tracker.next_ = state.next;
  std::uint64_t previous_end = 0;
  for (std::size_t i = 0; i < state.holes.size(); ++i) {
    const auto [begin, end] = state.holes[i];
    if (begin >= end || end > state.next || (i > 0 && begin <= previous_end)) {
      throw Error(ErrorCode::kInvalidArgument,
                  "SequenceTracker::FromState: hole " + std::to_string(i) + " = [" +
                      std::to_string(begin) + ", " + std::to_string(end) +
                      ") is not valid; expected non-empty, sorted, disjoint, non-adjacent holes "
                      "below next = " + std::to_string(state.next));
    }
    tracker.holes_.emplace_hint(tracker.holes_.end(), begin, end);
    tracker.missing_ += end - begin;
    previous_end = end;
  }
  return tracker;
}

// ----------------------------------------------------------------------------------------------
// IngestGate

std::string IngestGate::RecordName::str() const {
  return std::string(kind) + " robot " + std::to_string(robot_id.value()) + " seq " +
         std::to_string(seq);
}

IngestGate::IngestGate(const Surface& surface, MissionId mission_id, IngestParams params)
    : surface_(&surface), mission_id_(mission_id), params_(params) {
  RequirePositiveParam("surface_tolerance_m", params_.surface_tolerance_m);
  RequirePositiveParam("uv_tolerance_m", params_.uv_tolerance_m);
  RequirePositiveParam("max_amplitude_mps2", params_.max_amplitude_mps2);
  RequirePositiveParam("max_mission_time_s", params_.max_mission_time_s);
  if (params_.max_time_lead_s) RequirePositiveParam("max_time_lead_s", *params_.max_time_lead_s);
  if (params_.first_seq >= params_.max_seq || params_.max_seq == kReservedSeq) {
    throw Error(ErrorCode::kInvalidArgument,
                "IngestGate: IngestParams.first_seq = " + std::to_string(params_.first_seq) +
                    " and max_seq = " + std::to_string(params_.max_seq) +
                    " are not valid; expected first_seq < max_seq < 2^64 - 1");
  }
  const auto require_count = [](const char* name, std::size_t value) {
    if (value == 0) {
      throw Error(ErrorCode::kInvalidArgument,
                  std::string("IngestGate: IngestParams.") + name + " = 0 is not valid; expected >= 1");
    }
  };
  require_count("max_holes", params_.max_holes);
  require_count("max_robots", params_.max_robots);
  require_count("max_retired_incarnations", params_.max_retired_incarnations);
}

std::optional<Rejection> IngestGate::CheckMission(const RecordName& name,
                                                  MissionId mission_id) const {
  if (mission_id == mission_id_) return std::nullopt;
  return MakeRejection(RejectReason::kUnknownMission,
                       name.str() + ": mission_id = " + std::to_string(mission_id.value()) +
                           " is not this twin's mission; expected " +
                           std::to_string(mission_id_.value()));
}

std::optional<Rejection> IngestGate::CheckFinitePlace(const RecordName& name,
                                                      const Eigen::Vector3d& p_W,
                                                      const Uv& uv_S) const {
  if (!p_W.allFinite()) {
    return MakeRejection(RejectReason::kNotFinite,
                         name.str() + ": p_W = " + FormatVector(p_W) + " is not finite");
  }
  if (!uv_S.allFinite()) {
    return MakeRejection(RejectReason::kNotFinite,
                         name.str() + ": uv_S = " + FormatVector(uv_S) + " is not finite");
  }
  return std::nullopt;
}

std::optional<Rejection> IngestGate::CheckPlace(const RecordName& name,
                                                const Eigen::Vector3d& p_W,
                                                const Uv& uv_S) const {
  const Uv uv = surface_->Normalize(uv_S);
  if (!surface_->Contains(uv)) {
    return MakeRejection(RejectReason::kOffSurface,
                         name.str() + ": uv_S = " + FormatVector(uv_S) +
                             " is outside the patch; expected u in [0, " +
                             FormatNumber(surface_->u_length_m()) + "] and v in [0, " +
                             FormatNumber(surface_->v_length_m()) + "] m");
  }
  // Fast path, one PointAt instead of a Project: p_W within fast_m of uv's point passes both
  // checks below. Project finds the patch point nearest p_W, at most fast_m away, so its chord to
  // uv's point is at most 2 fast_m, and a geodesic on a cylinder or plane is at most π/2 its chord.
  const double fast_m = std::min(params_.surface_tolerance_m, params_.uv_tolerance_m / std::numbers::pi);
  if ((surface_->PointAt(uv) - p_W).squaredNorm() <= fast_m * fast_m) return CheckInspectable(name, uv_S, uv);
  const std::optional<Uv> projected = surface_->Project(p_W, params_.surface_tolerance_m);
  if (!projected) {
    return MakeRejection(RejectReason::kOffSurface,
                         name.str() + ": p_W = " + FormatVector(p_W) +
                             " is not on the surface; expected within " +
                             FormatNumber(params_.surface_tolerance_m) + " m of the patch");
  }
  const double disagreement_m = surface_->Distance(uv, *projected);
  if (disagreement_m > params_.uv_tolerance_m) {
    return MakeRejection(RejectReason::kOffSurface,
                         name.str() + ": p_W = " + FormatVector(p_W) + " lies at uv " +
                             FormatVector(*projected) + ", " + FormatNumber(disagreement_m) +
                             " m from uv_S = " + FormatVector(uv_S) + "; expected <= " +
                             FormatNumber(params_.uv_tolerance_m) + " m");
  }
  return CheckInspectable(name, uv_S, uv);
}

std::optional<Rejection> IngestGate::CheckInspectable(const RecordName& name, const Uv& uv_S,
                                                      const Uv& uv) const {
  if (!surface_->IsInspectable(uv)) {
    std::string obstacle_text;
    for (const RectUv& obstacle : surface_->obstacles()) {
      if (obstacle.Contains(uv) ||
          (surface_->wraps_u() && obstacle.Contains(Uv(uv.x() + surface_->u_length_m(), uv.y())))) {
        obstacle_text = " [" + FormatNumber(obstacle.u_min_m) + ", " +
                        FormatNumber(obstacle.u_max_m) + "] x [" +
                        FormatNumber(obstacle.v_min_m) + ", " +
                        FormatNumber(obstacle.v_max_m) + "]";
        break;
      }
    }
    return MakeRejection(RejectReason::kInsideObstacle,
                         name.str() + ": uv_S = " + FormatVector(uv_S) + " is inside obstacle" +
                             obstacle_text + "; expected an inspectable point");
  }
  return std::nullopt;
}

std::optional<Rejection> IngestGate::CheckSeq(const RecordName& name) const {
  if (name.seq < params_.first_seq || name.seq >= params_.max_seq) {
    return MakeRejection(RejectReason::kInvalidValue,
                         name.str() + ": seq = " + std::to_string(name.seq) +
                             " is not valid; expected " + std::to_string(params_.first_seq) +
                             " <= seq < " + std::to_string(params_.max_seq));
  }
  return std::nullopt;
}

std::optional<Rejection> IngestGate::CheckAmplitude(const RecordName& name, const char* field,
                                                    double value_mps2) const {
  if (value_mps2 < 0.0 || value_mps2 > params_.max_amplitude_mps2) {
    return MakeRejection(RejectReason::kAmplitudeOutOfRange,
                         name.str() + ": " + field + " = " + FormatNumber(value_mps2) +
                             " m/s^2 is outside [0, " +
                             FormatNumber(params_.max_amplitude_mps2) + "] m/s^2");
  }
  return std::nullopt;
}

std::optional<Rejection> IngestGate::CheckTime(const RecordName& name,
                                               double mission_time_s) const {
  if (mission_time_s < 0.0) {
    return MakeRejection(RejectReason::kNegativeTime,
                         name.str() + ": mission_time_s = " + FormatNumber(mission_time_s) +
                             " is before the mission start; expected >= 0");
  }
  if (mission_time_s > params_.max_mission_time_s) {
    return MakeRejection(RejectReason::kTimeOutOfRange,
                         name.str() + ": mission_time_s = " + FormatNumber(mission_time_s) +
                             " is not a credible mission time; expected <= " +
                             FormatNumber(params_.max_mission_time_s) + " s");
  }
  return std::nullopt;
}

std::optional<Rejection> IngestGate::CheckClock(const RecordName& name,
                                                double mission_time_s) const {
  if (!params_.max_time_lead_s || !clock_s_ ||
      mission_time_s <= *clock_s_ + *params_.max_time_lead_s) {
    return std::nullopt;
  }
  return MakeRejection(RejectReason::kTimeOutOfRange,
                       name.str() + ": mission_time_s = " + FormatNumber(mission_time_s) + " is " +
                           FormatNumber(mission_time_s - *clock_s_) +
                           " s ahead of the mission clock " + FormatNumber(*clock_s_) +
                           " s; expected at most " + FormatNumber(*params_.max_time_lead_s) +
                           " s ahead");
}

std::optional<Rejection> IngestGate::CheckCounters(const RecordName& name,
                                                   const RobotStateRecord& state,
                                                   const RobotStateRecord& previous) const {
  const auto backwards = [&](const std::string& field, const std::string& value,
                             const std::string& before) {
    return MakeRejection(RejectReason::kCounterBackwards,
                         name.str() + ": " + field + " = " + value +
                             " is below the previous state's " + before + " (seq " +
                             std::to_string(previous.seq) + "); expected a cumulative value >= " +
                             before);
  };
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    if (state.seconds_in_state[i] >= previous.seconds_in_state[i]) continue;
    return backwards("seconds_in_state[" + std::string(ToString(static_cast<ControlState>(i))) + "]",
                     FormatNumber(state.seconds_in_state[i]),
                     FormatNumber(previous.seconds_in_state[i]));
  }
  if (state.samples_sent < previous.samples_sent) {
    return backwards("samples_sent", std::to_string(state.samples_sent),
                     std::to_string(previous.samples_sent));
  }
  return std::nullopt;
}

std::optional<Rejection> IngestGate::CheckFiniteNumber(const RecordName& name, const char* field,
                                                       double value) const {
  if (std::isfinite(value)) return std::nullopt;
  return MakeRejection(RejectReason::kNotFinite,
                       name.str() + ": " + field + " = " + FormatNumber(value) + " is not finite");
}

// Order of checks, for every kind: mission, finiteness of every number, seq, time, place, ranges.
std::optional<Rejection> IngestGate::Check(const SampleRecord& sample) const {
  const RecordName name{"sample", sample.robot_id, sample.seq};
  if (auto r = CheckMission(name, sample.mission_id)) return r;
  if (auto r = CheckFiniteNumber(name, "mission_time_s", sample.mission_time_s)) return r;
  if (auto r = CheckFiniteNumber(name, "amplitude_mps2", sample.amplitude_mps2)) return r;
  if (auto r = CheckFinitePlace(name, sample.p_W, sample.uv_S)) return r;
  if (auto r = CheckSeq(name)) return r;
  if (auto r = CheckTime(name, sample.mission_time_s)) return r;
  if (auto r = CheckPlace(name, sample.p_W, sample.uv_S)) return r;
  return CheckAmplitude(name, "amplitude_mps2", sample.amplitude_mps2);
}

std::optional<Rejection> IngestGate::Check(const RobotStateRecord& state) const {
  const RecordName name{"state", state.robot_id, state.seq};
  if (auto r = CheckMission(name, state.mission_id)) return r;
  if (auto r = CheckFiniteNumber(name, "mission_time_s", state.mission_time_s)) return r;
  if (auto r = CheckFiniteNumber(name, "heading_rad", state.heading_rad)) return r;
  if (auto r = CheckFinitePlace(name, state.p_W, state.uv_S)) return r;
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    if (std::isfinite(state.seconds_in_state[i])) continue;
    const std::string field = std::string("seconds_in_state[") +
                              std::string(ToString(static_cast<ControlState>(i))) + "]";
    if (auto r = CheckFiniteNumber(name, field.c_str(), state.seconds_in_state[i])) return r;
  }
  if (!ControlStateFromIndex(static_cast<int>(state.control_state))) {
    return MakeRejection(RejectReason::kInvalidValue,
                         name.str() + ": control_state = " +
                             std::to_string(static_cast<int>(state.control_state)) +
                             " is not a control state; expected 0.." +
                             std::to_string(kControlStateCount - 1));
  }
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    if (state.seconds_in_state[i] >= 0.0) continue;
    return MakeRejection(RejectReason::kInvalidValue,
                         name.str() + ": seconds_in_state[" +
                             std::string(ToString(static_cast<ControlState>(i))) + "] = " +
                             FormatNumber(state.seconds_in_state[i]) +
                             " is negative; expected cumulative seconds >= 0");
  }
  // The wire's NO_ROBOT (-1) arrives as no partner; any other negative id as one above INT32_MAX.
  constexpr std::uint32_t kMaxRobotId = std::numeric_limits<std::int32_t>::max();
  if (state.niche_partner && state.niche_partner->value() > kMaxRobotId) {
    return MakeRejection(RejectReason::kInvalidValue,
                         name.str() + ": niche_partner = " +
                             std::to_string(static_cast<std::int32_t>(state.niche_partner->value())) +
                             " is not a robot id; expected -1 (NO_ROBOT) or 0.." +
                             std::to_string(kMaxRobotId));
  }
  if (auto r = CheckSeq(name)) return r;
  if (auto r = CheckTime(name, state.mission_time_s)) return r;
  return CheckPlace(name, state.p_W, state.uv_S);
}

std::optional<Rejection> IngestGate::Check(const SourceReportRecord& report) const {
  const RecordName name{"report", report.robot_id, report.seq};
  if (auto r = CheckMission(name, report.mission_id)) return r;
  if (auto r = CheckFiniteNumber(name, "mission_time_s", report.mission_time_s)) return r;
  if (auto r = CheckFiniteNumber(name, "peak_mps2", report.peak_mps2)) return r;
  if (auto r = CheckFinitePlace(name, report.p_W, report.uv_S)) return r;
  if (auto r = CheckSeq(name)) return r;
  if (report.refines_seq && (*report.refines_seq < params_.first_seq || *report.refines_seq >= report.seq)) {
    return MakeRejection(RejectReason::kInvalidValue,
                         name.str() + ": refines_seq = " + std::to_string(*report.refines_seq) +
                             " is not valid; a refinement corrects an earlier report of its robot, expected " +
                             std::to_string(params_.first_seq) + " <= refines_seq < seq = " +
                             std::to_string(report.seq));
  }
  if (auto r = CheckTime(name, report.mission_time_s)) return r;
  if (auto r = CheckPlace(name, report.p_W, report.uv_S)) return r;
  return CheckAmplitude(name, "peak_mps2", report.peak_mps2);
}

std::pair<IngestGate::Lookup, IngestGate::RobotSequences*> IngestGate::SequencesOf(
    RobotId robot_id, std::uint64_t incarnation) {
  const auto fresh = [&] {
    return RobotSequences{SequenceTracker(params_.first_seq, params_.max_holes),
                          SequenceTracker(params_.first_seq, params_.max_holes),
                          std::nullopt, 0.0, incarnation, {}};
  };
  auto it = robots_.find(robot_id);
  if (it == robots_.end()) {
    if (robots_.size() >= params_.max_robots) return {Lookup::kTooMany, nullptr};
    return {Lookup::kFound, &robots_.emplace(robot_id, fresh()).first->second};
  }
  RobotSequences& robot = it->second;
  if (incarnation == 0 || incarnation == robot.incarnation) return {Lookup::kFound, &robot};
  if (robot.incarnation == 0) {
    robot.incarnation = incarnation;
    return {Lookup::kFound, &robot};
  }
  std::vector<std::uint64_t>& retired = robot.retired_incarnations;
  if (std::find(retired.begin(), retired.end(), incarnation) != retired.end()) {
    return {Lookup::kOldIncarnation, nullptr};
  }
  retired.push_back(robot.incarnation);
  if (retired.size() > params_.max_retired_incarnations) retired.erase(retired.begin());
  std::vector<std::uint64_t> keep = std::move(retired);
  robot = fresh();
  robot.retired_incarnations = std::move(keep);
  ++counters_.robot_restarts;
  return {Lookup::kFound, &robot};
}

IngestGate::Admission IngestGate::Admit(const RecordName& name, std::uint64_t incarnation,
                                        double mission_time_s, std::uint64_t& kind_counter) {
  if (auto rejection = CheckClock(name, mission_time_s)) {
    return {nullptr, Reject(std::move(*rejection), kind_counter)};
  }
  const auto [lookup, sequences] = SequencesOf(name.robot_id, incarnation);
  switch (lookup) {
    case Lookup::kFound: break;
    case Lookup::kTooMany:
      return {nullptr,
              Reject(MakeRejection(RejectReason::kTooManyRobots,
                                   name.str() + ": robot " + std::to_string(name.robot_id.value()) +
                                       " is one more than the " +
                                       std::to_string(params_.max_robots) +
                                       " robots this twin tracks; expected at most max_robots = " +
                                       std::to_string(params_.max_robots) + " distinct robot ids"),
                     kind_counter)};
    case Lookup::kOldIncarnation: {
      ++counters_.records_old_incarnation;
      IngestResult ignored;
      ignored.outcome = IngestOutcome::kDuplicate;
      return {nullptr, ignored};
    }
  }
  return {sequences, std::nullopt};
}

void IngestGate::Advance(double mission_time_s) {
  if (!clock_s_ || mission_time_s > *clock_s_) clock_s_ = mission_time_s;
}

IngestResult IngestGate::Reject(Rejection rejection, std::uint64_t& kind_counter) {
  ++kind_counter;
  ++counters_.rejected_by_reason[static_cast<std::size_t>(rejection.reason)];
  IngestResult result;
  result.outcome = IngestOutcome::kRejected;
  result.rejection = std::move(rejection);
  return result;
}

IngestResult IngestGate::AdmitSample(const SampleRecord& sample) {
  if (auto rejection = Check(sample)) return Reject(std::move(*rejection), counters_.samples_rejected);
  const RecordName name{"sample", sample.robot_id, sample.seq};
  Admission admission =
      Admit(name, sample.incarnation, sample.mission_time_s, counters_.samples_rejected);
  if (admission.done) return std::move(*admission.done);
  const SequenceTracker::Result mark = admission.sequences->samples.Observe(sample.seq);
  IngestResult result;
  switch (mark.mark) {
    case SequenceTracker::Mark::kDuplicate:
      ++counters_.samples_duplicate;
      result.outcome = IngestOutcome::kDuplicate;
      return result;
    case SequenceTracker::Mark::kLate:
      ++counters_.samples_late;
      --counters_.samples_missing;
      result.late = true;
      break;
    case SequenceTracker::Mark::kNew:
      if (mark.gap > 0) {
        ++counters_.sample_gaps;
        counters_.samples_skipped += mark.gap;
        counters_.samples_missing += mark.gap;
      }
      counters_.samples_missing -= mark.forgotten;
      counters_.samples_forgotten += mark.forgotten;
      break;
  }
  ++counters_.samples_accepted;
  Advance(sample.mission_time_s);
  return result;
}

IngestResult IngestGate::AdmitState(const RobotStateRecord& state,
                                    const RobotStateRecord* previous) {
  if (auto rejection = Check(state)) return Reject(std::move(*rejection), counters_.states_rejected);
  const RecordName name{"state", state.robot_id, state.seq};
  Admission admission =
      Admit(name, state.incarnation, state.mission_time_s, counters_.states_rejected);
  if (admission.done) return std::move(*admission.done);
  RobotSequences& sequences = *admission.sequences;
  IngestResult result;
  if (sequences.last_state_seq && state.seq <= *sequences.last_state_seq) {
    ++counters_.states_stale;
    result.outcome = IngestOutcome::kDuplicate;
    return result;
  }
  if (sequences.last_state_seq && state.mission_time_s < sequences.last_state_time_s) {
    return Reject(MakeRejection(RejectReason::kTimeBackwards,
                                name.str() + ": mission_time_s = " +
                                    FormatNumber(state.mission_time_s) +
                                    " is before the last accepted state's (seq " +
                                    std::to_string(*sequences.last_state_seq) + ") " +
                                    FormatNumber(sequences.last_state_time_s) +
                                    "; expected >= " +
                                    FormatNumber(sequences.last_state_time_s)),
                  counters_.states_rejected);
  }
  // The previous state counts only if it is of this incarnation: a restarted robot counts afresh.
  if (sequences.last_state_seq && previous != nullptr) {
    if (auto r = CheckCounters(name, state, *previous)) {
      return Reject(std::move(*r), counters_.states_rejected);
    }
  }
  sequences.last_state_seq = state.seq;
  sequences.last_state_time_s = state.mission_time_s;
  ++counters_.states_accepted;
  Advance(state.mission_time_s);
  return result;
}

IngestResult IngestGate::AdmitReport(const SourceReportRecord& report) {
  if (auto rejection = Check(report)) return Reject(std::move(*rejection), counters_.reports_rejected);
  const RecordName name{"report", report.robot_id, report.seq};
  Admission admission =
      Admit(name, report.incarnation, report.mission_time_s, counters_.reports_rejected);
  if (admission.done) return std::move(*admission.done);
  const SequenceTracker::Result mark = admission.sequences->reports.Observe(report.seq);
  IngestResult result;
  if (mark.mark == SequenceTracker::Mark::kDuplicate) {
    ++counters_.reports_duplicate;
    result.outcome = IngestOutcome::kDuplicate;
    return result;
  }
  result.late = mark.mark == SequenceTracker::Mark::kLate;
  ++counters_.reports_accepted;
  Advance(report.mission_time_s);
  return result;
}

IngestGate::State IngestGate::state() const {
  State out;
  out.counters = counters_;
  out.robots.reserve(robots_.size());
  for (const auto& [robot_id, sequences] : robots_) {
    out.robots.push_back(RobotSequenceState{robot_id, sequences.samples.state(),
                                            sequences.reports.state(), sequences.last_state_seq,
                                            sequences.last_state_time_s, sequences.incarnation,
                                            sequences.retired_incarnations});
  }
  out.clock_s = clock_s_;
  return out;
}

void IngestGate::Restore(const State& state) {
  std::map<RobotId, RobotSequences> robots;
  for (const RobotSequenceState& robot : state.robots) {
    if (!std::isfinite(robot.last_state_time_s)) {
      throw Error(ErrorCode::kInvalidArgument,
                  "IngestGate::Restore: robot " + std::to_string(robot.robot_id.value()) +
                      " last_state_time_s = " + FormatNumber(robot.last_state_time_s) +
                      " is not finite");
    }
    const bool inserted =
        robots
            .emplace(robot.robot_id,
                     RobotSequences{SequenceTracker::FromState(robot.samples, params_.max_holes),
                                    SequenceTracker::FromState(robot.reports, params_.max_holes),
                                    robot.last_state_seq, robot.last_state_time_s,
                                    robot.incarnation, robot.retired_incarnations})
            .second;
    if (!inserted) {
      throw Error(ErrorCode::kInvalidArgument,
                  "IngestGate::Restore: robot " + std::to_string(robot.robot_id.value()) +
                      " appears twice; expected each robot once");
    }
  }
  if (state.clock_s && !std::isfinite(*state.clock_s)) {
    throw Error(ErrorCode::kInvalidArgument, "IngestGate::Restore: clock_s = " +
                                                 FormatNumber(*state.clock_s) + " is not finite");
  }
  robots_ = std::move(robots);
  counters_ = state.counters;
  clock_s_ = state.clock_s;
}

}  // namespace swarmtwin
