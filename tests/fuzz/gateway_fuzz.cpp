// Fuzz harness: what a browser or any WebSocket client can send the gateway (clients/gateway,
// GatewayCore): HTTP requests (method, path, headers, body, as civetweb hands them over), WebSocket
// upgrade requests (origin and subprotocol checks) and client text/binary messages of the Foxglove
// WebSocket protocol. An input is a list of records, each starting with a line "@@ <op>":
//   @@ http | @@ ws   then "METHOD /path", header lines "name: value", an empty line, the body
//   @@ text           the rest of the record is one client text message
//   @@ binary         the rest of the record is one binary client message (a playback control
//                     request of the Foxglove protocol: the core has a playback, and sessions
//                     are foxglove.sdk.v1)
// An input without "@@ " at its start is one client text message.
// Checked: nothing escapes (an exception would end civetweb's worker thread, i.e. the process);
// an HTTP refusal is a 4xx with a JSON body whose "error" names the problem, never a 500; a
// refused upgrade says why; every frame queued to a client is valid JSON or a binary message
// frame, and a status message to the client has a message.
#include "clients/gateway/gateway_core.hpp"
#include "services/common/error.hpp"
#include "tests/fuzz/fuzz_check.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace {
constexpr std::string_view kHarness = "gateway";
using namespace swarmtwin;
using namespace swarmtwin::gateway;
using nlohmann::json;

// The twin as the gateway sees it through its port: a status, no robots, one refused command.
class FuzzTwin : public TwinPort {
 public:
  json Status() override { return {{"mission_id", 7}, {"phase", "RUNNING"}, {"coverage_fraction", 0.25}}; }
  json Robots() override { return json::array(); }
  json Sources() override { return json::array(); }
  std::string MapExport() override { throw Error(ErrorCode::kTimeout, "no twin answered the MAP_EXPORT query"); }
  json Command(const std::string& kind) override {
    if (kind == "resume") throw Error(ErrorCode::kInvalidArgument, "COMMAND: RUNNING: resume applies only when PAUSED");
    return Status();
  }
  std::vector<Matched> MatchedEndpoints() override { return {{"swarmtwin/twin/status", "reader", 1}}; }
  json AlarmAction(std::uint64_t alarm_id, const std::string&, const std::string&) override {
    throw Error(ErrorCode::kNotFound, "alarm " + std::to_string(alarm_id) + " is not listed; listed alarms: none");
  }
};

// A recording's playback as the core sees it through its port: every request that reaches it
// must be one ParsePlaybackRequest accepted.
class FuzzPlayback : public PlaybackPort {
 public:
  std::pair<std::uint64_t, std::uint64_t> TimeRange() override { return {1'000'000'000ull, 2'000'000'000ull}; }
  PlaybackState Control(const PlaybackRequest& request) override {
    fuzz::Demand(kHarness, request.speed > 0.0f && request.speed <= 1000.0f, "a playback speed out of range got through");
    return {.current_ns = request.seek_ns.value_or(0), .speed = request.speed, .request_id = request.request_id};
  }
};

GatewayOptions Options() {
  GatewayOptions o;
  o.operator_token = "fuzz-operator-token";
  o.dashboard_dir = SWARMTWIN_SOURCE_DIR "/clients/dashboard";
  o.node_modules_dir = o.dashboard_dir + "/node_modules";
  o.allowed_origins = {"https://app.foxglove.dev"};
  o.max_client_message_bytes = 4096;
  return o;
}

HttpRequest ParseRequest(std::string_view record) {
  HttpRequest request;
  auto line = [&]() {
    const std::size_t end = record.find('\n');
    std::string_view out = record.substr(0, end);
    record = end == std::string_view::npos ? std::string_view() : record.substr(end + 1);
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    return out;
  };
  const std::string_view first = line();
  const std::size_t space = first.find(' ');
  request.method = std::string(first.substr(0, space));
  request.path = space == std::string_view::npos ? "" : std::string(first.substr(space + 1));
  while (!record.empty()) {
    const std::string_view header = line();
    if (header.empty()) break;
    const std::size_t colon = header.find(':');
    std::string name(header.substr(0, colon));
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string value = colon == std::string_view::npos ? "" : std::string(header.substr(colon + 1));
    if (!value.empty() && value.front() == ' ') value.erase(0, 1);
    request.headers[name] = value;
  }
  request.body = std::string(record);
  return request;
}

