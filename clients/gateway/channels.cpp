#include "clients/gateway/channels.hpp"

#include "services/common/error.hpp"
#include "services/common/reject_reason.hpp"

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;

json Integer(double min = 0.0) { return {{"type", "integer"}, {"minimum", min}}; }
json Number() { return {{"type", "number"}}; }
json Fraction() { return {{"type", "number"}, {"minimum", 0.0}, {"maximum", 1.0}}; }
json NumberOrNull() { return {{"type", {"number", "null"}}}; }
json Vector(int n) {
  return {{"type", "array"}, {"items", Number()}, {"minItems", n}, {"maxItems", n}};
}
const std::vector<std::string> kStates{"RW", "PSO", "DW", "CA", "NICHE", "PAUSED", "DONE"};

json PerState(const json& value) {
  json properties = json::object();
  for (const auto& s : kStates) properties[s] = value;
  return {{"type", "object"}, {"properties", properties}, {"required", kStates},
          {"additionalProperties", false}};
}

json PerReason() {
  json properties = json::object();
  std::vector<std::string> names;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    names.emplace_back(ToString(static_cast<RejectReason>(i)));
    properties[names.back()] = Integer();
  }
  return {{"type", "object"}, {"properties", properties}, {"required", names},
          {"additionalProperties", false}};
}

json Strict(const std::string& title, json properties) {
  std::vector<std::string> required;
  for (const auto& [key, value] : properties.items()) required.push_back(key);
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", title},
          {"type", "object"},
          {"properties", std::move(properties)},
          {"required", required},
          {"additionalProperties", false}};
}

json StatusSchema() {
  return Strict("swarmtwin.MissionStatus",
                {{"mission_id", Integer()},
                 {"shard_count", Integer(1.0)},
                 {"shards_missing", {{"type", "array"}, {"items", Integer()}}},
                 {"shards_silent", {{"type", "array"}, {"items", Integer()}}},
                 {"phase", {{"type", "string"}, {"enum", {"PENDING", "RUNNING", "PAUSED", "COMPLETE", "ABORTED"}}}},
                 {"coverage_fraction", Fraction()},
                 {"mean_certainty", Fraction()},
                 {"covered_cells", Integer()},
                 {"total_cells", Integer()},
                 {"covered_area_m2", Number()},
                 {"total_area_m2", Number()},
                 {"coverage_threshold", Fraction()},
                 {"sources_confirmed", Integer()},
                 {"robots_alive", Integer()},
                 {"robots_lost", Integer()},
                 {"robots_by_state", PerState(Integer())},
                 {"elapsed_s", Number()},
                 {"time_complete_s", NumberOrNull()},
                 {"samples_accepted", Integer()},
                 {"samples_duplicate", Integer()},
                 {"samples_rejected", Integer()},
                 {"sample_gaps", Integer()},
                 {"checkpoint_failures", Integer()},
                 {"persistence_error", {{"type", "string"}}},
                 {"states_accepted", Integer()},
                 {"states_rejected", Integer()},
                 {"reports_accepted", Integer()},
                 {"reports_rejected", Integer()},
                 {"robot_restarts", Integer()},
                 {"records_old_incarnation", Integer()},
                 {"dds_samples_lost", Integer()},
                 {"dds_samples_rejected", Integer()},
                 {"dds_incompatible_writers", Integer()},
                 {"rejected_by_reason", PerReason()}});
}

json RobotSchema() {
  return Strict("swarmtwin.RobotState",
                {{"robot_id", Integer()},
                 {"mission_id", Integer()},
                 {"seq", Integer()},
                 {"mission_time_s", Number()},
                 {"uv", Vector(2)},
                 {"p_W", Vector(3)},
                 {"heading_rad", Number()},
                 {"state", {{"type", "string"}, {"enum", kStates}}},
                 {"niche_partner", {{"type", {"integer", "null"}}}},
                 {"seconds_in_state", PerState(Number())},
                 {"samples_sent", Integer()},
                 {"lost", {{"type", "boolean"}}}});
}

// Every robot's latest state in one message: the page's own robots channel, paced by the gateway
// (GatewayOptions::robot_states_period) so that a screen gets a few frames a second, not one per
// robot state.
json RobotStatesSchema() {
  json robot = RobotSchema();
  robot.erase("$schema");
  return Strict("swarmtwin.RobotStates",
                {{"robots", {{"type", "array"}, {"items", robot}}},
                 {"seen_unix_ms", {{"type", "array"}, {"items", Integer()}}}});
}

json SourceSchema() {
  return Strict("swarmtwin.ConfirmedSource",
                {{"source_id", Integer()},
                 {"mission_id", Integer()},
                 {"uv", Vector(2)},
                 {"p_W", Vector(3)},
                 {"uncertainty_m", Number()},
                 {"peak_mps2", Number()},
                 {"confirmed_by", {{"type", "array"}, {"items", Integer()}}},
                 {"time_found_s", Number()},
                 {"error_m", NumberOrNull()}});
}

json TileSchema() {
  return Strict("swarmtwin.CoverageTile",
                {{"tile_id", Integer()},
                 {"mission_id", Integer()},
                 {"tile_u", Integer()},
                 {"tile_v", Integer()},
                 {"cells_u", Integer(1)},
                 {"cells_v", Integer(1)},
                 {"cell_m", {{"type", "number"}, {"exclusiveMinimum", 0.0}}},
                 {"version", Integer()},
                 {"certainty",
                  {{"type", "array"},
                   {"items", {{"type", "integer"}, {"minimum", 0}, {"maximum", 255}}},
                   {"maxItems", 65536}}}});
}
}  // namespace

