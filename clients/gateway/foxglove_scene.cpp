#include "clients/gateway/foxglove_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace swarmtwin::gateway {

namespace {
using nlohmann::json;
using Vec = std::array<double, 3>;

// Millimetres are plenty for a picture and keep the JSON short.
double Mm(double x) { return std::round(x * 1000.0) / 1000.0; }
json Time(std::uint64_t ns) { return {{"sec", ns / 1'000'000'000ull}, {"nsec", ns % 1'000'000'000ull}}; }
json Point(const Vec& p) { return {{"x", Mm(p[0])}, {"y", Mm(p[1])}, {"z", Mm(p[2])}}; }
json Rgba(double r, double g, double b, double a = 1.0) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
json Identity() { return {{"position", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}}}, {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}}}; }

Vec At(const SceneStyle& style, double u, double v) {
  return style.point_at ? style.point_at(u, v) : Vec{u, v, 0.0};
}

json Entity(const std::string& id, std::uint64_t time_ns) {
  return {{"timestamp", Time(time_ns)}, {"frame_id", "spacecraft"}, {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}}, {"frame_locked", false}, {"metadata", json::array()},
          {"arrows", json::array()}, {"cubes", json::array()}, {"spheres", json::array()},
          {"cylinders", json::array()}, {"lines", json::array()}, {"triangles", json::array()},
          {"texts", json::array()}, {"models", json::array()}};
}

json Update(json entity) { return {{"deletions", json::array()}, {"entities", json::array({std::move(entity)})}}; }
}  // namespace

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  if (i < bytes.size()) {
    unsigned n = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json GridMessage(const std::map<std::uint32_t, TileData>& tiles, std::uint64_t time_ns) {
  std::size_t columns = 0, rows = 0;
  double cell_m = 0.1;
  for (const auto& [id, t] : tiles) {
    columns = std::max<std::size_t>(columns, (t.tile_u + 1u) * t.cells_u);
    rows = std::max<std::size_t>(rows, (t.tile_v + 1u) * t.cells_v);
    cell_m = t.cell_m;
  }
  std::vector<float> values(columns * rows, std::numeric_limits<float>::quiet_NaN());
  for (const auto& [id, t] : tiles) {
    for (std::size_t j = 0; j < t.cells_v; ++j) {
      for (std::size_t i = 0; i < t.cells_u; ++i) {
        const std::size_t k = j * t.cells_u + i;
        if (k >= t.certainty.size() || t.certainty[k] > 250) continue;
        const std::size_t x = t.tile_u * t.cells_u + i, y = t.tile_v * t.cells_v + j;
        values[y * columns + x] = static_cast<float>(t.certainty[k]) / 250.0f;
      }
    }
  }
  std::string bytes(values.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());  // little-endian on this platform
  return {{"timestamp", Time(time_ns)},
          {"frame_id", "surface_uv"},
          {"pose", Identity()},
          {"column_count", columns},
          {"cell_size", {{"x", cell_m}, {"y", cell_m}}},
          {"row_stride", columns * sizeof(float)},
          {"cell_stride", sizeof(float)},
          {"fields", json::array({{{"name", "certainty"}, {"offset", 0}, {"type", 7}}})},  // FLOAT32
          {"data", Base64(bytes)}};
}

json TileSceneUpdate(const TileData& t, const SceneStyle& style, std::uint64_t time_ns) {
  json points = json::array(), colours = json::array();
  for (std::size_t j = 0; j < t.cells_v; ++j) {
    for (std::size_t i = 0; i < t.cells_u; ++i) {
      const std::size_t k = j * t.cells_u + i;
      if (k >= t.certainty.size() || t.certainty[k] > 250 || style.level_rgb.empty()) continue;
      const double u0 = (t.tile_u * t.cells_u + i) * t.cell_m, v0 = (t.tile_v * t.cells_v + j) * t.cell_m;
      const double u1 = u0 + t.cell_m, v1 = v0 + t.cell_m;
      const Vec a = At(style, u0, v0), b = At(style, u1, v0), c = At(style, u1, v1), d = At(style, u0, v1);
      const auto& rgb = style.level_rgb[std::min<std::size_t>(t.certainty[k], style.level_rgb.size() - 1)];
      for (const Vec* p : {&a, &b, &c, &a, &c, &d}) {
        points.push_back(Point(*p));
        colours.push_back(Rgba(rgb[0], rgb[1], rgb[2]));
      }
    }
  }
  json entity = Entity("tile-" + std::to_string(t.tile_id), time_ns);
  entity["triangles"].push_back({{"pose", Identity()}, {"points", points}, {"color", Rgba(1, 1, 1)},
                                 {"colors", colours}, {"indices", json::array()}});
  return Update(std::move(entity));
}

json RobotSceneUpdate(const json& robot, const SceneStyle& style, std::uint64_t time_ns) {
  const double u = robot["uv"][0], v = robot["uv"][1], h = robot["heading_rad"];
  const Vec p = At(style, u, v), q = At(style, u + 0.01 * std::cos(h), v + 0.01 * std::sin(h));
  Vec d{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (double& x : d) x = n > 0.0 ? x / n : 0.0;
  // The rotation taking +x onto d: axis x × d, angle acos(x · d), as a half-angle quaternion.
  double qw = 1.0 + d[0], qx = 0.0, qy = -d[2], qz = d[1];
  if (qw < 1e-9) { qw = 0.0; qy = 0.0; qz = 1.0; }  // d = -x: half a turn about z
  const double qn = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  const bool lost = robot.value("lost", false);
  json entity = Entity("robot-" + std::to_string(robot["robot_id"].get<std::uint32_t>()), time_ns);
  entity["arrows"].push_back({{"pose", {{"position", Point(p)},
                                        {"orientation", {{"x", qx / qn}, {"y", qy / qn}, {"z", qz / qn}, {"w", qw / qn}}}}},
                              {"shaft_length", 0.15}, {"shaft_diameter", 0.03}, {"head_length", 0.08},
                              {"head_diameter", 0.07},
                              {"color", lost ? Rgba(0.5, 0.5, 0.5) : Rgba(1.0, 0.5, 0.05)}});
  return Update(std::move(entity));
}

json SourceSceneUpdate(const json& source, std::uint64_t time_ns) {
  const double size = std::max(0.05, 2.0 * source.value("uncertainty_m", 0.0));
  const Vec p{source["p_W"][0], source["p_W"][1], source["p_W"][2]};
  json entity = Entity("source-" + std::to_string(source["source_id"].get<std::uint32_t>()), time_ns);
  entity["spheres"].push_back({{"pose", {{"position", Point(p)}, {"orientation", Identity()["orientation"]}}},
                               {"size", {{"x", size}, {"y", size}, {"z", size}}},
                               {"color", Rgba(0.84, 0.15, 0.16)}});
  return Update(std::move(entity));
}

}  // namespace swarmtwin::gateway
