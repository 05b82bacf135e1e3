#pragma once
/// A recorded mission fed into the twin model without DDS: the offline replay (tests,
/// investigations) and time travel, "the model at mission time T".
///
/// The model at T is the model after every robot-side record (state, sample batch, source
/// report) and mission command whose place on the recording's mission clock is at or before T
/// (services/history/recorded.hpp), ingested in file order as the live twin ingested them, each
/// under its writer's incarnation (the live twin's, from the recorded writer GUID). A record's
/// `now` is its receive time, so leases expire as they did live.
///
/// Seek points: a checkpoint of the model (twin/model/checkpoint.hpp) every seek_interval_s of
/// mission time with the file position after it, built in one pass and kept beside the recording
/// in <recording>.seek (itself an MCAP file: one message per seek point, CRC-checked). At(T)
/// restores the last seek point at or before T and ingests from there: any T costs at most one
/// interval of records. A seek file that does not fit the recording (another size, another
/// mission or surface) is rebuilt; one that cannot be written is only a lost speed-up.
/// Thread-compatible: At() is const and may run concurrently.

#include "services/history/recording_file.hpp"
#include "twin/model/twin_model.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace swarmtwin::twin {

struct HistoryOptions {
  double seek_interval_s{30.0};  ///< mission seconds between seek points (> 0)
  bool use_seek_file{true};      ///< read and write <recording>.seek
};

/// What feeding a stretch of the recording did.
struct FeedCounts {
  std::uint64_t messages{0};   ///< messages read
  std::uint64_t records{0};    ///< robot-side records and commands handed to the model
  std::uint64_t samples{0};    ///< samples among them
  std::uint64_t rejected{0};   ///< refused by the model (counted by reason in its counters)
  std::uint64_t undecodable{0};  ///< messages whose bytes do not decode as their topic's type
};

class MissionHistory {
 public:
  /// Builds or loads the seek points.
  /// @throws swarmtwin::Error (kInvalidArgument) for invalid params or options, or a damaged
  /// chunk of the recording (naming the file and offset).
  MissionHistory(const history::RecordingFile& file, const Surface& surface, TwinModelParams params,
                 HistoryOptions options = {});

  /// A fresh model fed with the whole recording; counts in `counts` if given.
  std::unique_ptr<TwinModel> Replay(FeedCounts* counts = nullptr) const;
  /// The model at mission time t_s (see the file comment); t_s beyond the end is the end.
  /// @throws swarmtwin::Error (kInvalidArgument) for a negative or non-finite t_s.
  std::unique_ptr<TwinModel> At(double t_s, FeedCounts* counts = nullptr) const;

  /// The mission clock at the recording's last message (s).
  double end_s() const { return end_s_; }
  std::size_t seek_points() const { return seeks_.size(); }
  /// "built" (this process made the seek points), "loaded" (from the .seek file), with why a
  /// seek file was not used or not written if so.
  const std::string& seek_source() const { return seek_source_; }

 private:
  struct SeekPoint {
    double mission_time_s{0};  // every record at or before it is in the snapshot
    mcap::Position position;   // of the first message after it
    std::vector<std::uint8_t> checkpoint;
  };
  void Build();
  bool LoadSeekFile(const std::filesystem::path& path);
  void WriteSeekFile(const std::filesystem::path& path) const;
  std::unique_ptr<TwinModel> Fresh() const;
  /// Feeds records from `from` (clock clock_s) while the clock stays at or before t_s.
  void Feed(TwinModel& model, mcap::Position from, double clock_s, double t_s, FeedCounts& counts) const;

  const history::RecordingFile& file_;
  const Surface& surface_;
  TwinModelParams params_;
  HistoryOptions options_;
  std::vector<SeekPoint> seeks_;
  double end_s_{0};
  std::string seek_source_;
};

}  // namespace swarmtwin::twin
