#include "twin/model/source_registry.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace swarmtwin {
namespace {

void RequirePositiveParam(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string("SourceRegistry: SourceFusionParams.") + name + " = " +
                    FormatNumber(value) + " is not valid; expected a finite value > 0");
  }
}

// The robots a report speaks for: the reporter, plus its niche when the niche confirmed.
void AddWitnesses(const PendingReport& report, std::set<RobotId>& robots) {
  robots.insert(report.robot_id);
  if (report.confirmed) robots.insert(report.niche_members.begin(), report.niche_members.end());
}

}  // namespace

SourceRegistry::SourceRegistry(const Surface& surface, SourceFusionParams params)
    : surface_(&surface), params_(params) {
  RequirePositiveParam("merge_radius_m", params_.merge_radius_m);
  RequirePositiveParam("single_report_uncertainty_m", params_.single_report_uncertainty_m);
  if (params_.min_distinct_robots < 1) {
    throw Error(ErrorCode::kInvalidArgument,
                "SourceRegistry: SourceFusionParams.min_distinct_robots = 0 is not valid; "
                "expected >= 1");
  }
  if (params_.max_pending_reports < 1) {
    throw Error(ErrorCode::kInvalidArgument,
                "SourceRegistry: SourceFusionParams.max_pending_reports = 0 is not valid; "
                "expected >= 1");
  }
}

void SourceRegistry::Recompute(std::size_t index) {
  // The mean of the reports as displacements from the first, so that it is right across a
  // wrapping cylinder's seam.
  const std::vector<FusedReport>& reports = fused_[index];
  ConfirmedSource& source = sources_[index];
  SWARMTWIN_DEMAND(!reports.empty());
  source.report_count = reports.size();
  const Uv& anchor_S = reports.front().uv_S;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double sum_squared = 0.0;
  for (const FusedReport& report : reports) {
    const Eigen::Vector2d d = surface_->Displacement(anchor_S, report.uv_S);
    sum += d;
    sum_squared += d.squaredNorm();
  }
  const double n = static_cast<double>(reports.size());
  const Eigen::Vector2d mean_d = sum / n;
  source.uv_S = surface_->Normalize(anchor_S + mean_d);
  source.p_W = surface_->PointAt(source.uv_S);
  const double spread2 = std::max(0.0, sum_squared / n - mean_d.squaredNorm());
  const double step = params_.single_report_uncertainty_m;
  source.uncertainty_m = std::sqrt(spread2 + step * step) / std::sqrt(n);
}

std::optional<FusionResult> SourceRegistry::Refine(RobotId robot, std::uint64_t seq, const Uv& uv_S) {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    for (FusedReport& report : fused_[i]) {
      if (report.robot_id != robot || report.seq != seq) continue;
      report.uv_S = uv_S;
      Recompute(i);
      return FusionResult{FusionOutcome::kRefined, sources_[i].id};
    }
  }
  for (PendingReport& report : pending_) {
    if (report.robot_id != robot || report.seq != seq) continue;
    report.uv_S = uv_S;
    return FusionResult{FusionOutcome::kPending, std::nullopt};
  }
  return std::nullopt;
}

FusionResult SourceRegistry::Add(const SourceReportRecord& report) {
  PendingReport incoming{report.robot_id,        report.seq,       report.confirmed,
                         report.mission_time_s,   surface_->Normalize(report.uv_S),
                         report.peak_mps2,        report.niche_members};
  if (report.refines_seq) {
    if (std::optional<FusionResult> refined = Refine(report.robot_id, *report.refines_seq, incoming.uv_S)) {
      return *refined;
    }
  }
  FusionResult result;

  // 1. Merge into the nearest confirmed source within the radius.
  std::optional<std::size_t> nearest;
  double nearest_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    const double d = surface_->Distance(sources_[i].uv_S, incoming.uv_S);
    if (d <= params_.merge_radius_m && d < nearest_m) {
      nearest = i;
      nearest_m = d;
    }
  }
  if (nearest) {
    ConfirmedSource& source = sources_[*nearest];
    fused_[*nearest].push_back(FusedReport{incoming.robot_id, incoming.seq, incoming.uv_S});
    source.peak_mps2 = std::max(source.peak_mps2, incoming.peak_mps2);
    std::set<RobotId> robots(source.confirmed_by.begin(), source.confirmed_by.end());
    AddWitnesses(incoming, robots);
    source.confirmed_by.assign(robots.begin(), robots.end());
    Recompute(*nearest);
    result.outcome = FusionOutcome::kMerged;
    result.source = source.id;
    return result;
  }

  // 2. Pending; confirm the cluster around it if the rule holds.
  pending_.push_back(std::move(incoming));
  const PendingReport& added = pending_.back();
  std::vector<std::size_t> cluster;
  std::set<RobotId> reporters;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (surface_->Distance(pending_[i].uv_S, added.uv_S) <= params_.merge_radius_m) {
      cluster.push_back(i);
      reporters.insert(pending_[i].robot_id);
    }
  }
  bool confirm = reporters.size() >= params_.min_distinct_robots;
  if (added.confirmed) {
    std::set<RobotId> niche(added.niche_members.begin(), added.niche_members.end());
    niche.insert(added.robot_id);
    confirm = confirm || niche.size() >= params_.min_distinct_robots;
  }
  if (!confirm) {
    if (pending_.size() > params_.max_pending_reports) pending_.erase(pending_.begin());
    return result;
  }

  ConfirmedSource source;
  source.id = SourceId(next_id_++);
  std::set<RobotId> robots;
  sources_.push_back(source);
  // The new report first: the mean is taken as displacements from it.
  fused_.push_back({FusedReport{added.robot_id, added.seq, added.uv_S}});
  const std::size_t index = sources_.size() - 1;
  for (const std::size_t i : cluster) {
    const PendingReport& member = pending_[i];
    if (&member != &added) fused_[index].push_back(FusedReport{member.robot_id, member.seq, member.uv_S});
    AddWitnesses(member, robots);
    sources_[index].peak_mps2 = std::max(sources_[index].peak_mps2, member.peak_mps2);
    sources_[index].time_found_s = std::max(sources_[index].time_found_s, member.mission_time_s);
  }
  sources_[index].confirmed_by.assign(robots.begin(), robots.end());
  Recompute(index);
  for (auto it = cluster.rbegin(); it != cluster.rend(); ++it) {
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(*it));
  }
  result.outcome = FusionOutcome::kConfirmedNew;
  result.source = sources_[index].id;
  return result;
}

