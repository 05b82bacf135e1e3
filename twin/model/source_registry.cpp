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

void SourceRegistry::AddToFusion(std::size_t index, const Uv& uv_S) {
  Fusion& fusion = fusions_[index];
  const Eigen::Vector2d d = surface_->Displacement(fusion.anchor_uv_S, uv_S);
  fusion.sum_displacement += d;
  fusion.sum_squared_displacement += d.squaredNorm();
  ++sources_[index].report_count;
}

void SourceRegistry::Recompute(std::size_t index) {
  const Fusion& fusion = fusions_[index];
  ConfirmedSource& source = sources_[index];
  SWARMTWIN_DEMAND(source.report_count > 0);
  const double n = static_cast<double>(source.report_count);
  const Eigen::Vector2d mean_d = fusion.sum_displacement / n;
  source.uv_S = surface_->Normalize(fusion.anchor_uv_S + mean_d);
  source.p_W = surface_->PointAt(source.uv_S);
  const double spread2 = std::max(0.0, fusion.sum_squared_displacement / n - mean_d.squaredNorm());
  const double step = params_.single_report_uncertainty_m;
  source.uncertainty_m = std::sqrt(spread2 + step * step) / std::sqrt(n);
}

FusionResult SourceRegistry::Add(const SourceReportRecord& report) {
  PendingReport incoming{report.robot_id,        report.confirmed, report.mission_time_s,
                         surface_->Normalize(report.uv_S), report.peak_mps2,
                         report.niche_members};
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
    AddToFusion(*nearest, incoming.uv_S);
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
  Fusion fusion{added.uv_S, Eigen::Vector2d::Zero(), 0.0};
  sources_.push_back(source);
  fusions_.push_back(fusion);
  const std::size_t index = sources_.size() - 1;
  for (const std::size_t i : cluster) {
    const PendingReport& member = pending_[i];
    AddToFusion(index, member.uv_S);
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
    out.sources.push_back(SourceState{sources_[i], fusions_[i].anchor_uv_S,
                                      fusions_[i].sum_displacement,
                                      fusions_[i].sum_squared_displacement});
  }
  return out;
}

void SourceRegistry::Restore(const State& state) {
  const auto fail = [](const std::string& what) {
    throw Error(ErrorCode::kInvalidArgument, "SourceRegistry::Restore: " + what);
  };
  std::vector<ConfirmedSource> sources;
  std::vector<Fusion> fusions;
  std::uint32_t expected_id = 0;
  for (const SourceState& entry : state.sources) {
    const ConfirmedSource& s = entry.source;
    const std::string name = "source " + std::to_string(s.id.value());
    if (s.id.value() < expected_id || s.id.value() >= state.next_id) {
      fail(name + ": id is not valid; expected increasing ids below next_id = " +
           std::to_string(state.next_id));
    }
    expected_id = s.id.value() + 1;
    if (s.report_count == 0) fail(name + ": report_count = 0; expected >= 1");
    if (!entry.anchor_uv_S.allFinite() || !entry.sum_displacement.allFinite() ||
        !std::isfinite(entry.sum_squared_displacement) || !std::isfinite(s.peak_mps2) ||
        !std::isfinite(s.time_found_s)) {
      fail(name + ": a fusion statistic is not finite");
    }
    sources.push_back(s);
    fusions.push_back(Fusion{entry.anchor_uv_S, entry.sum_displacement,
                             entry.sum_squared_displacement});
  }
  for (const PendingReport& report : state.pending) {
    if (!report.uv_S.allFinite() || !std::isfinite(report.mission_time_s) ||
        !std::isfinite(report.peak_mps2)) {
      fail("pending report of robot " + std::to_string(report.robot_id.value()) +
           ": a value is not finite");
    }
  }
  sources_ = std::move(sources);
  fusions_ = std::move(fusions);
  pending_ = state.pending;
  next_id_ = state.next_id;
  for (std::size_t i = 0; i < sources_.size(); ++i) Recompute(i);
}

}  // namespace swarmtwin
