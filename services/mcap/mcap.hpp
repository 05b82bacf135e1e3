#pragma once
/// The records of an MCAP file (the public MCAP format specification, major version 0) that
/// swarmtwin writes and reads: plain data, no I/O. Times are nanoseconds (the writer's log time
/// is the recorder's wall clock at receipt, publish time the DDS source timestamp). All integers
/// are little-endian on disk; strings and byte arrays carry a u32 length prefix, a chunk's
/// records a u64 one.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarmtwin::mcap {

/// The 8 bytes that open and close every MCAP file: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
/// "Header", "Chunk", ... or "unknown opcode 0x42".
std::string OpcodeName(std::uint8_t opcode);

/// An opcode and u64 length in front of every record.
inline constexpr std::size_t kRecordPrefixBytes = 9;

using KeyValues = std::map<std::string, std::string>;

struct Schema {
  std::uint16_t id{0};  ///< 0 is reserved ("no schema")
  std::string name;     ///< e.g. "swarmtwin::msg::RobotState"
  std::string encoding;  ///< e.g. "omgidl"
  std::vector<std::uint8_t> data;  ///< e.g. the IDL text
};

struct Channel {
  std::uint16_t id{0};
  std::uint16_t schema_id{0};
  std::string topic;
  std::string message_encoding;  ///< e.g. "cdr"
  KeyValues metadata;
};

struct Metadata {
  std::string name;
  KeyValues values;
};

/// A message as a reader hands it out: `data` points into the reader's (decompressed) buffer
/// and is valid only during the visit.
struct MessageView {
  std::uint16_t channel_id{0};
  std::uint32_t sequence{0};
  std::uint64_t log_time_ns{0};
  std::uint64_t publish_time_ns{0};
  std::span<const std::uint8_t> data;
};

struct ChunkIndex {
  std::uint64_t message_start_time_ns{0};
  std::uint64_t message_end_time_ns{0};
  std::uint64_t chunk_start_offset{0};  ///< file offset of the Chunk record's opcode
  std::uint64_t chunk_length{0};        ///< the whole Chunk record, prefix included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  ///< channel -> file offset
  std::uint64_t message_index_length{0};  ///< all Message Index records after the chunk
  std::string compression;                ///< "zstd" or "" (none)
  std::uint64_t compressed_size{0};
  std::uint64_t uncompressed_size{0};
};

struct Statistics {
  std::uint64_t message_count{0};
  std::uint16_t schema_count{0};
  std::uint32_t channel_count{0};
  std::uint32_t attachment_count{0};
  std::uint32_t metadata_count{0};
  std::uint32_t chunk_count{0};
  std::uint64_t message_start_time_ns{0};
  std::uint64_t message_end_time_ns{0};
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// CRC-32 (ISO-HDLC, zlib's) of bytes, continuing from `crc` (0 to start).
std::uint32_t Crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace swarmtwin::mcap
