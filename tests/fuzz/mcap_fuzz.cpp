// Fuzz harness: the MCAP reader (services/mcap, mcap::Reader) on arbitrary bytes, as replay and
// time travel meet a recording: open it (summary or scan), then visit every message.
// Input: the file. Anything wrong must be a swarmtwin::Error naming the file and a byte offset;
// what the reader accepts must be consistent: every chunk lies inside the input and under the
// size bound, every message inside its chunk and on a defined channel, positions grow.
#include "services/mcap/reader.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace {
constexpr std::string_view kHarness = "mcap";

void DemandOffset(const swarmtwin::Error& e) {
  swarmtwin::fuzz::DemandReason(kHarness, e);
  const std::string what = e.what();
  swarmtwin::fuzz::Demand(kHarness, what.rfind("fuzz.mcap: ", 0) == 0, "an error that does not name the file: " + what);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace swarmtwin;
  const std::span<const std::uint8_t> bytes(data, size);
  std::optional<mcap::Reader> reader;
  try {
    reader.emplace(bytes, "fuzz.mcap");
  } catch (const Error& e) {
    DemandOffset(e);
    return 0;
  }
  fuzz::Demand(kHarness, reader->readable_bytes() <= size, "readable bytes beyond the input");
  fuzz::Demand(kHarness, reader->complete() || reader->damage().empty() || reader->damage().find("offset") != std::string::npos,
               "a scan that stopped without naming where: " + reader->damage());
  for (const auto& chunk : reader->chunks()) {
    fuzz::Demand(kHarness, chunk.chunk_start_offset + chunk.chunk_length <= size, "a chunk beyond the input");
    fuzz::Demand(kHarness, chunk.uncompressed_size <= mcap::kMaxChunkBytes, "a chunk above the size bound");
  }
  std::uint64_t messages = 0;
  mcap::Position last;
  try {
    reader->ForEachMessage([&](const mcap::MessageView& m, const mcap::Position& p) {
      fuzz::Demand(kHarness, reader->channels().contains(m.channel_id), "a message on an undefined channel");
      fuzz::Demand(kHarness, messages == 0 || last < p, "message positions that do not grow");
      fuzz::Demand(kHarness, p.chunk < reader->chunks().size() &&
                                 p.offset + m.data.size() <= reader->chunks()[p.chunk].uncompressed_size,
                   "a message outside its chunk");
      last = p;
      ++messages;
      return true;
    });
  } catch (const Error& e) {
    DemandOffset(e);
    return 0;
  }
  return 0;
}
