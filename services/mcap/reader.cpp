#include "services/mcap/reader.hpp"

#include "services/common/error.hpp"
#include "services/mcap/bytes.hpp"

#include <zstd.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace swarmtwin::mcap {

using detail::Cursor;

namespace {
constexpr std::uint64_t kFooterContentBytes = 8 + 8 + 4;
constexpr std::uint64_t kFooterRecordBytes = kRecordPrefixBytes + kFooterContentBytes;

std::string Hex(std::uint32_t value) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08x", value);
  return s;
}

bool IsMagic(std::span<const std::uint8_t> bytes) {
  return bytes.size() >= sizeof kMagic && std::memcmp(bytes.data(), kMagic, sizeof kMagic) == 0;
}

/// One record: opcode, and a cursor over its content.
struct Record {
  std::uint8_t opcode{0};
  std::uint64_t offset{0};  // of the opcode
  std::span<const std::uint8_t> content;
};

/// The next record at `c`, its content bounded by what is left.
Record NextRecord(Cursor& c) {
  Record r;
  r.offset = c.offset();
  r.opcode = c.Int<std::uint8_t>("record opcode");
  const auto length = c.Int<std::uint64_t>("record length");
  if (length > c.left()) {
    c.FailAt(r.offset, "a " + OpcodeName(r.opcode) + " record claims " + std::to_string(length) +
                           " bytes of content, only " + std::to_string(c.left()) + " are left");
  }
  r.content = c.Take(length, "record content");
  return r;
}

Schema ParseSchema(Cursor c) {
  Schema s;
  s.id = c.Int<std::uint16_t>("Schema id");
  s.name = c.String("Schema name");
  s.encoding = c.String("Schema encoding");
  const auto data = c.Bytes32("Schema data");
  s.data.assign(data.begin(), data.end());
  if (s.id == 0) c.Fail("Schema id 0 is reserved; expected 1..65535");
  return s;
}

Channel ParseChannel(Cursor c) {
  Channel ch;
  ch.id = c.Int<std::uint16_t>("Channel id");
  ch.schema_id = c.Int<std::uint16_t>("Channel schema_id");
  ch.topic = c.String("Channel topic");
  ch.message_encoding = c.String("Channel message_encoding");
  ch.metadata = c.KeyValueMap("Channel metadata");
  return ch;
}

std::map<std::uint16_t, std::uint64_t> ParseU16U64Map(Cursor& c, const char* field) {
  const std::uint64_t start = c.offset();
  const auto body = c.Bytes32(field);
  if (body.size() % 10 != 0) {
    c.FailAt(start, std::string(field) + ": " + std::to_string(body.size()) +
                        " bytes, expected a multiple of 10 (u16 key, u64 value)");
  }
  std::map<std::uint16_t, std::uint64_t> out;
  for (std::size_t i = 0; i < body.size(); i += 10) {
    std::uint16_t key = 0;
    std::uint64_t value = 0;
    for (int b = 0; b < 2; ++b) key = static_cast<std::uint16_t>(key | body[i + b] << (8 * b));
    for (int b = 0; b < 8; ++b) value |= static_cast<std::uint64_t>(body[i + 2 + b]) << (8 * b);
    out[key] = value;
  }
  return out;
}

Metadata ParseMetadata(Cursor c) {
  Metadata m;
  m.name = c.String("Metadata name");
  m.values = c.KeyValueMap("Metadata metadata");
  return m;
}

/// A Chunk record's fields up to its records; `records` is left on the compressed bytes.
struct ChunkHeader {
  ChunkIndex index;
  std::uint32_t crc{0};
  std::span<const std::uint8_t> records;
  std::uint64_t records_offset{0};
};

