#include "clients/recorder/recording.hpp"

#include "services/common/error.hpp"

#include <cstdio>

namespace swarmtwin::recorder {

namespace {
constexpr std::uint64_t kNsPerS = 1'000'000'000ull;
// After a file could not be opened (a full disk), the next try waits this long (receive time).
constexpr std::uint64_t kReopenIntervalNs = kNsPerS;
}  // namespace

Recording::Recording(RecordingOptions options) : options_(std::move(options)) {
  if (options_.path.empty()) ThrowInvalidArgument("recording: the output path is empty");
  Open(0);
  if (!writer_) throw Error(ErrorCode::kNotFound, last_error_);
}

Recording::~Recording() {
  try {
    Close("recorder stopped");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-recorder: closing %s failed: %s\n",
                 files_.empty() ? "" : files_.back().c_str(), e.what());
  }
}

void Recording::Open(std::uint64_t now_ns) {
  std::filesystem::path path = options_.path;
  if (!files_.empty()) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "-%03zu", files_.size());
    path = options_.path.parent_path() /
           (options_.path.stem().string() + suffix + options_.path.extension().string());
  }
  file_started_ns_ = now_ns;
  schemas_.clear();
  channels_.clear();
  try {
    writer_ = std::make_unique<mcap::Writer>(
        path, mcap::WriterOptions{.chunk_size_bytes = options_.chunk_bytes,
                                  .zstd_level = options_.zstd_level,
                                  .profile = "",
                                  .library = "swarmtwin-recorder"});
    files_.push_back(path);
    mcap::KeyValues header = options_.header;
    header["part"] = std::to_string(files_.size() - 1);
    header["started_at_ns"] = std::to_string(now_ns);
    writer_->AddMetadata({"swarmtwin", header});
  } catch (const Error& e) {
    if (writer_) {  // the header metadata failed: keep the file, it is a valid prefix
      Failed(e.what());
      return;
    }
    Failed(std::string("cannot open ") + path.string() + ": " + e.what());
  }
}

void Recording::Failed(const std::string& what) {
  if (last_error_.empty()) std::fprintf(stderr, "swarmtwin-recorder: %s\n", what.c_str());
  last_error_ = what;
}

std::uint16_t Recording::ChannelFor(const Received& sample) {
  const auto key = std::make_pair(std::string(sample.topic), std::string(sample.writer_guid));
  if (const auto it = channels_.find(key); it != channels_.end()) return it->second;
  std::uint16_t schema = 0;
  if (const auto it = schemas_.find(std::string(sample.type_name)); it != schemas_.end()) {
    schema = it->second;
  } else {
    const auto& text = options_.idl_text;
    schema = writer_->AddSchema(std::string(sample.type_name), "omgidl",
                                {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
    schemas_.emplace(sample.type_name, schema);
  }
  const auto id = writer_->AddChannel(
      schema, key.first, "cdr", {{"topic", key.first}, {"writer_guid", key.second}});
  channels_.emplace(key, id);
  return id;
}

void Recording::Record(const Received& sample) {
  const std::uint64_t now = sample.receive_time_ns;
  if (!writer_) {
    if (now < file_started_ns_ + kReopenIntervalNs) {
      ++lost_;
      return;
    }
    Open(now);
    if (!writer_) {
      ++lost_;
      return;
    }
  }
  if (file_started_ns_ == 0) file_started_ns_ = now;
  const bool too_big = options_.max_bytes > 0 && writer_->bytes_written() >= options_.max_bytes;
  const bool too_old = options_.max_duration.count() > 0 &&
                       now >= file_started_ns_ + static_cast<std::uint64_t>(options_.max_duration.count()) * kNsPerS;
  if (too_big || too_old) {
    CloseFile(too_big ? "rotated: max bytes" : "rotated: max duration");
    Open(now);
    if (!writer_) {
      ++lost_;
      return;
    }
  }
  const auto written = writer_->messages_written();
  const auto writer_lost = writer_->messages_lost();
  try {
    const auto channel = ChannelFor(sample);
    writer_->Write({.channel_id = channel,
                    .sequence = static_cast<std::uint32_t>(sample.sequence),
                    .log_time_ns = now,
                    .publish_time_ns = sample.source_time_ns,
                    .data = sample.cdr});
  } catch (const Error& e) {
    // A chunk that could not be written is in the writer's own count (this message with it); a
    // schema or channel record that could not be written loses only this message.
    if (writer_->messages_lost() == writer_lost) ++lost_;
    Failed(e.what());
    return;
  }
  if (!last_error_.empty() && writer_->messages_written() > written) {
    std::fprintf(stderr, "swarmtwin-recorder: writing again after: %s (%llu messages lost so far)\n",
                 last_error_.c_str(), static_cast<unsigned long long>(counts().lost));
    last_error_.clear();
  }
}

void Recording::Flush() {
  if (!writer_) return;
  try {
    writer_->Flush();
  } catch (const Error& e) {
    Failed(e.what());
  }
}

void Recording::CloseFile(const std::string& reason) {
  if (!writer_) return;
  try {
    const auto c = counts();
    writer_->AddMetadata({"recording", {{"reason", reason},
                                        {"messages", std::to_string(writer_->messages_written())},
                                        {"lost_total", std::to_string(c.lost)}}});
    writer_->Close();
  } catch (const Error& e) {
    Failed(e.what());
  }
  closed_messages_ += writer_->messages_written();
  closed_bytes_ += writer_->bytes_written();
  closed_writer_lost_ += writer_->messages_lost() + writer_->messages_pending();
  writer_.reset();
}

void Recording::Close(const std::string& reason) { CloseFile(reason); }

RecordingCounts Recording::counts() const {
  RecordingCounts c{closed_messages_, lost_ + closed_writer_lost_, files_.size(), closed_bytes_};
  if (writer_) {
    c.messages += writer_->messages_written();
    c.lost += writer_->messages_lost();
    c.bytes += writer_->bytes_written();
  }
  return c;
}

}  // namespace swarmtwin::recorder
