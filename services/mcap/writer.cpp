#include "services/mcap/writer.hpp"

#include "services/common/error.hpp"
#include "services/mcap/bytes.hpp"

#include <zstd.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace swarmtwin::mcap {

using detail::Bytes;
using detail::PutBytes;
using detail::PutInt;
using detail::PutKeyValues;
using detail::PutRecord;
using detail::PutString;

namespace {
Bytes SchemaContent(const Schema& s) {
  Bytes out;
  PutInt<std::uint16_t>(out, s.id);
  PutString(out, s.name);
  PutString(out, s.encoding);
  PutInt<std::uint32_t>(out, static_cast<std::uint32_t>(s.data.size()));
  PutBytes(out, s.data);
  return out;
}

Bytes ChannelContent(const Channel& c) {
  Bytes out;
  PutInt<std::uint16_t>(out, c.id);
  PutInt<std::uint16_t>(out, c.schema_id);
  PutString(out, c.topic);
  PutString(out, c.message_encoding);
  PutKeyValues(out, c.metadata);
  return out;
}

Bytes MetadataContent(const Metadata& m) {
  Bytes out;
  PutString(out, m.name);
  PutKeyValues(out, m.values);
  return out;
}

template <typename Map>
void PutU16U64Map(Bytes& out, const Map& map) {
  PutInt<std::uint32_t>(out, static_cast<std::uint32_t>(map.size() * 10));
  for (const auto& [key, value] : map) {
    PutInt<std::uint16_t>(out, key);
    PutInt<std::uint64_t>(out, value);
  }
}
}  // namespace

Writer::Writer(std::filesystem::path path, WriterOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  if (options_.chunk_size_bytes == 0) {
    ThrowInvalidArgument("mcap::Writer: chunk_size_bytes is 0; expected at least 1");
  }
  if (options_.zstd_level < 0 || options_.zstd_level > ZSTD_maxCLevel()) {
    ThrowInvalidArgument("mcap::Writer: zstd_level " + std::to_string(options_.zstd_level) +
                         " is outside [0, " + std::to_string(ZSTD_maxCLevel()) + "]");
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw Error(ErrorCode::kNotFound, "mcap::Writer: cannot create " + path_.string() + ": " +
                                          std::strerror(errno));
  }
  Bytes head(std::begin(kMagic), std::end(kMagic));
  Bytes header;
  PutString(header, options_.profile);
  PutString(header, options_.library);
  PutRecord(head, Opcode::kHeader, header);
  WriteRaw(head);
  chunk_.reserve(options_.chunk_size_bytes + 4096);
}

Writer::~Writer() {
  try {
    Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin: closing %s failed: %s\n", path_.c_str(), e.what());
  }
  if (fd_ >= 0) ::close(fd_);
}

// Writes bytes at the end of the last complete record; on a failure the file is cut back there,
// so that it never ends in half a record.
void Writer::WriteRaw(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      if (::ftruncate(fd_, static_cast<off_t>(offset_)) != 0 ||
          ::lseek(fd_, static_cast<off_t>(offset_), SEEK_SET) < 0) {
        std::fprintf(stderr, "swarmtwin: %s: cannot cut the file back to offset %llu: %s\n",
                     path_.c_str(), static_cast<unsigned long long>(offset_), std::strerror(errno));
      }
      throw Error(ErrorCode::kInternal, "mcap::Writer: write(" + path_.string() + ", offset " +
                                            std::to_string(offset_) + "): " + std::strerror(error));
    }
    done += static_cast<std::size_t>(n);
  }
  data_crc_ = Crc32(bytes, data_crc_);
  offset_ += bytes.size();
}

void Writer::WriteRecord(Opcode opcode, std::span<const std::uint8_t> content) {
  Bytes record;
  PutRecord(record, opcode, content);
  WriteRaw(record);
}

std::uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding,
                                std::span<const std::uint8_t> data) {
  Schema schema{.id = static_cast<std::uint16_t>(schemas_.size() + 1), .name = name,
                .encoding = encoding, .data = Bytes(data.begin(), data.end())};
  WriteRecord(Opcode::kSchema, SchemaContent(schema));
  const std::uint16_t id = schema.id;
  schemas_.emplace(id, std::move(schema));
  return id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding, const KeyValues& metadata) {
  if (schema_id != 0 && !schemas_.contains(schema_id)) {
    ThrowInvalidArgument("mcap::Writer::AddChannel(" + topic + "): schema id " +
                         std::to_string(schema_id) + " was never added (0 or 1.." +
                         std::to_string(schemas_.size()) + ")");
  }
  Channel channel{.id = static_cast<std::uint16_t>(channels_.size()), .schema_id = schema_id,
                  .topic = topic, .message_encoding = message_encoding, .metadata = metadata};
  WriteRecord(Opcode::kChannel, ChannelContent(channel));
  const std::uint16_t id = channel.id;
  channels_.emplace(id, std::move(channel));
  return id;
}

