#pragma once
/// Writes one MCAP file: schemas and channels in the data section as they are added, messages in
/// zstd-compressed chunks with a Message Index per channel after each, then on Close() a Data End,
/// a summary (schemas, channels, statistics, metadata and chunk indexes), summary offsets, the
/// footer and the closing magic, and fsync.
///
/// Durability: a chunk is written whole with one write per record and only then counted; a write
/// that fails (disk full, read-only) truncates the file back to the end of the last complete
/// record, drops that chunk's messages (counted in messages_lost()) and throws. The file is thus
/// always a valid prefix that a reader scans to its last complete chunk, also after SIGKILL, and
/// the next chunk is tried again. Memory is bounded by one chunk (chunk_size_bytes, uncompressed)
/// plus one index entry per chunk and per message of the open chunk.
/// Thread-compatible, not thread-safe.

#include "services/mcap/mcap.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace swarmtwin::mcap {

struct WriterOptions {
  /// A chunk is closed once its uncompressed records reach this size (bytes, > 0).
  std::size_t chunk_size_bytes{1u << 20};
  /// zstd's level (1 = fastest); 0 writes chunks uncompressed.
  int zstd_level{3};
  std::string profile;  ///< the Header's profile ("" = none)
  std::string library{"swarmtwin"};
};

class Writer {
 public:
  /// Creates (or truncates) `path` and writes the magic and the Header.
  /// @throws swarmtwin::Error (kNotFound) if the file cannot be created, (kInternal) if the
  /// header cannot be written, (kInvalidArgument) for chunk_size_bytes 0 or a level outside [0, 22].
  Writer(std::filesystem::path path, WriterOptions options);
  /// Closes the file if Close() was not called; errors are printed, never thrown.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Writes a Schema record; returns its id (1, 2, ...).
  /// @throws swarmtwin::Error (kInternal) if the write fails.
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          std::span<const std::uint8_t> data);
  /// Writes a Channel record; returns its id (0, 1, ...).
  /// @throws swarmtwin::Error (kInvalidArgument) for an unknown schema id, (kInternal) if the
  /// write fails.
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding, const KeyValues& metadata);
  /// Writes a Metadata record (the open chunk is closed first, as metadata may not be in one).
  /// @throws swarmtwin::Error (kInternal) if a write fails.
  void AddMetadata(const Metadata& metadata);
  /// Appends a message to the open chunk; closes the chunk when it is full.
  /// @throws swarmtwin::Error (kInvalidArgument) for an unknown channel id, (kInternal) if
  /// closing the chunk failed (its messages are then lost and counted).
  void Write(const MessageView& message);
  /// Closes the open chunk (if any) so that everything written so far survives a SIGKILL.
  /// @throws swarmtwin::Error (kInternal) as Write.
  void Flush();
  /// Flushes, writes the summary and footer, fsyncs and closes. Idempotent.
  /// @throws swarmtwin::Error (kInternal) if a write or the fsync fails.
  void Close();

  const std::filesystem::path& path() const { return path_; }
  /// Bytes in the file (complete records only).
  std::uint64_t bytes_written() const { return offset_; }
  /// Messages in complete chunks, and messages dropped by failed chunk writes.
  std::uint64_t messages_written() const { return statistics_.message_count; }
  std::uint64_t messages_lost() const { return messages_lost_; }
  /// Messages waiting in the open chunk.
  std::size_t messages_pending() const { return pending_messages_; }

 private:
  void WriteRecord(Opcode opcode, std::span<const std::uint8_t> content);
  void WriteRaw(std::span<const std::uint8_t> bytes);
  void FlushChunk();

  std::filesystem::path path_;
  WriterOptions options_;
  int fd_{-1};
  bool closed_{false};
  std::uint64_t offset_{0};           // end of the last complete record
  std::uint32_t data_crc_{0};         // of every byte written to the data section
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<std::pair<std::uint64_t, Metadata>> metadata_;  // (file offset, record)
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics statistics_;
  std::uint64_t messages_lost_{0};
  // The open chunk: its uncompressed records and, per channel, (log time, offset in records).
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::map<std::uint16_t, std::uint64_t> chunk_counts_;
  std::size_t pending_messages_{0};
  std::uint64_t chunk_start_ns_{0};
  std::uint64_t chunk_end_ns_{0};
  std::vector<std::uint8_t> compressed_;  // reused between chunks
};

}  // namespace swarmtwin::mcap