ChunkHeader ParseChunk(Cursor c, std::uint64_t record_offset, std::uint64_t record_length) {
  ChunkHeader h;
  h.index.message_start_time_ns = c.Int<std::uint64_t>("Chunk message_start_time");
  h.index.message_end_time_ns = c.Int<std::uint64_t>("Chunk message_end_time");
  h.index.uncompressed_size = c.Int<std::uint64_t>("Chunk uncompressed_size");
  h.crc = c.Int<std::uint32_t>("Chunk uncompressed_crc");
  h.index.compression = c.String("Chunk compression");
  const auto n = c.Int<std::uint64_t>("Chunk records length");
  h.records_offset = c.offset();
  h.records = c.Take(n, "Chunk records");
  h.index.compressed_size = n;
  h.index.chunk_start_offset = record_offset;
  h.index.chunk_length = record_length;
  if (h.index.compression != "zstd" && !h.index.compression.empty()) {
    c.FailAt(record_offset, "Chunk compression \"" + h.index.compression +
                                "\" is not supported; expected \"zstd\" or \"\" (none)");
  }
  if (h.index.uncompressed_size > kMaxChunkBytes) {
    c.FailAt(record_offset, "Chunk uncompressed_size " + std::to_string(h.index.uncompressed_size) +
                                " is above the limit of " + std::to_string(kMaxChunkBytes) + " bytes");
  }
  if (h.index.compression.empty() && n != h.index.uncompressed_size) {
    c.FailAt(record_offset, "uncompressed Chunk holds " + std::to_string(n) +
                                " bytes of records, its uncompressed_size says " +
                                std::to_string(h.index.uncompressed_size));
  }
  return h;
}
}  // namespace

Reader::Reader(std::span<const std::uint8_t> bytes, std::string name)
    : bytes_(bytes), name_(std::move(name)) {
  Cursor c(bytes_, 0, name_);
  if (!IsMagic(bytes_)) {
    c.Fail("not an MCAP file: expected the magic 89 4D 43 41 50 30 0D 0A (\\x89MCAP0\\r\\n)");
  }
  c.Take(sizeof kMagic, "magic");
  const Record header = NextRecord(c);
  if (header.opcode != static_cast<std::uint8_t>(Opcode::kHeader)) {
    c.FailAt(header.offset, "expected the Header record (opcode 0x01), found " + OpcodeName(header.opcode));
  }
  Cursor h(header.content, header.offset + kRecordPrefixBytes, name_);
  profile_ = h.String("Header profile");
  library_ = h.String("Header library");
  readable_bytes_ = c.offset();

  // A closed file ends in Footer + magic; its summary (if any) is read instead of the data.
  const std::uint64_t size = bytes_.size();
  if (size >= c.offset() + kFooterRecordBytes + sizeof kMagic && IsMagic(bytes_.subspan(size - sizeof kMagic))) {
    const std::uint64_t footer = size - sizeof kMagic - kFooterRecordBytes;
    Cursor f(bytes_.subspan(footer, kFooterRecordBytes), footer, name_);
    const auto opcode = f.Int<std::uint8_t>("Footer opcode");
    const auto length = f.Int<std::uint64_t>("Footer length");
    if (opcode == static_cast<std::uint8_t>(Opcode::kFooter) && length == kFooterContentBytes) {
      const auto summary_start = f.Int<std::uint64_t>("Footer summary_start");
      const auto summary_offset_start = f.Int<std::uint64_t>("Footer summary_offset_start");
      const auto summary_crc = f.Int<std::uint32_t>("Footer summary_crc");
      if (summary_start != 0) {
        ReadSummary(summary_start, summary_offset_start, summary_crc);
        complete_ = true;
        readable_bytes_ = size;
        return;
      }
    }
  }
  Scan();
}

