#include "services/history/recording_file.hpp"

#include "services/common/error.hpp"
#include "services/dds/endpoint.hpp"
#include "services/dds/raw_endpoint.hpp"

#include "idl/idl_text.hpp"

#include <array>
#include <string_view>

namespace swarmtwin::history {

namespace {

/// The GUID prefix of "01.0f.…(12 octets)|entity".
std::optional<std::array<std::uint8_t, 12>> PrefixOf(std::string_view guid) {
  std::array<std::uint8_t, 12> prefix{};
  std::size_t at = 0;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (i > 0) {
      if (at >= guid.size() || guid[at] != '.') return std::nullopt;
      ++at;
    }
    unsigned value = 0;
    for (int k = 0; k < 2; ++k, ++at) {
      if (at >= guid.size()) return std::nullopt;
      const char c = guid[at];
      const int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
      if (digit < 0) return std::nullopt;
      value = value * 16 + static_cast<unsigned>(digit);
    }
    prefix[i] = static_cast<std::uint8_t>(value);
  }
  if (at >= guid.size() || guid[at] != '|') return std::nullopt;
  return prefix;
}

/// "" if the texts are equal, else "line N: 'recorded' here 'this build'".
std::string FirstDifference(std::string_view recorded, std::string_view ours) {
  std::size_t line = 1;
  std::size_t start = 0;
  for (std::size_t i = 0;; ++i) {
    const bool end_a = i >= recorded.size();
    const bool end_b = i >= ours.size();
    if (end_a && end_b) return "";
    if (end_a || end_b || recorded[i] != ours[i]) {
      const auto line_of = [&](std::string_view text) {
        if (start >= text.size()) return std::string("(end of text)");
        return std::string(text.substr(start, text.find('\n', start) - start));
      };
      return "line " + std::to_string(line) + ": '" + line_of(recorded) + "', this build's '" + line_of(ours) + "'";
    }
    if (recorded[i] == '\n') {
      ++line;
      start = i + 1;
    }
  }
}

}  // namespace

RecordingFile::RecordingFile(const std::filesystem::path& path)
    : file_(path), reader_(file_.bytes(), path.string()) {
  const std::string name = path.string();
  for (const auto& [id, channel] : reader_.channels()) {
    const std::string label = name + ": channel " + std::to_string(id) + " (" + channel.topic + ")";
    const auto topic = dds::TopicOfName(channel.topic);
    if (!topic) ThrowInvalidArgument(label + ": not a swarmtwin topic (idl/README.md lists them)");
    if (channel.message_encoding != "cdr") {
      ThrowInvalidArgument(label + ": message encoding '" + channel.message_encoding + "', expected 'cdr'");
    }
    const auto schema = reader_.schemas().find(channel.schema_id);
    if (schema == reader_.schemas().end()) {
      ThrowInvalidArgument(label + ": schema " + std::to_string(channel.schema_id) + " is not in the file");
    }
    const auto& s = schema->second;
    if (s.name != dds::TypeNameOf(*topic) || s.encoding != "omgidl") {
      ThrowInvalidArgument(label + ": schema '" + s.name + "' (" + s.encoding + "), expected '" +
                           dds::TypeNameOf(*topic) + "' (omgidl)");
    }
    const std::string_view text(reinterpret_cast<const char*>(s.data.data()), s.data.size());
    if (const auto diff = FirstDifference(text, idl::kIdlText); !diff.empty()) {
      ThrowInvalidArgument(name + ": schema " + std::to_string(s.id) + " (" + s.name +
                           ") was recorded with another wire contract than this build's (idl sha256 " +
                           idl::kIdlSha256 + "); first difference at " + diff);
    }
    const auto guid = channel.metadata.find("writer_guid");
    const auto prefix = guid == channel.metadata.end() ? std::nullopt : PrefixOf(guid->second);
    if (!prefix) {
      ThrowInvalidArgument(label + ": metadata writer_guid '" +
                           (guid == channel.metadata.end() ? std::string("(missing)") : guid->second) +
                           "', expected 12 dot-separated hex octets, '|', the entity id");
    }
    channels_[id] = ChannelInfo{*topic, guid->second, dds::IncarnationOfPrefix(*prefix)};
  }
}

std::string RecordingFile::Header(const std::string& key) const {
  for (const auto& m : reader_.metadata()) {
    if (m.name != "swarmtwin") continue;
    const auto it = m.values.find(key);
    return it == m.values.end() ? "" : it->second;
  }
  return "";
}

void RecordingFile::ForEach(const Visitor& visit, mcap::Position first, double clock_s) const {
  DecodedMessage decoded;
  reader_.ForEachMessage(
      [&](const mcap::MessageView& message, const mcap::Position& position) {
        const ChannelInfo& channel = channels_.at(message.channel_id);
        decoded = Decode(channel.topic, message.data);
        const bool undecodable = Decodes(channel.topic) && std::holds_alternative<std::monostate>(decoded);
        if (const auto t = MissionTimeOf(decoded); t && *t > clock_s) clock_s = *t;
        return visit(Recorded{&channel, &message, &decoded, undecodable, clock_s, position});
      },
      first);
}

}  // namespace swarmtwin::history
