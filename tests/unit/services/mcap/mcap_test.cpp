// The MCAP writer and reader against each other and against damaged files: every malformed file
// gets an error that names the file and the byte offset, a cut file reads to its last chunk.
#include "services/common/error.hpp"
#include "services/mcap/reader.hpp"
#include "services/mcap/writer.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace swarmtwin::mcap {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

class McapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mcap_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Writes `messages` messages on two channels, chunks of `chunk_bytes`, closed or not.
  fs::path WriteFile(int messages, std::size_t chunk_bytes, bool close = true) {
    const auto path = dir_ / "test.mcap";
    auto writer = std::make_unique<Writer>(path, WriterOptions{.chunk_size_bytes = chunk_bytes});
    const std::string idl = "struct A { long x; };";
    const auto schema = writer->AddSchema("A", "omgidl", Bytes(idl.begin(), idl.end()));
    channels_[0] = writer->AddChannel(schema, "rt/a", "cdr", {{"writer_guid", "01.02"}});
    channels_[1] = writer->AddChannel(schema, "rt/b", "cdr", {});
    writer->AddMetadata({"swarmtwin", {{"mission_id", "m1"}}});
    for (int i = 0; i < messages; ++i) {
      const Bytes payload = Payload(i);
      writer->Write({.channel_id = channels_[i % 2],
                     .sequence = static_cast<std::uint32_t>(i),
                     .log_time_ns = 1000u + static_cast<std::uint64_t>(i),
                     .publish_time_ns = 500u + static_cast<std::uint64_t>(i),
                     .data = payload});
    }
    if (close) {
      writer->Close();
    } else {
      writer->Flush();
      writer.release();  // as if the process were killed: no summary, no footer
    }
    return path;
  }
  static Bytes Payload(int i) {
    return Bytes{0, 1, 0, 0, static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), 7, 7};
  }
  static Bytes Read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
  }
  static std::vector<std::uint32_t> Sequences(const Reader& reader) {
    std::vector<std::uint32_t> out;
    reader.ForEachMessage([&](const MessageView& m, const Position&) {
      EXPECT_EQ(Bytes(m.data.begin(), m.data.end()), Payload(static_cast<int>(m.sequence)));
      out.push_back(m.sequence);
      return true;
    });
    return out;
  }
  /// The error a reader throws, or for a file without a footer the damage that ended its scan.
  static std::string ErrorOf(const Bytes& bytes) {
    try {
      Reader reader(bytes, "bad.mcap");
      Sequences(reader);
      return reader.damage();
    } catch (const Error& e) {
      return e.what();
    }
  }
  /// N of the first "offset N" in an error message.
  static std::uint64_t OffsetIn(const std::string& error) {
    const auto at = error.find("offset ");
    return at == std::string::npos ? ~0ull : std::stoull(error.substr(at + 7));
  }

  fs::path dir_;
  std::uint16_t channels_[2]{};
};

TEST_F(McapTest, RoundTripKeepsEveryMessageInOrderWithItsChannelAndTimes) {
  const auto bytes = Read(WriteFile(1000, 512));
  Reader reader(bytes, "test.mcap");
  ASSERT_TRUE(reader.complete());
  EXPECT_GT(reader.chunks().size(), 5u);
  ASSERT_TRUE(reader.statistics().has_value());
  EXPECT_EQ(reader.statistics()->message_count, 1000u);
  EXPECT_EQ(reader.statistics()->message_start_time_ns, 1000u);
  EXPECT_EQ(reader.statistics()->message_end_time_ns, 1999u);
  ASSERT_EQ(reader.channels().size(), 2u);
  EXPECT_EQ(reader.channels().at(channels_[0]).metadata.at("writer_guid"), "01.02");
  ASSERT_EQ(reader.metadata().size(), 1u);
  EXPECT_EQ(reader.metadata()[0].values.at("mission_id"), "m1");
  EXPECT_EQ(reader.schemas().begin()->second.encoding, "omgidl");
  std::vector<std::uint32_t> want(1000);
  for (std::uint32_t i = 0; i < 1000; ++i) want[i] = i;
  EXPECT_EQ(Sequences(reader), want);
  reader.ForEachMessage([&](const MessageView& m, const Position&) {
    EXPECT_EQ(m.channel_id, channels_[m.sequence % 2]);
    EXPECT_EQ(m.log_time_ns, 1000u + m.sequence);
    EXPECT_EQ(m.publish_time_ns, 500u + m.sequence);
    return true;
  });
}

