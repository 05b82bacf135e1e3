#pragma once
/// `swarmtwin replay FILE`: writes a recording's robot-side topics back onto DDS, byte for byte,
/// so that a fresh twin (swarmtwin-twin with the recording's --mission-id) rebuilds the mission.
///
/// The bytes carry the recorded robot ids and sequence numbers; the replay's own participant
/// writes them in the default partition (a twin without DDS Security admits them; a secure twin
/// admits only robots' own identities, so replay into one is refused, idl/README.md). One
/// participant writes every robot's records: a recording with a restarted robot (two writer
/// incarnations of one robot id) replays the later process's records as duplicates of the
/// earlier ones — the offline path (twin/history) keeps each incarnation apart.

#include "clients/cli/commands.hpp"

#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::cli {

struct ReplayOptions {
  std::string file;
  double rate{1.0};       ///< x real time, by the recorded receive times
  bool max_rate{false};   ///< as fast as the readers acknowledge
  std::optional<double> from_s;  ///< mission time: the recording's mission clock
  std::optional<double> to_s;
  /// Topic names, e.g. swarmtwin/robot/state; empty: what a twin reads (robot states, sample
  /// batches, source reports, mission commands). Every topic replayed waits for a reader.
  std::vector<std::string> topics;
};

/// `swarmtwin recording FILE`: what a recording holds (closed or cut, chunks, messages per topic,
/// the mission clock's end, its metadata) after reading every chunk; exit 1 if a chunk is damaged.
int RunRecordingInfo(const GlobalOptions& options, const std::string& file);

/// Prints what was replayed (per topic; JSON with --json). The global --timeout bounds the wait
/// for a reader to match and for the last acknowledgments.
/// @throws swarmtwin::Error (kNotFound, kInvalidArgument) for the file or options,
/// (kTimeout) if no reader of the replayed topics matched within --timeout.
int RunReplay(const GlobalOptions& options, const ReplayOptions& replay);

}  // namespace swarmtwin::cli
