#pragma once
/// The twin model: the whole DDS-free brain of the twin service. It owns the coverage map, the
/// ingest gate, the source and robot registries, the coverage tiles and the mission progress.
/// The DDS adapter converts wire samples into records (records.hpp), calls Ingest*, and publishes
/// or answers from the queries; it publishes status when version() changes, confirmed sources
/// when sources_version() changes, and TilesChangedSince(last published version).
///
/// Mission phase: PENDING -> RUNNING (the first accepted record, or a start command) ->
/// PAUSED <-> RUNNING (pause / resume) -> COMPLETE when the covered fraction reaches
/// completion_coverage (from RUNNING or PAUSED; time_complete_s = the latest sample mission time at
/// that moment), or ABORTED (abort, from any phase but COMPLETE). COMPLETE and ABORTED are final.
/// Records are accepted in every phase: the map records what was sensed, and a restarted twin
/// must catch up even on a finished mission.
/// Wall-clock time (`now`) drives only robot leases: call Tick(now) periodically (say at 1 Hz) so
/// that silent robots become LOST. Thread-compatible, not thread-safe: the
/// adapter serializes calls. Holds a reference to the surface, which must outlive it.

#include "services/common/id.hpp"
#include "services/coverage/coverage_map.hpp"
#include "twin/model/coverage_tiles.hpp"
#include "twin/model/ingest.hpp"
#include "services/messages/records.hpp"
#include "twin/model/robot_registry.hpp"
#include "twin/model/source_registry.hpp"
#include "services/geometry/surface.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmtwin {

enum class MissionPhase : int {
  kPending = 0,
  kRunning = 1,
  kPaused = 2,
  kComplete = 3,
  kAborted = 4,
};
inline constexpr std::size_t kMissionPhaseCount = 5;
std::string_view ToString(MissionPhase phase);  ///< "PENDING", "RUNNING", ...

struct TwinModelParams {
  MissionId mission_id;
  CoverageMapParams coverage;
  /// Covered fraction at which the mission is COMPLETE (the paper stops at 80 %).
  double completion_coverage{0.8};
  IngestParams ingest;
  SourceFusionParams fusion;
  RobotRegistryParams robots;
  TileParams tiles;
  /// True source positions, if known (simulation): enables Evaluate().
  std::vector<Uv> ground_truth_uv_S;
};

/// A snapshot of the mission's progress.
struct MissionStatus {
  MissionId mission_id;
  ShardId shard;                   ///< the coverage fields are of this shard's cells
  MissionPhase phase{MissionPhase::kPending};
  double coverage_fraction{0.0};   ///< covered area / inspectable area
  double mean_certainty{0.0};      ///< area-weighted
  std::size_t covered_cells{0};
  std::size_t total_cells{0};
  double covered_area_m2{0.0};
  double total_area_m2{0.0};       ///< the inspectable surface
  double completion_coverage{0.0};  ///< the threshold
  double covered_threshold{0.0};    ///< certainty at which a cell counts as covered
  std::size_t sources_confirmed{0};
  std::size_t pending_reports{0};
  std::size_t robots_total{0};
  std::size_t robots_alive{0};
  std::size_t robots_lost{0};
  std::array<std::size_t, kControlStateCount> robots_by_state{};  ///< alive robots only
  SecondsPerState seconds_by_state{};  ///< Σ over robots of cumulative seconds per state
  double elapsed_s{0.0};               ///< latest mission time heard (any accepted record)
  std::optional<double> time_complete_s;
  IngestCounters ingest;
  std::uint64_t version{0};
};

/// Whether an operator command changed the phase, and why not if it did not.
struct CommandResult {
  bool applied{false};
  MissionPhase phase{MissionPhase::kPending};  ///< after the command
  std::string message;  ///< "RUNNING -> PAUSED", or why the command does not apply
};

/// A report's ingest outcome and, if accepted, what fusion did with it.
struct ReportIngestResult {
  IngestResult ingest;
  std::optional<FusionResult> fusion;
};