const ConfirmedSource* SourceRegistry::Find(SourceId id) const {
  for (const ConfirmedSource& source : sources_) {
    if (source.id == id) return &source;
  }
  return nullptr;
}

TruthEvaluation SourceRegistry::Evaluate(const std::vector<Uv>& truth_uv_S) const {
  for (std::size_t i = 0; i < truth_uv_S.size(); ++i) {
    if (!truth_uv_S[i].allFinite()) {
      throw Error(ErrorCode::kInvalidArgument,
                  "SourceRegistry::Evaluate: truth[" + std::to_string(i) + "] = " +
                      FormatVector(truth_uv_S[i]) + " is not finite");
    }
  }
  TruthEvaluation evaluation;
  if (!truth_uv_S.empty()) {
    for (const ConfirmedSource& source : sources_) {
      TruthEvaluation::PerSource entry{source.id, 0, std::numeric_limits<double>::infinity()};
      for (std::size_t t = 0; t < truth_uv_S.size(); ++t) {
        const double d = surface_->Distance(source.uv_S, surface_->Normalize(truth_uv_S[t]));
        if (d < entry.error_m) {
          entry.error_m = d;
          entry.nearest_truth = t;
        }
      }
      evaluation.per_source.push_back(entry);
    }
  }
  for (const Uv& truth : truth_uv_S) {
    TruthEvaluation::PerTruth entry;
    entry.uv_S = truth;
    double best = std::numeric_limits<double>::infinity();
    for (const ConfirmedSource& source : sources_) {
      const double d = surface_->Distance(source.uv_S, surface_->Normalize(truth));
      if (d < best) {
        best = d;
        entry.nearest = source.id;
        entry.distance_m = d;
        entry.time_found_s = source.time_found_s;
      }
    }
    evaluation.per_truth.push_back(entry);
  }
  return evaluation;
}

SourceRegistry::State SourceRegistry::state() const {
  State out;
  out.next_id = next_id_;
  out.pending = pending_;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    out.sources.push_back(SourceState{sources_[i], fused_[i]});
  }
  return out;
}

void SourceRegistry::Restore(const State& state) {
  const auto fail = [](const std::string& what) {
    throw Error(ErrorCode::kInvalidArgument, "SourceRegistry::Restore: " + what);
  };
  std::vector<ConfirmedSource> sources;
  std::vector<std::vector<FusedReport>> fused;
  std::uint32_t expected_id = 0;
  for (const SourceState& entry : state.sources) {
    const ConfirmedSource& s = entry.source;
    const std::string name = "source " + std::to_string(s.id.value());
    if (s.id.value() < expected_id || s.id.value() >= state.next_id) {
      fail(name + ": id is not valid; expected increasing ids below next_id = " +
           std::to_string(state.next_id));
    }
    expected_id = s.id.value() + 1;
    if (entry.reports.empty() || s.report_count != entry.reports.size()) {
      fail(name + ": report_count = " + std::to_string(s.report_count) + " with " +
           std::to_string(entry.reports.size()) + " reports; expected the number of reports, >= 1");
    }
    const bool finite = std::all_of(entry.reports.begin(), entry.reports.end(),
                                    [](const FusedReport& r) { return r.uv_S.allFinite(); });
    if (!finite || !std::isfinite(s.peak_mps2) || !std::isfinite(s.time_found_s)) {
      fail(name + ": a report position, the peak or the time found is not finite");
    }
    sources.push_back(s);
    fused.push_back(entry.reports);
  }
  for (const PendingReport& report : state.pending) {
    if (!report.uv_S.allFinite() || !std::isfinite(report.mission_time_s) ||
        !std::isfinite(report.peak_mps2)) {
      fail("pending report of robot " + std::to_string(report.robot_id.value()) +
           ": a value is not finite");
    }
  }
  sources_ = std::move(sources);
  fused_ = std::move(fused);
  pending_ = state.pending;
  next_id_ = state.next_id;
  for (std::size_t i = 0; i < sources_.size(); ++i) Recompute(i);
}

}  // namespace swarmtwin
