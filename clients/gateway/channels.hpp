#pragma once
/// The gateway's Foxglove WebSocket channels: one per twin topic, JSON-encoded, each with a JSON
/// Schema (draft 2020-12 subset: type, properties, required, additionalProperties, items, enum,
/// minimum, maximum) that every message on it satisfies. The message shapes are the CLI's
/// `--json` shapes (clients/cli/wire_json.hpp) so that a script, the page and Foxglove Studio all
/// read the same fields. Pure: no DDS.

#include "clients/gateway/send_queue.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarmtwin::gateway {

enum class ChannelId : std::uint32_t {
  kStatus = 1,   ///< swarmtwin/twin/status: one message per status
  kRobots = 2,   ///< swarmtwin/robot/state: one message per robot state
  kSources = 3,  ///< swarmtwin/twin/source: one message per confirmed source
  kTiles = 4,    ///< swarmtwin/twin/coverage_tile: one message per changed tile
  kScene = 5,    ///< swarmtwin/scene: foxglove.SceneUpdate (tiles, robots, sources as entities)
  kGrid = 6,     ///< swarmtwin/coverage_grid: foxglove.Grid of the whole raster
  kRobotStates = 7,  ///< swarmtwin/robot/states: every robot's latest state in one message, paced
};

struct Channel {
  ChannelId id;
  std::string topic;        ///< the DDS topic it mirrors
  std::string schema_name;  ///< "swarmtwin.MissionStatus", ...
  nlohmann::json schema;    ///< JSON Schema of one message
  FrameClass frame_class;
};

/// The five swarmtwin channels (status, robot state, source, tile, all robots' states), in the
/// order of ChannelId.
const std::vector<Channel>& Channels();
/// The two channels for Foxglove's 3D and grid panels, with the JSON Schemas of @foxglove/schemas
/// (schemas: {"SceneUpdate": {...}, "Grid": {...}}, exported from the npm package at install time).
/// @throws swarmtwin::Error (kInvalidArgument) naming the missing schema.
std::vector<Channel> FoxgloveChannels(const nlohmann::json& schemas);
/// The channel with that id, or std::nullopt.
std::optional<Channel> FindChannel(std::uint32_t id);

/// The protocol's "serverInfo" message with these optional capabilities ("time",
/// "playbackControl", "services": then supportedEncodings ["json"]); with `data_range` (log time
/// ns) also dataStartTime and dataEndTime.
nlohmann::json ServerInfoMessage(const std::string& name, const std::string& session_id,
                                 const std::vector<std::string>& capabilities = {},
                                 std::optional<std::pair<std::uint64_t, std::uint64_t>> data_range = std::nullopt);
/// The protocol's "advertise" message for these channels (schemaEncoding "jsonschema").
nlohmann::json AdvertiseMessage(const std::vector<Channel>& channels = Channels());
/// The mission commands as Foxglove services (the protocol's "services" capability): pause,
/// resume and abort, JSON request {"token": operator token} and JSON response {"command", "phase"}.
struct CommandService {
  std::uint32_t id;
  std::string name;     ///< "/swarmtwin/mission/pause", ...
  std::string command;  ///< "pause", ...
};
const std::vector<CommandService>& CommandServices();
/// The protocol's "advertiseServices" message for CommandServices (schemas in JSON Schema).
nlohmann::json AdvertiseServicesMessage();
/// The protocol's "status" message; level 0 info, 1 warning, 2 error.
nlohmann::json StatusMessage(int level, const std::string& message);

/// The JSON form of one coverage tile: ids, layout, version and the quantized certainties.
struct TileData {
  std::uint32_t tile_id{0};
  std::uint32_t mission_id{0};
  std::uint16_t tile_u{0};
  std::uint16_t tile_v{0};
  std::uint16_t cells_u{0};
  std::uint16_t cells_v{0};
  double cell_m{0.0};
  std::uint64_t version{0};
  std::vector<std::uint8_t> certainty;  ///< 0..250 = certainty × 250, 255 = no inspectable cell
};
nlohmann::json ToJson(const TileData& tile);

}  // namespace swarmtwin::gateway