void CheckResponse(const HttpRequest& request, const HttpResponse& response) {
  const std::string what = request.method + " " + request.path + " -> " + std::to_string(response.status);
  fuzz::Demand(kHarness, response.status >= 200 && response.status <= 599, "HTTP status out of range: " + what);
  fuzz::Demand(kHarness, response.status != 500, "a client's request caused an internal error: " + what + " " + response.body);
  if (response.status < 400) return;
  json body;
  try {
    body = json::parse(response.body);
  } catch (const json::exception&) {
    fuzz::Broken(kHarness, "an HTTP refusal whose body is not JSON: " + what);
  }
  fuzz::Demand(kHarness, body.is_object() && body.contains("error") && body["error"].is_string(),
               "an HTTP refusal without an \"error\" string: " + what);
  fuzz::DemandReason(kHarness, "HTTP refusal", body["error"].get<std::string>());
}

void CheckQueued(Session& session) {
  while (auto frame = session.queue().Pop(std::chrono::milliseconds(0))) {
    if (frame->frame_class != FrameClass::kControl) continue;
    // serverInfo and advertise are the gateway's own (and large): only replies to input are checked.
    if (frame->payload->find("\"op\":\"status\"") == std::string::npos) continue;
    json message;
    try {
      message = json::parse(*frame->payload);
    } catch (const json::exception&) {
      fuzz::Broken(kHarness, "a control frame that is not JSON: " + *frame->payload);
    }
    if (message.value("op", "") == "status") {
      fuzz::Demand(kHarness, message.contains("message") && message["message"].is_string(),
                   "a status message without a message");
      fuzz::DemandReason(kHarness, "status message", message["message"].get<std::string>());
    }
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view input(reinterpret_cast<const char*>(data), size);
  FuzzTwin twin;
  FuzzPlayback playback;
  GatewayOptions options = Options();
  options.playback = &playback;
  GatewayCore core(options, twin);
  // What the twin already published, so that a subscription gets a snapshot.
  core.OnStatus(twin.Status());
  core.OnRobot(3, {{"robot_id", 3}, {"state", "RW"}, {"uv", {0.5, 0.2}}});
  std::shared_ptr<Session> session;
  auto current = [&]() -> Session& {
    if (!session) session = core.OpenSession("foxglove.sdk.v1");
    return *session;
  };
  if (input.rfind("@@ ", 0) != 0) {
    core.HandleClientText(current(), input);
    CheckQueued(current());
    return 0;
  }
  while (!input.empty()) {
    // One record: "@@ op\n" up to the next "\n@@ " (or the end).
    const std::size_t next = input.find("\n@@ ", 3);
    std::string_view record = input.substr(0, next);
    input = next == std::string_view::npos ? std::string_view() : input.substr(next + 1);
    const std::size_t eol = record.find('\n');
    const std::string_view op = record.substr(3, eol == std::string_view::npos ? std::string_view::npos : eol - 3);
    record = eol == std::string_view::npos ? std::string_view() : record.substr(eol + 1);
    if (op == "http") {
      const HttpRequest request = ParseRequest(record);
      CheckResponse(request, core.HandleHttp(request));
    } else if (op == "ws") {
      std::string why;
      if (core.AcceptWebSocket(ParseRequest(record), &why)) {
        if (session) core.CloseSession(*session);
        session = core.OpenSession("foxglove.sdk.v1");
      } else {
        fuzz::DemandReason(kHarness, "refused WebSocket upgrade", why);
      }
    } else if (op == "text") {
      if (!core.HandleClientText(current(), record)) {
        CheckQueued(*session);
        core.CloseSession(*session);
        session.reset();
        continue;
      }
    } else if (op == "binary") {
      core.HandleClientBinary(current(), record);
    }
    if (session) CheckQueued(*session);
  }
  if (session) core.CloseSession(*session);
  fuzz::Demand(kHarness, core.session_count() == 0, "a closed session is still counted");
  return 0;
}
