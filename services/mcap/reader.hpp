#pragma once
/// Reads an MCAP file held in memory (a mapped file, File below, or a buffer).
///
/// A complete file (footer and summary) is read from its summary: schemas, channels, metadata,
/// statistics and chunk indexes, all checked (summary CRC, every offset within the file). A file
/// without a usable footer — a recording cut by SIGKILL or a full disk — is scanned record by
/// record from the start, and read up to its last complete chunk; `damage()` then says where and
/// why the scan stopped. Messages are visited chunk by chunk in file order; each chunk is
/// decompressed (zstd or none) and its CRC checked as it is visited.
///
/// Errors: malformed input throws swarmtwin::Error (kInvalidArgument) whose message names the
/// file, the absolute byte offset (for a chunk's records: the offset within them, and the chunk's
/// offset) and what was expected — never a crash, never an unbounded allocation (a chunk's
/// declared size is bounded by kMaxChunkBytes and by what zstd says the frame holds).
/// Thread-compatible: const methods may run concurrently.

#include "services/mcap/mcap.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace swarmtwin::mcap {

namespace detail {
class Cursor;
}

/// The largest uncompressed chunk a reader accepts (bytes).
inline constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;

/// A message's place in the file: the chunk (index into Reader::chunks()) and its offset within
/// the chunk's uncompressed records. Orders as the file does.
struct Position {
  std::size_t chunk{0};
  std::uint64_t offset{0};
  auto operator<=>(const Position&) const = default;
};

class Reader {
 public:
  /// `bytes` must outlive the reader; `name` (the file's path) starts every error message.
  /// @throws swarmtwin::Error (kInvalidArgument) for a wrong magic, a bad Header, or a complete
  /// file whose summary is inconsistent.
  Reader(std::span<const std::uint8_t> bytes, std::string name);

  const std::string& name() const { return name_; }
  /// True if the file ends in a valid footer and summary (it was closed).
  bool complete() const { return complete_; }
  /// For an incomplete file: "offset N: why the scan stopped" (empty if it ended cleanly at a
  /// record boundary, or the file is complete).
  const std::string& damage() const { return damage_; }
  /// Bytes up to the end of the last complete record the reader uses.
  std::uint64_t readable_bytes() const { return readable_bytes_; }

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::vector<Metadata>& metadata() const { return metadata_; }
  /// The summary's statistics (complete files only).
  const std::optional<Statistics>& statistics() const { return statistics_; }
  /// Every chunk, in file order.
  const std::vector<ChunkIndex>& chunks() const { return chunks_; }

  using Visitor = std::function<bool(const MessageView&, const Position&)>;
  /// Visits the messages of chunks [first.chunk, ...) from `first` on, in file order, until the
  /// visitor returns false or the messages end.
  /// @throws swarmtwin::Error (kInvalidArgument) for a chunk that is malformed, fails its CRC,
  /// or names a channel never defined.
  void ForEachMessage(const Visitor& visit, Position first = {}) const;
  /// Only chunks whose log-time range meets [start_ns, end_ns].
  void ForEachMessageInTime(std::uint64_t start_ns, std::uint64_t end_ns, const Visitor& visit) const;

 private:
  void ReadSummary(std::uint64_t summary_start, std::uint64_t summary_offset_start,
                   std::uint32_t summary_crc);
  void Scan();
  /// Keeps a Schema or Channel record (summary and scan alike); false for any other opcode.
  bool Define(std::uint8_t opcode, detail::Cursor& content);
  /// Decompresses a chunk and checks it; returns the records.
  std::span<const std::uint8_t> ChunkRecords(const ChunkIndex& chunk, std::vector<std::uint8_t>& buffer) const;
  bool VisitChunk(std::size_t chunk, std::uint64_t from, const Visitor& visit,
                  std::vector<std::uint8_t>& buffer) const;

  std::span<const std::uint8_t> bytes_;
  std::string name_;
  bool complete_{false};
  std::string damage_;
  std::uint64_t readable_bytes_{0};
  std::string profile_;
  std::string library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<Metadata> metadata_;
  std::optional<Statistics> statistics_;
  std::vector<ChunkIndex> chunks_;
};

/// A file mapped read-only into memory, for Reader. Move-only.
class File {
 public:
  /// @throws swarmtwin::Error (kNotFound) if the file cannot be opened or mapped.
  explicit File(const std::filesystem::path& path);
  ~File();
  File(File&& other) noexcept;
  File& operator=(File&&) = delete;
  File(const File&) = delete;
  std::span<const std::uint8_t> bytes() const { return {data_, size_}; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  const std::uint8_t* data_{nullptr};
  std::size_t size_{0};
};

}  // namespace swarmtwin::mcap