void Writer::AddMetadata(const Metadata& metadata) {
  FlushChunk();
  const std::uint64_t at = offset_;
  WriteRecord(Opcode::kMetadata, MetadataContent(metadata));
  metadata_.emplace_back(at, metadata);
}

void Writer::Write(const MessageView& message) {
  if (!channels_.contains(message.channel_id)) {
    ThrowInvalidArgument("mcap::Writer::Write: channel id " + std::to_string(message.channel_id) +
                         " was never added (0.." + std::to_string(channels_.size()) + " exclusive)");
  }
  if (pending_messages_ == 0) {
    chunk_start_ns_ = message.log_time_ns;
    chunk_end_ns_ = message.log_time_ns;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, message.log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, message.log_time_ns);
  chunk_index_[message.channel_id].emplace_back(message.log_time_ns, chunk_.size());
  ++chunk_counts_[message.channel_id];
  ++pending_messages_;
  chunk_.push_back(static_cast<std::uint8_t>(Opcode::kMessage));
  PutInt<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + message.data.size());
  PutInt<std::uint16_t>(chunk_, message.channel_id);
  PutInt<std::uint32_t>(chunk_, message.sequence);
  PutInt<std::uint64_t>(chunk_, message.log_time_ns);
  PutInt<std::uint64_t>(chunk_, message.publish_time_ns);
  PutBytes(chunk_, message.data);
  if (chunk_.size() >= options_.chunk_size_bytes) FlushChunk();
}

void Writer::Flush() { FlushChunk(); }

void Writer::FlushChunk() {
  if (pending_messages_ == 0) return;
  const std::size_t messages = pending_messages_;
  // Whatever happens below, the open chunk is done: written, or lost and counted.
  struct Reset {
    Writer& w;
    ~Reset() {
      w.chunk_.clear();
      w.chunk_index_.clear();
      w.chunk_counts_.clear();
      w.pending_messages_ = 0;
    }
  } reset{*this};

  std::span<const std::uint8_t> records = chunk_;
  std::string compression;
  if (options_.zstd_level > 0) {
    compressed_.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(compressed_.data(), compressed_.size(), chunk_.data(),
                                        chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(n)) {
      messages_lost_ += messages;
      throw Error(ErrorCode::kInternal, std::string("mcap::Writer: zstd: ") + ZSTD_getErrorName(n));
    }
    records = std::span<const std::uint8_t>(compressed_.data(), n);
    compression = "zstd";
  }
  Bytes chunk;
  PutInt<std::uint64_t>(chunk, chunk_start_ns_);
  PutInt<std::uint64_t>(chunk, chunk_end_ns_);
  PutInt<std::uint64_t>(chunk, chunk_.size());
  PutInt<std::uint32_t>(chunk, Crc32(chunk_));
  PutString(chunk, compression);
  PutInt<std::uint64_t>(chunk, records.size());
  PutBytes(chunk, records);

  ChunkIndex index{.message_start_time_ns = chunk_start_ns_, .message_end_time_ns = chunk_end_ns_,
                   .chunk_start_offset = offset_, .compression = compression,
                   .compressed_size = records.size(), .uncompressed_size = chunk_.size()};
  // The chunk and its message indexes go out in one write, so that a full disk leaves the file
  // at the previous chunk's end.
  Bytes out;
  PutRecord(out, Opcode::kChunk, chunk);
  index.chunk_length = out.size();
  for (const auto& [channel, entries] : chunk_index_) {
    index.message_index_offsets[channel] = offset_ + out.size();
    Bytes content;
    PutInt<std::uint16_t>(content, channel);
    PutInt<std::uint32_t>(content, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      PutInt<std::uint64_t>(content, time);
      PutInt<std::uint64_t>(content, at);
    }
    PutRecord(out, Opcode::kMessageIndex, content);
  }
  index.message_index_length = out.size() - index.chunk_length;
  try {
    WriteRaw(out);
  } catch (const Error&) {
    messages_lost_ += messages;
    throw;
  }
  if (statistics_.message_count == 0) {
    statistics_.message_start_time_ns = chunk_start_ns_;
    statistics_.message_end_time_ns = chunk_end_ns_;
  }
  statistics_.message_start_time_ns = std::min(statistics_.message_start_time_ns, chunk_start_ns_);
  statistics_.message_end_time_ns = std::max(statistics_.message_end_time_ns, chunk_end_ns_);
  statistics_.message_count += messages;
  for (const auto& [channel, count] : chunk_counts_) statistics_.channel_message_counts[channel] += count;
  chunk_indexes_.push_back(std::move(index));
}