const std::vector<Channel>& Channels() {
  static const std::vector<Channel> channels{
      {ChannelId::kStatus, "swarmtwin/twin/status", "swarmtwin.MissionStatus", StatusSchema(), FrameClass::kStatus},
      {ChannelId::kRobots, "swarmtwin/robot/state", "swarmtwin.RobotState", RobotSchema(), FrameClass::kRobot},
      {ChannelId::kSources, "swarmtwin/twin/source", "swarmtwin.ConfirmedSource", SourceSchema(), FrameClass::kSource},
      {ChannelId::kTiles, "swarmtwin/twin/coverage_tile", "swarmtwin.CoverageTile", TileSchema(), FrameClass::kTile},
      {ChannelId::kRobotStates, "swarmtwin/robot/states", "swarmtwin.RobotStates", RobotStatesSchema(),
       FrameClass::kRobot},
  };
  return channels;
}

std::optional<Channel> FindChannel(std::uint32_t id) {
  for (const auto& c : Channels()) {
    if (static_cast<std::uint32_t>(c.id) == id) return c;
  }
  return std::nullopt;
}

const std::vector<CommandService>& CommandServices() {
  static const std::vector<CommandService> services{{1, "/swarmtwin/mission/pause", "pause"},
                                                    {2, "/swarmtwin/mission/resume", "resume"},
                                                    {3, "/swarmtwin/mission/abort", "abort"}};
  return services;
}

json AdvertiseServicesMessage() {
  const json request_schema{
      {"type", "object"},
      {"properties",
       {{"token", {{"type", "string"}, {"description", "the gateway's operator token"}}}}},
      {"required", {"token"}}};
  const json response_schema{
      {"type", "object"},
      {"properties",
       {{"command", {{"type", "string"}}},
        {"phase", {{"type", "string"}, {"description", "the mission's phase after the command"}}}}}};
  json services = json::array();
  for (const auto& s : CommandServices()) {
    services.push_back({{"id", s.id},
                        {"name", s.name},
                        {"type", "swarmtwin.MissionCommand"},
                        {"request", {{"encoding", "json"}, {"schemaName", "swarmtwin.MissionCommandRequest"},
                                     {"schemaEncoding", "jsonschema"}, {"schema", request_schema.dump()}}},
                        {"response", {{"encoding", "json"}, {"schemaName", "swarmtwin.MissionCommandResponse"},
                                      {"schemaEncoding", "jsonschema"}, {"schema", response_schema.dump()}}}});
  }
  return {{"op", "advertiseServices"}, {"services", services}};
}

json ServerInfoMessage(const std::string& name, const std::string& session_id,
                       const std::vector<std::string>& capabilities,
                       std::optional<std::pair<std::uint64_t, std::uint64_t>> data_range) {
  json info{{"op", "serverInfo"},
            {"name", name},
            {"capabilities", capabilities},
            {"supportedEncodings", std::find(capabilities.begin(), capabilities.end(), "services") != capabilities.end()
                                       ? json::array({"json"})
                                       : json::array()},
            {"metadata", {{"server", "swarmtwin-gateway"}}},
            {"sessionId", session_id}};
  if (data_range) {
    // {sec, nsec}, as the Foxglove SDK writes them (a u64 of ns does not survive a JSON double).
    const auto stamp = [](std::uint64_t ns) {
      return json{{"sec", static_cast<std::uint32_t>(ns / 1'000'000'000ull)},
                  {"nsec", static_cast<std::uint32_t>(ns % 1'000'000'000ull)}};
    };
    info["dataStartTime"] = stamp(data_range->first);
    info["dataEndTime"] = stamp(data_range->second);
  }
  return info;
}

std::vector<Channel> FoxgloveChannels(const json& schemas) {
  for (const char* name : {"SceneUpdate", "Grid"}) {
    if (!schemas.is_object() || !schemas.contains(name) || !schemas[name].is_object()) {
      throw Error(ErrorCode::kInvalidArgument,
                  std::string("FoxgloveChannels: no JSON Schema for foxglove.") + name +
                      "; expected {\"SceneUpdate\": {...}, \"Grid\": {...}} from @foxglove/schemas");
    }
  }
  return {{ChannelId::kScene, "swarmtwin/scene", "foxglove.SceneUpdate", schemas["SceneUpdate"], FrameClass::kTile},
          {ChannelId::kGrid, "swarmtwin/coverage_grid", "foxglove.Grid", schemas["Grid"], FrameClass::kTile}};
}

json AdvertiseMessage(const std::vector<Channel>& list) {
  json channels = json::array();
  for (const auto& c : list) {
    channels.push_back({{"id", static_cast<std::uint32_t>(c.id)},
                        {"topic", c.topic},
                        {"encoding", "json"},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema.dump()},
                        {"schemaEncoding", "jsonschema"}});
  }
  return {{"op", "advertise"}, {"channels", channels}};
}

json StatusMessage(int level, const std::string& message) {
  return {{"op", "status"}, {"level", level}, {"message", message}};
}

json ToJson(const TileData& t) {
  return {{"tile_id", t.tile_id}, {"mission_id", t.mission_id}, {"tile_u", t.tile_u},
          {"tile_v", t.tile_v},   {"cells_u", t.cells_u},       {"cells_v", t.cells_v},
          {"cell_m", t.cell_m},   {"version", t.version},       {"certainty", t.certainty}};
}

}  // namespace swarmtwin::gateway