void Reader::ReadSummary(std::uint64_t summary_start, std::uint64_t summary_offset_start,
                         std::uint32_t summary_crc) {
  const std::uint64_t footer = bytes_.size() - sizeof kMagic - kFooterRecordBytes;
  Cursor whole(bytes_, 0, name_);
  if (summary_start < readable_bytes_ || summary_start > footer) {
    whole.FailAt(footer, "Footer summary_start " + std::to_string(summary_start) + " is outside [" +
                             std::to_string(readable_bytes_) + ", " + std::to_string(footer) + "]");
  }
  const std::uint64_t summary_end =
      summary_offset_start == 0 ? footer : summary_offset_start;
  if (summary_end < summary_start || summary_end > footer) {
    whole.FailAt(footer, "Footer summary_offset_start " + std::to_string(summary_offset_start) +
                             " is outside [" + std::to_string(summary_start) + ", " + std::to_string(footer) + "]");
  }
  if (summary_crc != 0) {
    const std::uint64_t covered = footer + kRecordPrefixBytes + 16 - summary_start;
    const std::uint32_t crc = Crc32(bytes_.subspan(summary_start, covered));
    if (crc != summary_crc) {
      whole.FailAt(summary_start, "the summary's CRC-32 is " + Hex(crc) + ", the Footer says " +
                                      Hex(summary_crc) + " (the summary or footer is damaged)");
    }
  }
  Cursor c(bytes_.subspan(summary_start, summary_end - summary_start), summary_start, name_);
  while (c.left() > 0) {
    const Record r = NextRecord(c);
    Cursor content(r.content, r.offset + kRecordPrefixBytes, name_);
    if (Define(r.opcode, content)) continue;
    switch (static_cast<Opcode>(r.opcode)) {
      case Opcode::kStatistics: {
        Statistics s;
        s.message_count = content.Int<std::uint64_t>("Statistics message_count");
        s.schema_count = content.Int<std::uint16_t>("Statistics schema_count");
        s.channel_count = content.Int<std::uint32_t>("Statistics channel_count");
        s.attachment_count = content.Int<std::uint32_t>("Statistics attachment_count");
        s.metadata_count = content.Int<std::uint32_t>("Statistics metadata_count");
        s.chunk_count = content.Int<std::uint32_t>("Statistics chunk_count");
        s.message_start_time_ns = content.Int<std::uint64_t>("Statistics message_start_time");
        s.message_end_time_ns = content.Int<std::uint64_t>("Statistics message_end_time");
        s.channel_message_counts = ParseU16U64Map(content, "Statistics channel_message_counts");
        statistics_ = std::move(s);
        break;
      }
      case Opcode::kChunkIndex: {
        ChunkIndex ci;
        ci.message_start_time_ns = content.Int<std::uint64_t>("Chunk Index message_start_time");
        ci.message_end_time_ns = content.Int<std::uint64_t>("Chunk Index message_end_time");
        ci.chunk_start_offset = content.Int<std::uint64_t>("Chunk Index chunk_start_offset");
        ci.chunk_length = content.Int<std::uint64_t>("Chunk Index chunk_length");
        ci.message_index_offsets = ParseU16U64Map(content, "Chunk Index message_index_offsets");
        ci.message_index_length = content.Int<std::uint64_t>("Chunk Index message_index_length");
        ci.compression = content.String("Chunk Index compression");
        ci.compressed_size = content.Int<std::uint64_t>("Chunk Index compressed_size");
        ci.uncompressed_size = content.Int<std::uint64_t>("Chunk Index uncompressed_size");
        if (ci.chunk_start_offset < readable_bytes_ || ci.chunk_length > summary_start ||
            ci.chunk_start_offset > summary_start - ci.chunk_length) {
          content.FailAt(r.offset, "Chunk Index points at bytes [" + std::to_string(ci.chunk_start_offset) +
                                       ", +" + std::to_string(ci.chunk_length) +
                                       ") outside the data section [" + std::to_string(readable_bytes_) +
                                       ", " + std::to_string(summary_start) + ")");
        }
        if (ci.uncompressed_size > kMaxChunkBytes) {
          content.FailAt(r.offset, "Chunk Index uncompressed_size " + std::to_string(ci.uncompressed_size) +
                                       " is above the limit of " + std::to_string(kMaxChunkBytes) + " bytes");
        }
        chunks_.push_back(std::move(ci));
        break;
      }
      case Opcode::kMetadataIndex: {
        const auto at = content.Int<std::uint64_t>("Metadata Index offset");
        const auto length = content.Int<std::uint64_t>("Metadata Index length");
        if (at < readable_bytes_ || length < kRecordPrefixBytes || length > summary_start ||
            at > summary_start - length) {
          content.FailAt(r.offset, "Metadata Index points at bytes [" + std::to_string(at) + ", +" +
                                       std::to_string(length) + ") outside the data section");
        }
        Cursor m(bytes_.subspan(at, length), at, name_);
        const Record meta = NextRecord(m);
        if (meta.opcode != static_cast<std::uint8_t>(Opcode::kMetadata)) {
          m.FailAt(at, "the Metadata Index points at a " + OpcodeName(meta.opcode) + " record; expected Metadata");
        }
        metadata_.push_back(ParseMetadata(Cursor(meta.content, at + kRecordPrefixBytes, name_)));
        break;
      }
      default:
        break;  // other summary records (attachment indexes, offsets) are not needed
    }
  }
  std::sort(chunks_.begin(), chunks_.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
    return a.chunk_start_offset < b.chunk_start_offset;
  });
}

