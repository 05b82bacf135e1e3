#include "services/sim/sim_result.hpp"

#include "services/common/error.hpp"

#include <fstream>
#include <sstream>

namespace swarmtwin {

namespace {
using nlohmann::json;

[[noreturn]] void Fail(const std::string& path, const std::string& expected, const json* got) {
  std::string text = got ? got->dump() : "nothing";
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  throw Error(ErrorCode::kInvalidArgument, path + ": expected " + expected + ", got " + text);
}

const json& Required(const json& object, const std::string& path, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) Fail(path + "/" + key, "a value (required key)", nullptr);
  return *it;
}

double Number(const json& value, const std::string& path) {
  if (!value.is_number()) Fail(path, "a number", &value);
  return value.get<double>();
}

std::optional<double> OptionalNumber(const json& object, const std::string& path, const char* key) {
  const auto it = object.find(key);
  if (it == object.end() || it->is_null()) return std::nullopt;
  return Number(*it, path + "/" + key);
}

Uv Point(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    Fail(path, "[u, v] (2 numbers)", &value);
  }
  return Uv(value[0].get<double>(), value[1].get<double>());
}

const json& Array(const json& value, const std::string& path) {
  if (!value.is_array()) Fail(path, "an array", &value);
  return value;
}

ControlState State(const json& value, const std::string& path) {
  if (value.is_number_integer()) {
    if (const auto state = ControlStateFromIndex(value.get<int>())) return *state;
  } else if (value.is_string()) {
    for (std::size_t i = 0; i < kControlStateCount; ++i) {
      const auto state = static_cast<ControlState>(i);
      if (value.get<std::string>() == ToString(state)) return state;
    }
  }
  Fail(path, "a control state (0..6 or RW, PSO, DW, CA, NICHE, PAUSED, DONE)", &value);
}
}  // namespace

SimResult ParseSimResult(const json& doc) {
  if (!doc.is_object()) Fail("/", "an object", &doc);
  SimResult out;
  const json& seed = Required(doc, "", "seed");
  if (!seed.is_number_unsigned()) Fail("/seed", "a non-negative integer", &seed);
  out.seed = seed.get<std::uint64_t>();
  const json& ticks = Required(doc, "", "ticks");
  if (!ticks.is_number_integer()) Fail("/ticks", "an integer", &ticks);
  out.ticks = ticks.get<std::int64_t>();
  out.end_time_s = Number(Required(doc, "", "end_time_s"), "/end_time_s");
  out.time_to_threshold_s = OptionalNumber(doc, "", "time_to_threshold_s");
  out.final_covered_fraction =
      Number(Required(doc, "", "final_covered_fraction"), "/final_covered_fraction");

  const json& sources = Array(Required(doc, "", "sources"), "/sources");
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const std::string path = "/sources/" + std::to_string(i);
    const json& s = sources[i];
    if (!s.is_object()) Fail(path, "an object", &s);
    SimSource source;
    source.truth_uv_S = Point(Required(s, path, "truth_uv"), path + "/truth_uv");
    const json& found = Required(s, path, "found");
    if (!found.is_boolean()) Fail(path + "/found", "true or false", &found);
    source.found = found.get<bool>();
    if (source.found) {
      source.found_uv_S = Point(Required(s, path, "found_uv"), path + "/found_uv");
      source.error_m = OptionalNumber(s, path, "error_m");
      source.time_found_s = OptionalNumber(s, path, "time_found_s");
    }
    out.sources.push_back(source);
  }

  const json& robots = Array(Required(doc, "", "robots"), "/robots");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string path = "/robots/" + std::to_string(i);
    const json& r = robots[i];
    if (!r.is_object()) Fail(path, "an object", &r);
    SimRobot robot;
    const json& id = Required(r, path, "robot_id");
    if (!id.is_number_unsigned()) Fail(path + "/robot_id", "a non-negative integer", &id);
    robot.robot_id = id.get<std::uint32_t>();
    const json& seconds = Required(r, path, "seconds_per_state");
    if (!seconds.is_object()) Fail(path + "/seconds_per_state", "an object of seconds by state", &seconds);
    for (std::size_t k = 0; k < kControlStateCount; ++k) {
      const std::string name(ToString(static_cast<ControlState>(k)));
      const auto it = seconds.find(name);
      if (it != seconds.end()) robot.seconds_in_state[k] = Number(*it, path + "/seconds_per_state/" + name);
    }
    if (const auto track = r.find("track"); track != r.end()) {
      Array(*track, path + "/track");
      for (std::size_t j = 0; j < track->size(); ++j) {
        const std::string point_path = path + "/track/" + std::to_string(j);
        const json& p = (*track)[j];
        if (!p.is_array() || p.size() != 4 || !p[0].is_number() || !p[1].is_number() ||
            !p[2].is_number()) {
          Fail(point_path, "[t, u, v, state]", &p);
        }
        robot.track.push_back({.time_s = p[0].get<double>(),
                               .uv_S = Uv(p[1].get<double>(), p[2].get<double>()),
                               .state = State(p[3], point_path + "/3")});
      }
    }
    out.robots.push_back(std::move(robot));
  }

  if (const auto coverage = doc.find("coverage"); coverage != doc.end()) {
    Array(*coverage, "/coverage");
    for (std::size_t i = 0; i < coverage->size(); ++i) {
      const json& p = (*coverage)[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        Fail("/coverage/" + std::to_string(i), "[t, fraction]", &p);
      }
      out.coverage.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
  }
  return out;
}

SimResult LoadSimResultFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kNotFound, path + ": cannot read the simulator result file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return ParseSimResult(json::parse(text.str()));
  } catch (const json::parse_error& e) {
    throw Error(ErrorCode::kInvalidArgument, path + ": not JSON: " + e.what());
  } catch (const Error& e) {
    throw Error(e.code(), path + ": " + e.what());
  }
}

}  // namespace swarmtwin
