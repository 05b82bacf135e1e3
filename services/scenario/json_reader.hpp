#pragma once
// Internal to services/scenario: the strict reader of JSON objects that both scenario parts (the
// mission site and the simulator's scenario) use. Every error is a swarmtwin::Error
// (kInvalidArgument) whose message starts with the JSON path of the offending value.

#include "services/common/error.hpp"
#include "services/common/format.hpp"
#include "services/common/range.hpp"
#include "services/geometry/surface.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmtwin::scenario_json {

using nlohmann::json;

[[noreturn]] inline void Fail(const std::string& path, const std::string& message) {
  throw Error(ErrorCode::kInvalidArgument,
              (path.empty() ? std::string("/") : path) + ": " + message);
}

inline std::string Got(const json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

/// A JSON object at a path that may contain only the given keys.
class Object {
 public:
  Object(const json& value, std::string path, std::initializer_list<const char*> allowed)
      : Object(value, std::move(path), std::vector<std::string>(allowed.begin(), allowed.end())) {}

  Object(const json& value, std::string path, const std::vector<std::string>& allowed)
      : value_(value), path_(std::move(path)) {
    if (!value_.is_object()) Fail(path_, "expected an object, got " + Got(value_));
    for (const auto& entry : value_.items()) {
      // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
      const std::string& key = entry.key();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string expected;
        for (const std::string& name : allowed) expected += (expected.empty() ? "" : ", ") + name;
        Fail(PathOf(key), "unknown key (expected one of: " + expected + ")");
      }
    }
  }

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& key) const { return path_ + "/" + key; }
  const json* Find(const char* key) const {
    const auto it = value_.find(key);
    return it == value_.end() ? nullptr : &*it;
  }

  double Number(const char* key, double fallback, const Range& range) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    return CheckNumber(*item, PathOf(key), range);
  }

  static double CheckNumber(const json& item, const std::string& path, const Range& range) {
    if (!item.is_number() || !range.Contains(item.get<double>())) {
      Fail(path, "expected a number " + range.Text() + ", got " + Got(item));
    }
    return item.get<double>();
  }

  std::int64_t Integer(const char* key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    const std::string expected =
        "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got ";
    if (!item->is_number_integer()) Fail(PathOf(key), expected + Got(*item));
    if (item->is_number_unsigned() &&
        item->get<std::uint64_t>() > static_cast<std::uint64_t>(max)) {
      Fail(PathOf(key), expected + Got(*item));
    }
    const auto value = item->get<std::int64_t>();
    if (value < min || value > max) Fail(PathOf(key), expected + Got(*item));
    return value;
  }

  std::uint64_t Unsigned(const char* key, std::uint64_t fallback) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    if (!item->is_number_unsigned()) {
      Fail(PathOf(key), "expected an integer in [0, 18446744073709551615], got " + Got(*item));
    }
    return item->get<std::uint64_t>();
  }

  bool Bool(const char* key, bool fallback) const {
    const json* item = Find(key);
    if (item == nullptr) return fallback;
    if (!item->is_boolean()) Fail(PathOf(key), "expected true or false, got " + Got(*item));
    return item->get<bool>();
  }

  std::optional<std::string> String(const char* key) const {
    const json* item = Find(key);
    if (item == nullptr) return std::nullopt;
    if (!item->is_string()) Fail(PathOf(key), "expected a string, got " + Got(*item));
    return item->get<std::string>();
  }

  std::string RequiredString(const char* key) const {
    std::optional<std::string> text = String(key);
    if (!text) Fail(PathOf(key), "missing (expected a string)");
    if (text->empty()) Fail(PathOf(key), "expected a non-empty string, got \"\"");
    return *text;
  }

 private:
  const json& value_;
  std::string path_;
};

inline Uv ParsePair(const json& item, const std::string& path) {
  if (!item.is_array() || item.size() != 2 || !item[0].is_number() || !item[1].is_number()) {
    Fail(path, "expected 2 numbers [u, v] in metres, got " + Got(item));
  }
  const Uv uv_S(item[0].get<double>(), item[1].get<double>());
  if (!uv_S.allFinite()) Fail(path, "expected 2 finite numbers, got " + Got(item));
  return uv_S;
}

inline const json& RequireArray(const json& item, const std::string& path) {
  if (!item.is_array()) Fail(path, "expected an array, got " + Got(item));
  return item;
}

inline std::string UvText(const Uv& uv_S) {
  return "[" + FormatNumber(uv_S.x()) + ", " + FormatNumber(uv_S.y()) + "]";
}

/// A parsed JSON document. @throws swarmtwin::Error (kInvalidArgument) at path "/" for a syntax error.
inline json ParseDocument(std::string_view text) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number like 5e888
    Fail("/", std::string("invalid JSON: ") + e.what());
  }
}

/// The top-level keys of a scenario document.
inline constexpr std::initializer_list<const char*> kScenarioKeys = {
    "name",     "description", "surface", "obstacles",  "sources", "field",
    "sensor",   "coverage",    "robots",  "controller", "mission"};

}  // namespace swarmtwin::scenario_json

namespace swarmtwin {
struct MissionSite;
namespace scenario_json {
/// Parses the mission site out of a whole scenario document (site.cpp); the simulator's parser
/// (scenario.cpp) starts from its result. @throws as ParseMissionSiteText.
MissionSite ParseSiteDocument(const json& document);
}  // namespace scenario_json
}  // namespace swarmtwin