bool Reader::Define(std::uint8_t opcode, detail::Cursor& content) {
  if (opcode == static_cast<std::uint8_t>(Opcode::kSchema)) {
    Schema s = ParseSchema(content);
    schemas_[s.id] = std::move(s);
    return true;
  }
  if (opcode == static_cast<std::uint8_t>(Opcode::kChannel)) {
    Channel ch = ParseChannel(content);
    channels_[ch.id] = std::move(ch);
    return true;
  }
  return false;
}

void Reader::Scan() {
  Cursor c(bytes_.subspan(readable_bytes_), readable_bytes_, name_);
  std::vector<std::uint8_t> buffer;
  try {
    while (c.left() > 0) {
      const Record r = NextRecord(c);
      Cursor content(r.content, r.offset + kRecordPrefixBytes, name_);
      switch (static_cast<Opcode>(r.opcode)) {
        case Opcode::kMetadata:
          metadata_.push_back(ParseMetadata(content));
          break;
        case Opcode::kChunk: {
          ChunkIndex index = ParseChunk(content, r.offset, kRecordPrefixBytes + r.content.size()).index;
          ChunkRecords(index, buffer);  // the whole chunk must check, or the scan ends before it
          chunks_.push_back(std::move(index));
          break;
        }
        case Opcode::kFooter:
          complete_ = true;
          readable_bytes_ = c.offset();
          return;
        default:
          if (Define(r.opcode, content)) break;
          if (r.opcode == 0 || (r.opcode > static_cast<std::uint8_t>(Opcode::kDataEnd) && r.opcode < 0x80)) {
            c.FailAt(r.offset, OpcodeName(r.opcode) + ": MCAP version 0 defines opcodes 0x01-0x0F "
                                                      "(0x80-0xFF are private records, skipped)");
          }
          break;  // message indexes, data end, summary records, private records
      }
      readable_bytes_ = c.offset();
    }
  } catch (const Error& e) {
    damage_ = e.what();
  }
}

std::span<const std::uint8_t> Reader::ChunkRecords(const ChunkIndex& chunk,
                                                   std::vector<std::uint8_t>& buffer) const {
  Cursor c(bytes_.subspan(chunk.chunk_start_offset, chunk.chunk_length), chunk.chunk_start_offset, name_);
  const Record r = NextRecord(c);
  if (r.opcode != static_cast<std::uint8_t>(Opcode::kChunk)) {
    c.FailAt(r.offset, "expected a Chunk record (opcode 0x06), found " + OpcodeName(r.opcode));
  }
  const ChunkHeader h =
      ParseChunk(Cursor(r.content, r.offset + kRecordPrefixBytes, name_), r.offset, chunk.chunk_length);
  // The index the reader hands out must describe the chunk it reads.
  if (h.index.uncompressed_size != chunk.uncompressed_size || h.index.compression != chunk.compression) {
    c.FailAt(r.offset, "the Chunk holds " + std::to_string(h.index.uncompressed_size) + " bytes of records (" +
                           (h.index.compression.empty() ? "uncompressed" : h.index.compression) +
                           "), its Chunk Index says " + std::to_string(chunk.uncompressed_size) + " (" +
                           (chunk.compression.empty() ? "uncompressed" : chunk.compression) + ")");
  }
  std::span<const std::uint8_t> records = h.records;
  if (h.index.compression == "zstd") {
    const unsigned long long frame = ZSTD_getFrameContentSize(h.records.data(), h.records.size());
    if (frame == ZSTD_CONTENTSIZE_ERROR || frame == ZSTD_CONTENTSIZE_UNKNOWN ||
        frame != h.index.uncompressed_size) {
      c.FailAt(h.records_offset, "the Chunk's zstd frame " +
                                     std::string(frame == ZSTD_CONTENTSIZE_ERROR ? "is not a zstd frame"
                                                 : frame == ZSTD_CONTENTSIZE_UNKNOWN
                                                     ? "does not state its size"
                                                     : "holds " + std::to_string(frame) + " bytes") +
                                     "; expected a frame of uncompressed_size " +
                                     std::to_string(h.index.uncompressed_size) + " bytes");
    }
    buffer.resize(static_cast<std::size_t>(h.index.uncompressed_size));
    const std::size_t n = ZSTD_decompress(buffer.data(), buffer.size(), h.records.data(), h.records.size());
    if (ZSTD_isError(n) || n != buffer.size()) {
      c.FailAt(h.records_offset, std::string("the Chunk's records do not decompress: ") +
                                     (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "short frame"));
    }
    records = buffer;
  }
  if (h.crc != 0) {
    const std::uint32_t crc = Crc32(records);
    if (crc != h.crc) {
      c.FailAt(r.offset, "the Chunk's uncompressed records have CRC-32 " + Hex(crc) + ", the Chunk says " +
                             Hex(h.crc) + " (the chunk is damaged)");
    }
  }
  return records;
}