/// Everything a checkpoint holds (plain data; see checkpoint.hpp for the file format).
struct TwinModelSnapshot {
  // Identity of the model the snapshot fits.
  MissionId mission_id;
  std::string surface_kind;
  double u_length_m{0.0};
  double v_length_m{0.0};
  double resolution_m{0.0};
  std::uint64_t cell_count{0};
  // State.
  std::vector<std::pair<std::uint32_t, double>> certainties;  ///< cells with certainty > 0
  MissionPhase phase{MissionPhase::kPending};
  double elapsed_s{0.0};
  double latest_sample_time_s{0.0};
  std::optional<double> time_complete_s;
  std::uint64_t version{0};
  std::uint64_t sources_version{0};
  IngestGate::State ingest;
  std::vector<RobotRegistry::RobotState> robots;
  SourceRegistry::State sources;
};

class TwinModel {
 public:
  /// @throws swarmtwin::Error (kInvalidArgument) for invalid params (naming the field), or a
  /// ground-truth point outside the patch.
  TwinModel(const Surface& surface, TwinModelParams params);

  /// Validates a sample; if accepted, stamps the coverage map and may complete the mission.
  IngestResult IngestSample(const SampleRecord& sample, SteadyTime now);
  /// Validates a state; if accepted, updates the robot registry.
  IngestResult IngestState(const RobotStateRecord& state, SteadyTime now);
  /// Validates a report; if accepted, fuses it in the source registry.
  ReportIngestResult IngestReport(const SourceReportRecord& report, SteadyTime now);
  /// Applies an operator command (see the phase rules above). Never throws.
  CommandResult Apply(const MissionCommandRecord& command);
  /// Expires robot leases. Returns true if anything changed (then version() changed too).
  bool Tick(SteadyTime now);

  MissionStatus status() const;
  MissionPhase phase() const { return phase_; }
  std::vector<RobotView> robots() const { return robots_.robots(); }
  const std::vector<ConfirmedSource>& sources() const { return sources_.sources(); }
  /// Localization quality against params.ground_truth_uv_S (empty lists if none given).
  TruthEvaluation Evaluate() const;

  /// Certainty at a world point / surface point, if it falls in a cell.
  /// @throws swarmtwin::Error (kInvalidArgument) if the point is not finite.
  std::optional<double> CertaintyAt(const Eigen::Vector3d& p_W) const;
  std::optional<double> CertaintyAtUv(const Uv& uv_S) const;
  /// @throws swarmtwin::Error (kInvalidArgument) for a non-finite or empty rectangle.
  RegionCoverage CoverageOf(const RectUv& region) const;
  /// The k least covered windows (see CoverageMap::LeastCovered).
  /// @throws swarmtwin::Error (kInvalidArgument) for a window or stride <= 0, or k == 0.
  std::vector<RegionCoverage> LeastCovered(double window_m, double stride_m, std::size_t k) const;
  /// The coverage map as an OctoMap .ot file (bytes), readable by octomap-tools.
  void WriteOt(std::ostream& out) const;
  std::string ExportOt() const;

  const TileLayout& tile_layout() const { return tiler_.layout(); }
  /// Tiles whose bytes changed after version `version` (0: every tile).
  std::vector<CoverageTile> TilesChangedSince(std::uint64_t version) const {
    return tiler_.ChangedSince(version);
  }

  /// Grows by at least 1 on every change of anything a query can see (counters included).
  std::uint64_t version() const { return version_; }
  /// Grows on every change of the confirmed sources.
  std::uint64_t sources_version() const { return sources_version_; }

  const CoverageMap& map() const { return map_; }
  const IngestCounters& counters() const { return gate_.counters(); }
  const TwinModelParams& params() const { return params_; }
  const Surface& surface() const { return surface_; }

  TwinModelSnapshot Snapshot() const;
  /// Replaces the whole state with the snapshot's; robots are LOST until heard again. All or
  /// nothing. @throws swarmtwin::Error (kInvalidArgument) if the snapshot is for another
  /// mission, surface or cell set, or is inconsistent; the model is unchanged then.
  void Restore(const TwinModelSnapshot& snapshot);

 private:
  void Bump() { ++version_; }
  void Accepted(double mission_time_s);
  void CheckCompletion();

  const Surface& surface_;
  TwinModelParams params_;
  CoverageMap map_;
  IngestGate gate_;
  SourceRegistry sources_;
  RobotRegistry robots_;
  std::uint64_t version_{1};
  std::uint64_t sources_version_{0};
  CoverageTiler tiler_;
  double tile_refresh_radius_m_{0.0};
  MissionPhase phase_{MissionPhase::kPending};
  double elapsed_s_{0.0};
  double latest_sample_time_s_{0.0};
  std::optional<double> time_complete_s_;
};

}  // namespace swarmtwin
