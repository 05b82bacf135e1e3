#pragma once
/// A swarmtwin recording opened for reading (clients/recorder writes them): the MCAP file,
/// checked against this build's wire contract, with each channel resolved to its topic and its
/// writer's incarnation, and the messages visited in file order under the recording's mission
/// clock (services/history/recorded.hpp). Replay (clients/cli) and the model's history
/// (twin/history) both read through it.
///
/// Checks when opened (each failure is swarmtwin::Error kInvalidArgument naming the file and
/// what was expected): every channel's topic is a swarmtwin topic, its schema is that topic's
/// type by name with encoding "omgidl" and this build's IDL text (else the first line that
/// differs is named), its message encoding is "cdr", its writer_guid parses. Thread-compatible.

#include "services/dds/qos.hpp"
#include "services/history/recorded.hpp"
#include "services/mcap/reader.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

namespace swarmtwin::history {

struct ChannelInfo {
  dds::TopicId topic{};
  std::string writer_guid;       ///< as recorded, e.g. "01.0f.…|0.0.1.3"
  std::uint64_t incarnation{0};  ///< dds::IncarnationOfPrefix of the GUID's prefix: the live twin's
};

/// One recorded message as RecordingFile hands it out (valid during the visit only).
struct Recorded {
  const ChannelInfo* channel{nullptr};
  const mcap::MessageView* message{nullptr};
  /// The message decoded if its topic is one Decode decodes (monostate also for bytes that do
  /// not decode: `undecodable` then says so).
  const DecodedMessage* decoded{nullptr};
  bool undecodable{false};
  /// The recording's mission clock at this message (s): its own mission time if it carries
  /// one, else that of the latest robot-side message before it (0 before any).
  double mission_time_s{0};
  mcap::Position position;
};

class RecordingFile {
 public:
  /// @throws swarmtwin::Error (kNotFound) if the file cannot be opened, (kInvalidArgument) for a
  /// malformed file (mcap::Reader) or one that fails the checks above.
  explicit RecordingFile(const std::filesystem::path& path);

  const mcap::Reader& reader() const { return reader_; }
  const std::filesystem::path& path() const { return file_.path(); }
  /// The value of key in the first "swarmtwin" metadata record ("" if absent).
  std::string Header(const std::string& key) const;

  using Visitor = std::function<bool(const Recorded&)>;
  /// Visits the messages from `first` on, in file order, until the visitor returns false.
  /// `clock_s` is the mission clock at `first` (0 for the file's start).
  /// @throws swarmtwin::Error (kInvalidArgument) for a damaged chunk.
  void ForEach(const Visitor& visit, mcap::Position first = {}, double clock_s = 0) const;

 private:
  mcap::File file_;
  mcap::Reader reader_;
  std::map<std::uint16_t, ChannelInfo> channels_;
};

}  // namespace swarmtwin::history