TEST_F(McapTest, UncompressedChunksReadTheSame) {
  const auto path = dir_ / "plain.mcap";
  {
    Writer writer(path, WriterOptions{.chunk_size_bytes = 256, .zstd_level = 0});
    const auto ch = writer.AddChannel(0, "rt/x", "cdr", {});
    for (int i = 0; i < 50; ++i) {
      const auto p = Payload(i);
      writer.Write({.channel_id = ch, .sequence = static_cast<std::uint32_t>(i), .data = p});
    }
    writer.Close();
  }
  const auto bytes = Read(path);
  Reader reader(bytes, "plain.mcap");
  EXPECT_EQ(reader.chunks().front().compression, "");
  EXPECT_EQ(Sequences(reader).size(), 50u);
}

TEST_F(McapTest, SeekingByPositionAndTimeSkipsEarlierChunks) {
  const auto bytes = Read(WriteFile(1000, 512));
  Reader reader(bytes, "test.mcap");
  Position middle;
  reader.ForEachMessage([&](const MessageView& m, const Position& p) {
    middle = p;
    return m.sequence < 500;
  });
  std::uint32_t first = 0;
  reader.ForEachMessage([&](const MessageView& m, const Position&) { first = m.sequence; return false; },
                        middle);
  EXPECT_EQ(first, 500u);
  std::vector<std::uint32_t> in_time;
  reader.ForEachMessageInTime(1700, 1710, [&](const MessageView& m, const Position&) {
    in_time.push_back(m.sequence);
    return true;
  });
  ASSERT_FALSE(in_time.empty());
  EXPECT_LE(in_time.front(), 700u);
  EXPECT_GE(in_time.back(), 710u);
  EXPECT_LT(in_time.size(), 1000u);
}

TEST_F(McapTest, AKilledRecordingReadsToItsLastCompleteChunk) {
  const auto path = WriteFile(1000, 512, /*close=*/false);
  auto bytes = Read(path);
  {
    Reader reader(bytes, "cut.mcap");
    EXPECT_FALSE(reader.complete());
    EXPECT_EQ(reader.damage(), "");
    EXPECT_EQ(Sequences(reader).size(), 1000u);
  }
  // Cut in the middle of the last chunk: the chunks before it are all still there.
  const auto last_chunk = Reader(bytes, "cut.mcap").chunks().back().chunk_start_offset;
  bytes.resize(last_chunk + 30);
  Reader reader(bytes, "cut.mcap");
  EXPECT_FALSE(reader.complete());
  EXPECT_NE(reader.damage().find("offset"), std::string::npos) << reader.damage();
  const auto got = Sequences(reader);
  EXPECT_GT(got.size(), 900u);
  EXPECT_LT(got.size(), 1000u);
  EXPECT_EQ(reader.metadata().size(), 1u);
}

TEST_F(McapTest, AClosedFileCutAnywhereStillReadsItsCompleteChunks) {
  const auto full = Read(WriteFile(300, 256));
  for (std::size_t cut = 8; cut < full.size(); cut += 97) {
    Bytes bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut));
    try {
      Reader reader(bytes, "cut.mcap");
      Sequences(reader);
    } catch (const Error& e) {
      // Only a file too short for its header may be refused outright.
      EXPECT_LT(cut, 64u) << e.what();
    }
  }
}

TEST_F(McapTest, AFlippedBitInAChunkFailsItsCrcNamingTheOffset) {
  auto bytes = Read(WriteFile(200, 100000, /*close=*/true));
  Reader good(bytes, "bad.mcap");
  const auto& chunk = good.chunks().front();
  // The last byte of the compressed records (the chunk's content ends at offset + length).
  bytes[chunk.chunk_start_offset + chunk.chunk_length - 1] ^= 0x10;
  const auto error = ErrorOf(bytes);
  EXPECT_NE(error.find("bad.mcap"), std::string::npos) << error;
  EXPECT_GE(OffsetIn(error), chunk.chunk_start_offset) << error;
  EXPECT_LT(OffsetIn(error), chunk.chunk_start_offset + chunk.chunk_length) << error;
}

TEST_F(McapTest, AWrongMagicIsRefusedNamingWhatWasExpected) {
  auto bytes = Read(WriteFile(10, 512));
  bytes[1] = 'X';
  const auto error = ErrorOf(bytes);
  EXPECT_NE(error.find("bad.mcap: offset 0"), std::string::npos) << error;
  EXPECT_NE(error.find("magic"), std::string::npos) << error;
  EXPECT_NE(ErrorOf(Bytes{1, 2, 3}).find("magic"), std::string::npos);
}

