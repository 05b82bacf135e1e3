#pragma once
/// A mission recording: received samples, as the bytes that came off the wire, into MCAP files
/// (services/mcap), with rotation and loss accounting. No DDS here: the recorder's DDS side
/// (recorder.cpp) hands in Received values.
///
/// File layout (clients/recorder/README.md): one Schema per type, encoding "omgidl", data the whole
/// IDL text (every type with the types it uses), name the type's IDL name; one Channel per (topic,
/// writer), message encoding "cdr", metadata writer_guid and topic; a message's sequence is the
/// low 32 bits of the DDS sequence number, its log time the receive time, its publish time the
/// source timestamp (both wall-clock ns). A Metadata record "swarmtwin" (version, idl_sha256,
/// scenario, mission_id, started_at_ns, part) opens every file, a "recording" one (messages,
/// lost, reason) closes it.
///
/// Rotation: past max_bytes or max_duration the file is closed and the next one opened,
/// <stem>-001.mcap, -002, ...; each file stands alone (its own schemas and channels).
/// Loss: a message that cannot be written (disk full) is counted, never retried, and the
/// recording goes on: the next chunk is tried again, so recording resumes once space returns.
/// Thread-compatible: one thread calls Record (the recorder's writer thread).

#include "services/mcap/writer.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace swarmtwin::recorder {

struct RecordingOptions {
  std::filesystem::path path;          ///< the first file, e.g. missions/x/mission.mcap
  std::uint64_t max_bytes{0};          ///< rotate past this file size (bytes); 0 = never
  std::chrono::seconds max_duration{0};  ///< rotate after this long (receive time); 0 = never
  std::size_t chunk_bytes{1u << 20};   ///< MCAP chunk size, uncompressed (bytes)
  int zstd_level{3};
  std::string idl_text;                ///< the Schema data of every type
  mcap::KeyValues header;              ///< extra "swarmtwin" metadata: version, idl_sha256, scenario, mission_id
};

/// One received sample.
struct Received {
  std::string_view topic;              ///< e.g. "swarmtwin/robot/state"
  std::string_view type_name;          ///< e.g. "swarmtwin::msg::RobotState"
  std::string_view writer_guid;        ///< e.g. "01.0f.3c...|0.0.1.3"
  std::uint64_t sequence{0};           ///< DDS sequence number of the writer
  std::uint64_t receive_time_ns{0};    ///< wall clock
  std::uint64_t source_time_ns{0};     ///< the writer's source timestamp
  std::span<const std::uint8_t> cdr;   ///< encapsulation header + CDR body
};

struct RecordingCounts {
  std::uint64_t messages{0};  ///< written in complete chunks of closed or open files
  std::uint64_t lost{0};      ///< could not be written (disk full, file not creatable)
  std::uint64_t files{0};
  std::uint64_t bytes{0};     ///< in every file so far
};

class Recording {
 public:
  /// Opens the first file.
  /// @throws swarmtwin::Error (kNotFound) if it cannot be created, (kInvalidArgument) for bad options.
  explicit Recording(RecordingOptions options);
  /// Closes the open file; errors are printed.
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  /// Writes one message (into the open chunk). Never throws for a write failure: the message, or
  /// the chunk that held it, is counted as lost and the error kept in last_error().
  void Record(const Received& sample);
  /// Closes the open chunk so that a SIGKILL loses nothing received so far.
  void Flush();
  /// Writes the closing metadata and summary and fsyncs. Idempotent.
  void Close(const std::string& reason);

  RecordingCounts counts() const;
  /// Every file written, in order.
  const std::vector<std::filesystem::path>& files() const { return files_; }
  /// The latest write error ("" if none since the last successful chunk).
  const std::string& last_error() const { return last_error_; }

 private:
  void Open(std::uint64_t now_ns);
  void CloseFile(const std::string& reason);
  std::uint16_t ChannelFor(const Received& sample);
  void Failed(const std::string& what);

  RecordingOptions options_;
  std::unique_ptr<mcap::Writer> writer_;
  std::vector<std::filesystem::path> files_;
  std::uint64_t file_started_ns_{0};
  std::uint64_t closed_messages_{0};  // of closed files
  std::uint64_t closed_bytes_{0};
  std::uint64_t lost_{0};             // outside any writer's own count
  std::uint64_t closed_writer_lost_{0};
  std::string last_error_;
  std::map<std::string, std::uint16_t> schemas_;                   // type name -> id, this file
  std::map<std::pair<std::string, std::string>, std::uint16_t> channels_;  // (topic, guid) -> id
};

}  // namespace swarmtwin::recorder
