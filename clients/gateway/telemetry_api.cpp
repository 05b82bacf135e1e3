#include "clients/gateway/telemetry_api.hpp"

#include "services/common/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;

// Open MCT's times are JavaScript numbers (whole ms below 2^53 are exact); the recording's are ns
// in 64 bits: a time in ms is valid up to the last ms whose ns fit (the year 2554).
constexpr std::uint64_t kMaxMs = std::numeric_limits<std::uint64_t>::max() / 1000000 - 1;

template <std::size_t N>
std::string Listed(const std::array<std::string_view, N>& names) {
  std::string out;
  for (const auto name : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

template <std::size_t N>
std::optional<double> IndexOf(const std::array<std::string_view, N>& names, const json& value) {
  if (!value.is_string()) return std::nullopt;
  const auto it = std::find(names.begin(), names.end(), value.get<std::string>());
  if (it == names.end()) return std::nullopt;
  return static_cast<double>(it - names.begin());
}

std::optional<double> Number(const json& value) {
  if (!value.is_number()) return std::nullopt;
  return value.get<double>();
}

// The value of `name` in an undecoded query string (keys and numbers only: nothing to decode).
std::optional<std::string> QueryValue(const std::string& query, const std::string& name) {
  std::stringstream pairs(query);
  std::string pair;
  while (std::getline(pairs, pair, '&')) {
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) == name) return eq == std::string::npos ? "" : pair.substr(eq + 1);
  }
  return std::nullopt;
}

std::optional<std::uint64_t> WholeMs(const std::string& text) {
  std::uint64_t value = 0;
  if (text.empty() || text.size() > 16) return std::nullopt;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value > kMaxMs) return std::nullopt;
  return value;
}

std::string Quoted(const std::optional<std::string>& text) {
  return text ? "\"" + text->substr(0, 64) + "\"" : std::string("(missing)");
}

HttpResponse Json(int status, const json& body) {
  return {.status = status, .content_type = "application/json",
          .body = body.dump(-1, ' ', false, json::error_handler_t::replace) + "\n"};
}

json PointJson(const TelemetryPoint& p) { return {{"utc", p.utc_ms}, {"value", p.value}, {"mission_s", p.mission_s}}; }
}  // namespace

TelemetryKey ParseTelemetryKey(std::string_view text) {
  const auto bad = [&] {
    ThrowInvalidArgument("telemetry key \"" + std::string(text.substr(0, 64)) +
                         "\": expected mission.<field> with field one of " + Listed(kMissionFields) +
                         ", or robot.<id>.<field> with field one of " + Listed(kRobotFields));
  };
  TelemetryKey key;
  if (text.rfind("mission.", 0) == 0) {
    key.field = std::string(text.substr(8));
    if (std::find(kMissionFields.begin(), kMissionFields.end(), key.field) == kMissionFields.end()) bad();
    return key;
  }
  if (text.rfind("robot.", 0) != 0) bad();
  const std::string_view rest = text.substr(6);
  const auto dot = rest.find('.');
  if (dot == std::string_view::npos || dot == 0) bad();
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + dot, key.robot_id);
  if (ec != std::errc() || end != rest.data() + dot) bad();
  key.subject = TelemetryKey::Subject::kRobot;
  key.field = std::string(rest.substr(dot + 1));
  if (std::find(kRobotFields.begin(), kRobotFields.end(), key.field) == kRobotFields.end()) bad();
  return key;
}

std::optional<double> TelemetryValue(const TelemetryKey& key, const json& message) {
  if (!message.is_object()) return std::nullopt;
  if (key.subject == TelemetryKey::Subject::kMission) {
    if (key.field == "phase") return message.contains("phase") ? IndexOf(kPhases, message["phase"]) : std::nullopt;
    return message.contains(key.field) ? Number(message[key.field]) : std::nullopt;
  }
  if (key.field == "u" || key.field == "v") {
    const auto uv = message.find("uv");
    if (uv == message.end() || !uv->is_array() || uv->size() != 2) return std::nullopt;
    return Number((*uv)[key.field == "u" ? 0 : 1]);
  }
  if (key.field == "state") return message.contains("state") ? IndexOf(kControlStates, message["state"]) : std::nullopt;
  return message.contains(key.field) ? Number(message[key.field]) : std::nullopt;
}