TEST_F(McapTest, ALengthLargerThanTheFileIsAnErrorNotAnAllocation) {
  auto bytes = Read(WriteFile(10, 512, /*close=*/false));
  // The Header record's u64 length is at offset 9; claim 2^60 bytes.
  bytes[8 + 1 + 7] = 0x10;
  const auto error = ErrorOf(bytes);
  EXPECT_NE(error.find("offset"), std::string::npos) << error;
  EXPECT_NE(error.find("bytes"), std::string::npos) << error;
}

TEST_F(McapTest, AnUnknownReservedOpcodeIsAnErrorAndAPrivateOneIsSkipped) {
  auto bytes = Read(WriteFile(10, 512, /*close=*/false));
  const auto header_end = [&] {
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(bytes[9 + i]) << (8 * i);
    return 8 + 9 + len;
  }();
  Bytes reserved = bytes;
  reserved[header_end] = 0x42;
  const auto error = ErrorOf(reserved);
  EXPECT_NE(error.find("0x42"), std::string::npos) << error;
  EXPECT_EQ(OffsetIn(error), header_end) << error;

  // A private record (opcode >= 0x80) after the header is skipped by every reader.
  Bytes with_private(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(header_end));
  const Bytes record{0x90, 3, 0, 0, 0, 0, 0, 0, 0, 'a', 'b', 'c'};
  with_private.insert(with_private.end(), record.begin(), record.end());
  with_private.insert(with_private.end(), bytes.begin() + static_cast<std::ptrdiff_t>(header_end), bytes.end());
  Reader reader(with_private, "private.mcap");
  EXPECT_EQ(Sequences(reader).size(), 10u);
}

TEST_F(McapTest, ADamagedSummaryIsRefusedAndNamed) {
  auto bytes = Read(WriteFile(100, 512));
  // The footer's summary CRC is the 4 bytes before the closing magic.
  bytes[bytes.size() - 9] ^= 0xff;
  const auto error = ErrorOf(bytes);
  EXPECT_NE(error.find("bad.mcap"), std::string::npos) << error;
  EXPECT_NE(error.find("CRC"), std::string::npos) << error;
}

TEST_F(McapTest, AWriterOnAFullDiskCountsWhatItLostAndLeavesAReadableFile) {
  // A file-size limit stands in for a full disk: past it write() fails (EFBIG, SIGXFSZ ignored).
  const auto path = dir_ / "full.mcap";
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  std::uint64_t lost = 0;
  std::uint64_t written = 0;
  {
    Writer writer(path, WriterOptions{.chunk_size_bytes = 256, .zstd_level = 0});
    const auto ch = writer.AddChannel(0, "rt/x", "cdr", {});
    rlimit limit = old;
    limit.rlim_cur = writer.bytes_written() + 2000;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
    int failures = 0;
    for (int i = 0; i < 200; ++i) {
      const auto p = Payload(i);
      try {
        writer.Write({.channel_id = ch, .sequence = static_cast<std::uint32_t>(i), .data = p});
      } catch (const Error&) {
        ++failures;
      }
    }
    EXPECT_GT(failures, 0);
    lost = writer.messages_lost() + writer.messages_pending();
    written = writer.messages_written();
    EXPECT_THROW(writer.Close(), Error);
  }
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &old), 0);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_GT(written, 0u);
  EXPECT_EQ(written + lost, 200u);
  const auto bytes = Read(path);
  EXPECT_LE(bytes.size(), fs::file_size(path));
  Reader reader(bytes, "full.mcap");
  EXPECT_FALSE(reader.complete());
  EXPECT_EQ(reader.damage(), "") << "the file ends at a record boundary";
  EXPECT_EQ(Sequences(reader).size(), written);
}

TEST_F(McapTest, AWriterThatCannotWriteItsHeaderThrows) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  EXPECT_THROW(Writer("/dev/full", WriterOptions{}), Error);
}

TEST_F(McapTest, BadOptionsAndUnknownIdsAreRefused) {
  EXPECT_THROW(Writer(dir_ / "x.mcap", WriterOptions{.chunk_size_bytes = 0}), Error);
  EXPECT_THROW(Writer(dir_ / "x.mcap", WriterOptions{.zstd_level = 99}), Error);
  EXPECT_THROW(Writer(dir_ / "no-such-dir" / "x.mcap", WriterOptions{}), Error);
  Writer writer(dir_ / "x.mcap", WriterOptions{});
  EXPECT_THROW(writer.AddChannel(7, "rt/x", "cdr", {}), Error);
  const Bytes p{1};
  EXPECT_THROW(writer.Write({.channel_id = 3, .data = p}), Error);
}

}  // namespace
}  // namespace swarmtwin::mcap