bool Reader::VisitChunk(std::size_t chunk, std::uint64_t from, const Visitor& visit,
                        std::vector<std::uint8_t>& buffer) const {
  const ChunkIndex& index = chunks_[chunk];
  const std::span<const std::uint8_t> records = ChunkRecords(index, buffer);
  const std::string in = "of the records of the Chunk at offset " + std::to_string(index.chunk_start_offset);
  if (from > records.size()) {
    throw Error(ErrorCode::kInvalidArgument, name_ + ": position " + std::to_string(from) + " " + in +
                                                 " is past its " + std::to_string(records.size()) + " bytes");
  }
  Cursor c(records.subspan(from), from, name_, in);
  while (c.left() > 0) {
    const std::uint64_t at = c.offset();
    const Record r = NextRecord(c);
    if (r.opcode != static_cast<std::uint8_t>(Opcode::kMessage)) continue;
    Cursor m(r.content, at + kRecordPrefixBytes, name_, in);
    MessageView view;
    view.channel_id = m.Int<std::uint16_t>("Message channel_id");
    view.sequence = m.Int<std::uint32_t>("Message sequence");
    view.log_time_ns = m.Int<std::uint64_t>("Message log_time");
    view.publish_time_ns = m.Int<std::uint64_t>("Message publish_time");
    view.data = m.Take(m.left(), "Message data");
    if (!channels_.contains(view.channel_id)) {
      m.FailAt(at, "Message on channel " + std::to_string(view.channel_id) +
                       ", which no Channel record defines (" + std::to_string(channels_.size()) +
                       " channels known)");
    }
    if (!visit(view, Position{chunk, at})) return false;
  }
  return true;
}

void Reader::ForEachMessage(const Visitor& visit, Position first) const {
  std::vector<std::uint8_t> buffer;
  for (std::size_t i = first.chunk; i < chunks_.size(); ++i) {
    if (!VisitChunk(i, i == first.chunk ? first.offset : 0, visit, buffer)) return;
  }
}

void Reader::ForEachMessageInTime(std::uint64_t start_ns, std::uint64_t end_ns, const Visitor& visit) const {
  std::vector<std::uint8_t> buffer;
  for (std::size_t i = 0; i < chunks_.size(); ++i) {
    if (chunks_[i].message_end_time_ns < start_ns || chunks_[i].message_start_time_ns > end_ns) continue;
    if (!VisitChunk(i, 0, visit, buffer)) return;
  }
}

File::File(const std::filesystem::path& path) : path_(path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw Error(ErrorCode::kNotFound, "cannot open " + path.string() + ": " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    throw Error(ErrorCode::kNotFound, "cannot stat " + path.string() + ": " + std::strerror(error));
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) {
      const int error = errno;
      ::close(fd);
      throw Error(ErrorCode::kNotFound, "cannot map " + path.string() + ": " + std::strerror(error));
    }
    data_ = static_cast<const std::uint8_t*>(p);
  }
  ::close(fd);
}

File::File(File&& other) noexcept
    : path_(std::move(other.path_)), data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)) {}

File::~File() {
  if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

}  // namespace swarmtwin::mcap
