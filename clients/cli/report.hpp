#pragma once
/// The mission report: what the twin knows at the end of a mission, set against the scenario's
/// ground truth and the simulator's own result. BuildReport makes report.json's document;
/// PrintReport prints that same document as tables, so stdout and the file always agree.

#include "services/dds/topic_traits.hpp"
#include "services/sim/scenario.hpp"
#include "services/sim/sim_result.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::cli {

/// One true source and the confirmed source that localizes it, if any.
struct SourceMatch {
  Uv truth_uv_S{Uv::Zero()};
  std::optional<std::size_t> found;  ///< index into the confirmed sources
  double error_m{0.0};               ///< surface distance truth -> found, if found
  std::size_t candidates{0};         ///< confirmed sources assigned to this truth
};

struct SourceMatching {
  std::vector<SourceMatch> per_truth;  ///< in ground-truth order
  std::vector<std::size_t> unmatched;  ///< confirmed sources near no true source
};

/// Assigns every confirmed source to its nearest true source (surface distance, so the short
/// way round a closed cylinder); one farther than radius_m from every true source is unmatched.
/// A true source is found by the nearest confirmed source assigned to it.
/// @throws swarmtwin::Error (kInvalidArgument) for a radius that is not positive and finite.
SourceMatching MatchSources(const Surface& surface, const std::vector<Uv>& truth_uv_S,
                            const std::vector<Uv>& found_uv_S, double radius_m);

/// What the report reads from the twin.
struct TwinSnapshot {
  msg::MissionStatus status;
  std::vector<msg::RobotState> robots;
  std::vector<bool> robots_lost;  ///< parallel to robots
  std::vector<msg::ConfirmedSource> sources;
};

struct ReportInputs {
  const Scenario* scenario{nullptr};
  std::string scenario_file;
  const Surface* surface{nullptr};
  const SimResult* sim{nullptr};
  std::string sim_result_file;
  TwinSnapshot twin;
  /// Covered fraction of the exported coverage.ot as loaded back into a map of the scenario.
  double ot_covered_fraction{0.0};
  std::string generated_utc;  ///< ISO 8601
};

/// The report.json document (see clients/cli/README.md for its keys).
/// @throws swarmtwin::Error (kInvalidArgument) if a pointer in inputs is null.
nlohmann::json BuildReport(const ReportInputs& inputs);

/// The report as tables: mission summary, sources, control states, files.
void PrintReport(const nlohmann::json& report, std::ostream& out);

}  // namespace swarmtwin::cli
