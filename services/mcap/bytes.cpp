#include "services/mcap/bytes.hpp"

#include <zlib.h>

namespace swarmtwin::mcap {

std::string OpcodeName(std::uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader: return "Header";
    case Opcode::kFooter: return "Footer";
    case Opcode::kSchema: return "Schema";
    case Opcode::kChannel: return "Channel";
    case Opcode::kMessage: return "Message";
    case Opcode::kChunk: return "Chunk";
    case Opcode::kMessageIndex: return "Message Index";
    case Opcode::kChunkIndex: return "Chunk Index";
    case Opcode::kAttachment: return "Attachment";
    case Opcode::kAttachmentIndex: return "Attachment Index";
    case Opcode::kStatistics: return "Statistics";
    case Opcode::kMetadata: return "Metadata";
    case Opcode::kMetadataIndex: return "Metadata Index";
    case Opcode::kSummaryOffset: return "Summary Offset";
    case Opcode::kDataEnd: return "Data End";
  }
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", opcode);
  return std::string("unknown opcode ") + hex;
}

std::uint32_t Crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  // zlib takes a uInt length: feed it in pieces below 4 GiB.
  constexpr std::size_t kPiece = 1u << 30;
  while (!bytes.empty()) {
    const std::size_t n = std::min(bytes.size(), kPiece);
    crc = static_cast<std::uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(n)));
    bytes = bytes.subspan(n);
  }
  return crc;
}

namespace detail {

void PutKeyValues(Bytes& out, const KeyValues& values) {
  Bytes body;
  for (const auto& [key, value] : values) {
    PutString(body, key);
    PutString(body, value);
  }
  PutInt<std::uint32_t>(out, static_cast<std::uint32_t>(body.size()));
  PutBytes(out, body);
}

void PutRecord(Bytes& out, Opcode opcode, std::span<const std::uint8_t> content) {
  out.push_back(static_cast<std::uint8_t>(opcode));
  PutInt<std::uint64_t>(out, content.size());
  PutBytes(out, content);
}

KeyValues Cursor::KeyValueMap(const char* field) {
  const std::uint64_t start = offset();
  Cursor body(Bytes32(field), start + 4, file_, in_);
  KeyValues values;
  while (body.left() > 0) {
    std::string key = body.String(field);
    values[std::move(key)] = body.String(field);
  }
  return values;
}

void Cursor::FailAt(std::uint64_t offset, const std::string& what) const {
  throw Error(ErrorCode::kInvalidArgument,
              file_ + ": offset " + std::to_string(offset) + (in_.empty() ? "" : " " + in_) + ": " + what);
}

}  // namespace detail
}  // namespace swarmtwin::mcap