TelemetryApi::TelemetryApi(TelemetrySource* source, prometheus::Registry& registry)
    : source_(source),
      requests_(&prometheus::BuildCounter()
                     .Name("swarmtwin_gateway_telemetry_requests_total")
                     .Help("Open MCT historical telemetry requests (/api/telemetry), by result")
                     .Register(registry)) {}

HttpResponse TelemetryApi::Refuse(int status, const std::string& result, const std::string& message) {
  requests_->Add({{"result", result}}).Increment();
  return Json(status, {{"error", message}});
}

HttpResponse TelemetryApi::Handle(const HttpRequest& request) {
  const auto key_text = QueryValue(request.query, "key");
  if (!key_text) {
    return Refuse(400, "bad_key", "/api/telemetry: key (missing); expected key=mission.<field> or robot.<id>.<field>");
  }
  TelemetryKey key;
  try {
    key = ParseTelemetryKey(*key_text);
  } catch (const Error& e) {
    return Refuse(400, "bad_key", std::string("/api/telemetry: ") + e.what());
  }
  const auto start_text = QueryValue(request.query, "start");
  const auto end_text = QueryValue(request.query, "end");
  const auto start = start_text ? WholeMs(*start_text) : std::nullopt;
  const auto end = end_text ? WholeMs(*end_text) : std::nullopt;
  if (!start || !end) {
    return Refuse(400, "bad_range", "/api/telemetry: start=" + Quoted(start_text) + ", end=" + Quoted(end_text) +
                                        "; expected whole ms since the Unix epoch in [0, " + std::to_string(kMaxMs) + "], e.g. start=" +
                                        "1767000000000&end=1767000600000");
  }
  if (*start > *end) {
    return Refuse(400, "reversed_range", "/api/telemetry: start=" + std::to_string(*start) + " is after end=" +
                                             std::to_string(*end) + "; expected start <= end");
  }
  if (*end - *start > kMaxRangeMs) {
    return Refuse(400, "range_too_long", "/api/telemetry: the range " + std::to_string(*end - *start) +
                                             " ms is longer than " + std::to_string(kMaxRangeMs) +
                                             " ms (31 days); expected a shorter range");
  }
  const auto latest = QueryValue(request.query, "latest");
  if (latest && *latest != "0" && *latest != "1") {
    return Refuse(400, "bad_latest", "/api/telemetry: latest=" + Quoted(latest) + "; expected latest=0 or latest=1");
  }
  if (source_ == nullptr) {
    return Refuse(404, "no_recording",
                  "/api/telemetry: this gateway has no recording, so no history of " + *key_text +
                      "; start it with --history FILE (the recording of the mission, swarmtwin-recorder --out FILE) "
                      "or --recording FILE; live values come over the WebSocket");
  }
  const std::uint64_t start_ns = *start * 1000000ull;
  const std::uint64_t end_ns = *end * 1000000ull + 999999ull;  // the whole last ms
  json points = json::array();
  if (latest == "1") {
    if (const auto p = source_->Latest(key, end_ns); p && p->utc_ms >= static_cast<double>(*start)) {
      points.push_back(PointJson(*p));
    }
  } else {
    std::vector<TelemetryPoint> found;
    const std::size_t count = source_->Points(key, start_ns, end_ns, kMaxPoints, &found);
    if (count > kMaxPoints) {
      return Refuse(400, "too_many_points", "/api/telemetry: " + *key_text + " has " + std::to_string(count) +
                                                " points in [" + std::to_string(*start) + ", " + std::to_string(*end) +
                                                "]; at most " + std::to_string(kMaxPoints) +
                                                " are answered; expected a narrower range");
    }
    for (const auto& p : found) points.push_back(PointJson(p));
  }
  requests_->Add({{"result", "ok"}}).Increment();
  return Json(200, {{"key", *key_text}, {"start", *start}, {"end", *end}, {"points", std::move(points)}});
}

}  // namespace swarmtwin::gateway
