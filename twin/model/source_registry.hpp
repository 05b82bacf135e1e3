#pragma once
/// The source registry: fuses the robots' source reports into confirmed failure sources.
///
/// Fusion rule (distances are along the surface, r = SourceFusionParams::merge_radius_m):
/// 1. Merge: a report within r of a confirmed source (the nearest, if several) is fused into it.
/// 2. Otherwise the report joins the pending reports, and the cluster = the pending reports
///    within r of it (itself included) is confirmed as a new source when
///    a. the report is `confirmed` and its niche (niche_members plus the reporter) holds
///       >= min_distinct_robots distinct robots (the niche already agreed), or
///    b. the cluster's reports come from >= min_distinct_robots distinct reporters
///       (independent robots saw the same place).
///    The cluster's reports leave the pending set.
/// A fused source: uv_S = mean of its reports' positions (taken as displacements from its first
/// report, so the mean is right across a wrapping cylinder's seam); uncertainty_m =
/// sqrt(spread² + step²) / sqrt(n), where spread is the RMS distance of the reports from the mean
/// and step = single_report_uncertainty_m (a single report is as good as the robot's step, and n
/// equal reports still carry the step's quantization); peak_mps2 = the largest report peak;
/// confirmed_by = the reporters plus the niche members of confirmed reports; time_found_s = the
/// latest mission time among the reports that confirmed it. Sources never merge with each other,
/// so a SourceId, given in order of confirmation, is stable.
/// Refinement: a report with refines_seq moves the position of that earlier report of the same
/// robot (robot, refines_seq) in the source it was fused into, or among the pending reports, and
/// the source's position and uncertainty are recomputed; it adds no report and no witness. A
/// source so moved stays itself, even onto another's radius. One refining a report that the
/// registry does not hold (never accepted, or dropped from the pending bound) is taken as a report
/// of its own.
/// Order: for well separated sources (> 2r apart) the outcome does not depend on the order of
/// the reports; reports between two sources go to whichever formed first.
/// Thread-compatible, not thread-safe. Holds a reference to the surface, which must outlive it.

#include "services/common/id.hpp"
#include "services/messages/records.hpp"
#include "services/geometry/surface.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace swarmtwin {

struct SourceFusionParams {
  /// Reports closer than this belong to one source. 0.3 m: a robot's PSO steps (5 cm) around a
  /// source settle within a few steps, and the paper's sources are metres apart.
  double merge_radius_m{0.3};
  /// Distinct robots needed to confirm (the paper's two-robot niche).
  std::size_t min_distinct_robots{2};
  /// Position uncertainty of a single report: one gait step (5 cm), the resolution of a robot's
  /// search.
  double single_report_uncertainty_m{0.05};
  /// Bound on pending (unconfirmed) reports; the oldest is dropped beyond it. 4096 ≫ what a
  /// swarm of tens of robots reports between confirmations.
  std::size_t max_pending_reports{4096};
};

/// A confirmed failure source.
struct ConfirmedSource {
  SourceId id;
  Uv uv_S{Uv::Zero()};
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< surface point at uv_S
  double uncertainty_m{0.0};
  double peak_mps2{0.0};
  std::vector<RobotId> confirmed_by;  ///< sorted, distinct
  double time_found_s{0.0};           ///< mission time of confirmation
  std::size_t report_count{0};        ///< reports fused into it
};

/// A report kept until it is confirmed or fused.
struct PendingReport {
  RobotId robot_id;
  std::uint64_t seq{0};  ///< the reporter's
  bool confirmed{false};
  double mission_time_s{0.0};
  Uv uv_S{Uv::Zero()};
  double peak_mps2{0.0};
  std::vector<RobotId> niche_members;
};

enum class FusionOutcome {
  kPending,       ///< kept as a candidate
  kConfirmedNew,  ///< confirmed a new source
  kMerged,        ///< fused into an existing source
  kRefined,       ///< moved a report of an existing source
};

struct FusionResult {
  FusionOutcome outcome{FusionOutcome::kPending};
  std::optional<SourceId> source;  ///< the new or merged source
};

/// The localization quality against ground truth (the true sources' positions).
struct TruthEvaluation {
  struct PerSource {
    SourceId id;
    std::size_t nearest_truth{0};  ///< index into the truth list
    double error_m{0.0};           ///< distance along the surface to the nearest true source
  };
  struct PerTruth {
    Uv uv_S{Uv::Zero()};
    std::optional<SourceId> nearest;  ///< nearest confirmed source, if any source is confirmed
    double distance_m{0.0};           ///< to it (0 if none)
    double time_found_s{0.0};         ///< its time_found_s (0 if none)
  };
  std::vector<PerSource> per_source;  ///< in the order of sources()
  std::vector<PerTruth> per_truth;    ///< in the order of the truth list
};

class SourceRegistry {
 public:
  /// A report fused into a source: its reporter, seq and (latest refined) position.
  struct FusedReport {
    RobotId robot_id;
    std::uint64_t seq{0};
    Uv uv_S{Uv::Zero()};
  };
  /// A confirmed source with the reports fused into it (for checkpoints).
  struct SourceState {
    ConfirmedSource source;
    std::vector<FusedReport> reports;  ///< in the order fused; report_count of them
  };
  struct State {
    std::vector<SourceState> sources;  ///< in id order
    std::vector<PendingReport> pending;
    std::uint32_t next_id{0};
  };

  /// @throws swarmtwin::Error (kInvalidArgument) for a non-positive radius or uncertainty, or
  /// min_distinct_robots < 1, or max_pending_reports < 1.
  SourceRegistry(const Surface& surface, SourceFusionParams params = {});

  /// Fuses a validated report (see IngestGate); uv_S must be inspectable.
  FusionResult Add(const SourceReportRecord& report);

  const std::vector<ConfirmedSource>& sources() const { return sources_; }
  const std::vector<PendingReport>& pending() const { return pending_; }
  /// The source with this id, or nullptr.
  const ConfirmedSource* Find(SourceId id) const;

  /// Compares the confirmed sources with the true source positions.
  /// @throws swarmtwin::Error (kInvalidArgument) if a true position is not finite.
  TruthEvaluation Evaluate(const std::vector<Uv>& truth_uv_S) const;

  const SourceFusionParams& params() const { return params_; }
  State state() const;
  /// @throws swarmtwin::Error (kInvalidArgument) if the state is inconsistent (ids not
  /// increasing from 0, no reports or report_count not their number, values not finite);
  /// nothing changes then.
  void Restore(const State& state);

 private:
  /// Moves report (robot, seq) to uv_S where it is held; false if it is not.
  std::optional<FusionResult> Refine(RobotId robot, std::uint64_t seq, const Uv& uv_S);
  void Recompute(std::size_t index);

  const Surface* surface_;  // not owned; a pointer so that the object is assignable
  SourceFusionParams params_;
  std::vector<ConfirmedSource> sources_;
  std::vector<std::vector<FusedReport>> fused_;  // parallel to sources_
  std::vector<PendingReport> pending_;
  std::uint32_t next_id_{0};
};

}  // namespace swarmtwin
