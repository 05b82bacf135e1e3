#pragma once
/// Names and JSON forms of the wire types, for the CLI's tables and its --json output. The JSON
/// field names follow the IDL's, with enums as their short names ("RUNNING", "PSO").

#include "services/dds/topic_traits.hpp"
#include "services/wire/shard_status.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace swarmtwin::cli {

/// "PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED" (or "phase N" for a foreign value).
std::string PhaseName(msg::MissionPhase phase);
/// "RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE" (or "state N").
std::string StateName(msg::ControlState state);
/// The short name of control state index i in [0, 7).
std::string StateNameAt(std::size_t i);

/// A whole mission's status (merged over its shard_count shards, services/wire/shard_status.hpp):
/// shard_index is not shown.
nlohmann::json ToJson(const msg::MissionStatus& status);
/// As the status, plus "shards_missing": the shards of 0..shard_count-1 not heard from (their
/// cells are missing from the totals), and "shards_silent": the shards heard, but not lately
/// (their cells are counted as they last reported them).
nlohmann::json ToJson(const wire::MergedStatus& merged);
nlohmann::json ToJson(const msg::RobotState& robot, bool lost);
nlohmann::json ToJson(const msg::ConfirmedSource& source);
nlohmann::json ToJson(const msg::RegionCoverage& region);
/// Events and alarms. Wall times as ISO 8601 UTC ("2026-12-25T04:31:02.125Z") and as ns since the
/// Unix epoch in a decimal string (a JavaScript number cannot hold them).
nlohmann::json ToJson(const msg::MissionEvent& event);
nlohmann::json ToJson(const msg::Alarm& alarm);
/// A command's verification: "stages" lists the stages passed, each {"stage", "wall_time", "mission_time_s"}.
nlohmann::json ToJson(const msg::CommandProgress& progress);
std::string CommandKindName(msg::CommandKind kind);      ///< "start", "pause", "resume", "abort"
std::string OutcomeName(msg::CommandOutcome outcome);    ///< "pending", "complete", "failed", "timed_out"
std::string StageName(msg::CommandStage stage);          ///< "received", ..., "complete"
/// "info", "watch", "warning", "critical".
std::string SeverityName(msg::Severity severity);
/// ISO 8601 UTC with milliseconds of a wall time in ns since the Unix epoch.
std::string IsoTime(std::int64_t wall_ns);

/// Seconds (mission times, which come off the wire) are printed in fixed point below this, else
/// in scientific notation: a twin of any vendor may report 1e300, which "%.1f" prints in 302 digits.
inline constexpr double kFixedSecondsBelow = 1e9;
/// "12.5" (with `decimals` decimals) below kFixedSecondsBelow, else "1.000e+12"; "inf", "nan".
std::string FormatSeconds(double seconds, int decimals = 1);
/// "1:02:03" for 3723 s; "-" for a negative or non-finite time; "1.000e+12 s" from 1e9 s up.
std::string FormatDuration(double seconds);

}  // namespace swarmtwin::cli