void Writer::Close() {
  if (closed_) return;
  FlushChunk();
  closed_ = true;
  Bytes data_end;
  PutInt<std::uint32_t>(data_end, data_crc_);
  WriteRecord(Opcode::kDataEnd, data_end);

  // The summary: one group per record kind, each found through a Summary Offset record.
  const std::uint64_t summary_start = offset_;
  Bytes summary;
  std::vector<std::tuple<Opcode, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](Opcode opcode, auto&& put_all) {
    const std::uint64_t start = summary.size();
    put_all();
    if (summary.size() > start) groups.emplace_back(opcode, summary_start + start, summary.size() - start);
  };
  group(Opcode::kSchema, [&] {
    for (const auto& [id, s] : schemas_) PutRecord(summary, Opcode::kSchema, SchemaContent(s));
  });
  group(Opcode::kChannel, [&] {
    for (const auto& [id, c] : channels_) PutRecord(summary, Opcode::kChannel, ChannelContent(c));
  });
  group(Opcode::kStatistics, [&] {
    Bytes s;
    PutInt<std::uint64_t>(s, statistics_.message_count);
    PutInt<std::uint16_t>(s, static_cast<std::uint16_t>(schemas_.size()));
    PutInt<std::uint32_t>(s, static_cast<std::uint32_t>(channels_.size()));
    PutInt<std::uint32_t>(s, 0);  // attachments
    PutInt<std::uint32_t>(s, static_cast<std::uint32_t>(metadata_.size()));
    PutInt<std::uint32_t>(s, static_cast<std::uint32_t>(chunk_indexes_.size()));
    PutInt<std::uint64_t>(s, statistics_.message_start_time_ns);
    PutInt<std::uint64_t>(s, statistics_.message_end_time_ns);
    PutU16U64Map(s, statistics_.channel_message_counts);
    PutRecord(summary, Opcode::kStatistics, s);
  });
  group(Opcode::kMetadataIndex, [&] {
    for (const auto& [at, m] : metadata_) {
      Bytes s;
      PutInt<std::uint64_t>(s, at);
      PutInt<std::uint64_t>(s, kRecordPrefixBytes + MetadataContent(m).size());
      PutString(s, m.name);
      PutRecord(summary, Opcode::kMetadataIndex, s);
    }
  });
  group(Opcode::kChunkIndex, [&] {
    for (const ChunkIndex& c : chunk_indexes_) {
      Bytes s;
      PutInt<std::uint64_t>(s, c.message_start_time_ns);
      PutInt<std::uint64_t>(s, c.message_end_time_ns);
      PutInt<std::uint64_t>(s, c.chunk_start_offset);
      PutInt<std::uint64_t>(s, c.chunk_length);
      PutU16U64Map(s, c.message_index_offsets);
      PutInt<std::uint64_t>(s, c.message_index_length);
      PutString(s, c.compression);
      PutInt<std::uint64_t>(s, c.compressed_size);
      PutInt<std::uint64_t>(s, c.uncompressed_size);
      PutRecord(summary, Opcode::kChunkIndex, s);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [opcode, start, length] : groups) {
    Bytes s;
    s.push_back(static_cast<std::uint8_t>(opcode));
    PutInt<std::uint64_t>(s, start);
    PutInt<std::uint64_t>(s, length);
    PutRecord(summary, Opcode::kSummaryOffset, s);
  }
  // The footer's CRC covers the summary through the footer's summary_offset_start field.
  Bytes tail;
  tail.push_back(static_cast<std::uint8_t>(Opcode::kFooter));
  PutInt<std::uint64_t>(tail, 8 + 8 + 4);
  PutInt<std::uint64_t>(tail, summary_start);
  PutInt<std::uint64_t>(tail, summary_offset_start);
  std::uint32_t crc = Crc32(summary);
  crc = Crc32(tail, crc);
  PutInt<std::uint32_t>(tail, crc);
  PutBytes(tail, std::span<const std::uint8_t>(kMagic, sizeof kMagic));
  PutBytes(summary, tail);
  WriteRaw(summary);
  if (::fsync(fd_) != 0) {
    throw Error(ErrorCode::kInternal, "mcap::Writer: fsync(" + path_.string() + "): " + std::strerror(errno));
  }
}

}  // namespace swarmtwin::mcap
