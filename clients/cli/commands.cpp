#include "clients/cli/commands.hpp"

#include "clients/cli/heat_map.hpp"
#include "clients/cli/inbox.hpp"
#include "clients/cli/report.hpp"
#include "clients/cli/surface_svg.hpp"
#include "clients/cli/text_table.hpp"
#include "clients/cli/tile_check.hpp"
#include "clients/cli/wire_json.hpp"
#include "services/common/atomic_file.hpp"
#include "services/common/command_line.hpp"
#include "services/common/reject_reason.hpp"
#include "services/dds/endpoint.hpp"
#include "services/sim/scenario.hpp"
#include "services/sim/sim_result.hpp"
#include "services/coverage/coverage_map.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

namespace swarmtwin::cli {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

int ExitCodeFor(const Error& error) {
  if (dynamic_cast<const TwinRefused*>(&error) != nullptr) return kExitFailed;
  return swarmtwin::ExitCodeFor(error);
}

namespace {

void PrintJson(const json& value) { std::cout << value.dump(2) << std::endl; }

std::string Percent(double fraction) { return Format("%.1f %%", 100.0 * fraction); }

// "none", or "off_surface 3, time_out_of_range 1": the reasons that occurred.
std::string ReasonsLine(const msg::MissionStatus& s) {
  std::string out;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    if (s.rejected_by_reason()[i] == 0) continue;
    out += (out.empty() ? "" : ", ") + std::string(ToString(static_cast<RejectReason>(i))) + " " +
           std::to_string(s.rejected_by_reason()[i]);
  }
  return out.empty() ? "none" : out;
}

std::string StatesLine(const msg::MissionStatus& s) {
  std::string out;
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out += (i ? ", " : "") + StateNameAt(i) + " " + std::to_string(s.robots_by_state()[i]);
  }
  return out;
}

}  // namespace

int RunStatus(const GlobalOptions& options) {
  TwinClient twin(options.connect);
  const msg::MissionStatus s = twin.Status();
  if (options.json) {
    PrintJson(ToJson(s));
    return kExitOk;
  }
  TextTable table({"mission " + std::to_string(s.mission_id()), PhaseName(s.phase())});
  table.set_numbers_right(false);
  table.AddRow({"coverage", Format("%s (%.2f of %.2f m2, %u of %u cells), threshold %s, mean certainty %.3f",
                                   Percent(s.coverage_fraction()).c_str(), s.covered_area_m2(),
                                   s.total_area_m2(), s.covered_cells(), s.total_cells(),
                                   Percent(s.coverage_threshold()).c_str(), s.mean_certainty())});
  if (s.shard_count() > 1) {
    table.AddRow({"shards", Format("%u, by region (coverage summed over their cells)", s.shard_count())});
  }
  table.AddRow({"mission time", Format("%s s (%s)", FormatSeconds(s.elapsed_s()).c_str(), FormatDuration(s.elapsed_s()).c_str())});
  table.AddRow({"threshold reached", s.time_complete_s() >= 0.0
                                         ? "at " + FormatSeconds(s.time_complete_s()) + " s"
                                         : std::string("not yet")});
  table.AddRow({"sources confirmed", std::to_string(s.sources_confirmed())});
  table.AddRow({"robots", Format("%u alive, %u lost", s.robots_alive(), s.robots_lost())});
  table.AddRow({"robots by state", StatesLine(s)});
  table.AddRow({"samples", Format("%llu accepted, %llu duplicate, %llu rejected, %llu gaps",
                                  static_cast<unsigned long long>(s.samples_accepted()),
                                  static_cast<unsigned long long>(s.samples_duplicate()),
                                  static_cast<unsigned long long>(s.samples_rejected()),
                                  static_cast<unsigned long long>(s.sample_gaps()))});
  table.AddRow({"states, reports", Format("%llu / %llu accepted, %llu / %llu rejected",
                                          static_cast<unsigned long long>(s.states_accepted()),
                                          static_cast<unsigned long long>(s.reports_accepted()),
                                          static_cast<unsigned long long>(s.states_rejected()),
                                          static_cast<unsigned long long>(s.reports_rejected()))});
  table.AddRow({"rejected by reason", ReasonsLine(s)});
  table.AddRow({"robot restarts", Format("%llu (%llu records of old processes ignored)",
                                         static_cast<unsigned long long>(s.robot_restarts()),
                                         static_cast<unsigned long long>(s.records_old_incarnation()))});
  table.AddRow({"middleware drops", Format("%llu lost, %llu refused, %llu incompatible writers",
                                           static_cast<unsigned long long>(s.dds_samples_lost()),
                                           static_cast<unsigned long long>(s.dds_samples_rejected()),
                                           static_cast<unsigned long long>(s.dds_incompatible_writers()))});
  table.AddRow({"persistence", s.checkpoint_failures() == 0
                                   ? std::string("ok")
                                   : Format("%llu checkpoint failures%s%s",
                                            static_cast<unsigned long long>(s.checkpoint_failures()),
                                            s.persistence_error().size() == 0 ? "" : "; last: ",
                                            s.persistence_error().c_str())});
  table.Print(std::cout);
  return kExitOk;
}

int RunRobots(const GlobalOptions& options) {
  TwinClient twin(options.connect);
  const TwinClient::Robots robots = twin.RobotList();
  if (options.json) {
    json out = json::array();
    for (std::size_t i = 0; i < robots.robots.size(); ++i) out.push_back(ToJson(robots.robots[i], robots.lost[i]));
    PrintJson(out);
    return kExitOk;
  }
  TextTable table({"robot", "state", "u m", "v m", "heading rad", "partner", "time s", "samples", "link"});
  for (std::size_t i = 0; i < robots.robots.size(); ++i) {
    const msg::RobotState& r = robots.robots[i];
    table.AddRow({std::to_string(r.robot_id()), StateName(r.state()), Format("%.3f", r.uv().u_m()),
                  Format("%.3f", r.uv().v_m()), Format("%.2f", r.heading_rad()),
                  r.niche_partner() == msg::NO_ROBOT ? "-" : std::to_string(r.niche_partner()),
                  FormatSeconds(r.mission_time_s()), std::to_string(r.samples_sent()),
                  robots.lost[i] ? "LOST" : "ok"});
  }
  table.Print(std::cout, std::to_string(robots.robots.size()) + " robot(s)");
  return kExitOk;
}

int RunSources(const GlobalOptions& options) {
  TwinClient twin(options.connect);
  const auto sources = twin.Sources();
  if (options.json) {
    json out = json::array();
    for (const auto& s : sources) out.push_back(ToJson(s));
    PrintJson(out);
    return kExitOk;
  }
  TextTable table({"source", "u m", "v m", "uncertainty m", "peak m/s2", "found at s", "confirmed by",
                   "error vs truth m"});
  for (const auto& s : sources) {
    std::string by;
    for (const auto id : s.confirmed_by()) by += (by.empty() ? "" : ",") + std::to_string(id);
    table.AddRow({std::to_string(s.source_id()), Format("%.3f", s.uv().u_m()), Format("%.3f", s.uv().v_m()),
                  Format("%.3f", s.uncertainty_m()), Format("%.3g", s.peak_mps2()),
                  FormatSeconds(s.time_found_s()), by.empty() ? "-" : by,
                  s.has_ground_truth() ? Format("%.3f", s.error_m()) : "-"});
  }
  table.Print(std::cout, std::to_string(sources.size()) + " confirmed source(s)");
  return kExitOk;
}

int RunCoverageAt(const GlobalOptions& options, double u_m, double v_m) {
  TwinClient twin(options.connect);
  const TwinClient::Certainty c = twin.CertaintyAt(u_m, v_m);
  if (options.json) {
    PrintJson({{"uv", {u_m, v_m}}, {"known", c.known}, {"certainty", c.known ? json(c.certainty) : json(nullptr)}});
  } else if (c.known) {
    std::cout << Format("certainty at (%.3f, %.3f) m: %.4f\n", u_m, v_m, c.certainty);
  } else {
    std::cout << Format("no coverage cell at (%.3f, %.3f) m (an obstacle, or off the inspectable surface)\n",
                        u_m, v_m);
  }
  return kExitOk;
}

int RunCoverageRegion(const GlobalOptions& options, double u0_m, double u1_m, double v0_m, double v1_m) {
  TwinClient twin(options.connect);
  const msg::RegionCoverage r = twin.RegionCoverage(u0_m, u1_m, v0_m, v1_m);
  if (options.json) {
    PrintJson(ToJson(r));
    return kExitOk;
  }
  std::cout << Format("region u [%.3f, %.3f] m, v [%.3f, %.3f] m: %s covered, mean certainty %.4f, %u cells\n",
                      r.region().u_min_m(), r.region().u_max_m(), r.region().v_min_m(),
                      r.region().v_max_m(), Percent(r.covered_fraction()).c_str(), r.mean_certainty(),
                      r.cells());
  return kExitOk;
}

int RunCoverageLeast(const GlobalOptions& options, std::uint32_t k, double window_m) {
  TwinClient twin(options.connect);
  const auto regions = twin.LeastCovered(k, window_m);
  if (options.json) {
    json out = json::array();
    for (const auto& r : regions) out.push_back(ToJson(r));
    PrintJson(out);
    return kExitOk;
  }
  TextTable table({"#", "u min m", "u max m", "v min m", "v max m", "covered", "mean certainty", "cells"});
  int rank = 0;
  for (const auto& r : regions) {
    table.AddRow({std::to_string(++rank), Format("%.2f", r.region().u_min_m()), Format("%.2f", r.region().u_max_m()),
                  Format("%.2f", r.region().v_min_m()), Format("%.2f", r.region().v_max_m()),
                  Percent(r.covered_fraction()), Format("%.4f", r.mean_certainty()), std::to_string(r.cells())});
  }
  table.Print(std::cout, "least covered windows, least first");
  return kExitOk;
}

int RunMapExport(const GlobalOptions& options, const std::string& file) {
  TwinClient twin(options.connect);
  const std::string bytes = twin.MapExport();
  WriteFileAtomically(file, bytes);
  if (options.json) {
    PrintJson({{"file", file}, {"bytes", bytes.size()}});
  } else {
    std::cout << "wrote " << file << " (" << bytes.size() << " bytes, OctoMap .ot)\n";
  }
  return kExitOk;
}

namespace {
int TerminalColumns() {
  if (const char* columns = std::getenv("COLUMNS")) {
    const int n = std::atoi(columns);
    if (n > 0) return n;
  }
  winsize size{};
  if (isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) {
    return size.ws_col;
  }
  return 80;
}

// The tiles as one raster; trailing columns and rows with no cell at all (the padding of the
// edge tiles) are cut off.
CoverageMap::Raster AssembleTiles(const std::map<std::uint32_t, msg::CoverageTile>& tiles) {
  int tiles_u = 0;
  int tiles_v = 0;
  int tile_px = 0;
  double cell_m = 0.0;
  for (const auto& [id, t] : tiles) {
    tiles_u = std::max(tiles_u, t.tile_u() + 1);
    tiles_v = std::max(tiles_v, t.tile_v() + 1);
    tile_px = std::max({tile_px, static_cast<int>(t.cells_u()), static_cast<int>(t.cells_v())});
    cell_m = t.cell_m();
  }
  CoverageMap::Raster r;
  r.nu = tiles_u * tile_px;
  r.nv = tiles_v * tile_px;
  r.pixel_m = cell_m;
  r.values.assign(static_cast<std::size_t>(r.nu) * static_cast<std::size_t>(r.nv), -1.0f);
  for (const auto& [id, t] : tiles) {
    for (int j = 0; j < t.cells_v(); ++j) {
      for (int i = 0; i < t.cells_u(); ++i) {
        const auto k = static_cast<std::size_t>(j * t.cells_u() + i);
        if (k >= t.certainty().size()) continue;
        const std::uint8_t level = t.certainty()[k];
        if (level > 250) continue;  // 255: no inspectable cell
        const int iu = t.tile_u() * tile_px + i;
        const int iv = t.tile_v() * tile_px + j;
        r.values[static_cast<std::size_t>(iv) * static_cast<std::size_t>(r.nu) + static_cast<std::size_t>(iu)] =
            static_cast<float>(level) / 250.0f;
      }
    }
  }
  auto column_empty = [&](int iu) {
    for (int iv = 0; iv < r.nv; ++iv) {
      if (r.values[static_cast<std::size_t>(iv * r.nu + iu)] >= 0.0f) return false;
    }
    return true;
  };
  auto row_empty = [&](int iv) {
    for (int iu = 0; iu < r.nu; ++iu) {
      if (r.values[static_cast<std::size_t>(iv * r.nu + iu)] >= 0.0f) return false;
    }
    return true;
  };
  int nu = r.nu;
  int nv = r.nv;
  while (nu > 1 && column_empty(nu - 1)) --nu;
  while (nv > 1 && row_empty(nv - 1)) --nv;
  CoverageMap::Raster trimmed{.nu = nu, .nv = nv, .pixel_m = r.pixel_m, .values = {}};
  for (int iv = 0; iv < nv; ++iv) {
    for (int iu = 0; iu < nu; ++iu) trimmed.values.push_back(r.values[static_cast<std::size_t>(iv * r.nu + iu)]);
  }
  return trimmed;
}

// A set of tiles is complete when it fills the rectangle its largest tile indices span.
bool TilesComplete(const std::map<std::uint32_t, msg::CoverageTile>& tiles) {
  int tiles_u = 0;
  int tiles_v = 0;
  for (const auto& [id, t] : tiles) {
    tiles_u = std::max(tiles_u, t.tile_u() + 1);
    tiles_v = std::max(tiles_v, t.tile_v() + 1);
  }
  return !tiles.empty() && tiles.size() >= static_cast<std::size_t>(tiles_u) * static_cast<std::size_t>(tiles_v);
}
}  // namespace

int RunMapShow(const GlobalOptions& options, const MapShowOptions& show) {
  const auto start = Clock::now();
  TwinClient twin(options.connect);
  const msg::MissionStatus status = twin.Status();  // proves a twin is there (else exit 3)
  const auto deadline = start + options.connect.timeout;
  // The tiles topic is transient-local: a new reader gets the latest version of every tile.
  // The twin writes no end marker, so the set counts as whole once it fills its rectangle and no
  // new tile came for kQuiet (250 ms: the twin publishes changed tiles every 250 ms, and history
  // replay on loopback takes milliseconds).
  constexpr auto kQuiet = std::chrono::milliseconds(250);
  Inbox<msg::CoverageTile> inbox(twin.participant());
  std::map<std::uint32_t, msg::CoverageTile> tiles;
  wire::ShardTileBoard shard_tiles;
  std::optional<msg::CoverageTile> first;
  std::size_t ignored = 0;
  std::string first_error;
  auto last_new = Clock::now();
  while (Clock::now() < deadline) {
    for (auto& tile : inbox.WaitAndTake(std::chrono::milliseconds(50))) {
      if (tile.mission_id() != status.mission_id()) continue;
      if (const auto error = TileError(tile, first)) {
        if (ignored++ == 0) first_error = *error;
        continue;
      }
      if (!first) first = tile;
      // A sharded twin's shards each write their cells of a tile: merged pixel by pixel.
      if (auto merged = shard_tiles.Update(tile)) tiles[tile.tile_id()] = std::move(*merged);
      last_new = Clock::now();
    }
    if (TilesComplete(tiles) && Clock::now() - last_new >= kQuiet) break;
  }
  if (ignored > 0) {
    std::cerr << "swarmtwin: map show: ignored " << ignored << " malformed coverage tiles; the first: "
              << first_error << "\n";
  }
  if (tiles.empty()) {
    throw Error(ErrorCode::kTimeout, "no coverage tiles of mission " + std::to_string(status.mission_id()) +
                                         " arrived on swarmtwin/twin/coverage_tile from " +
                                         DescribeConnection(options.connect) + " in time");
  }
  if (!TilesComplete(tiles)) {
    std::cerr << "swarmtwin: map show: only " << tiles.size()
              << " coverage tiles arrived in time; missing tiles are shown as no cell\n";
  }
  const CoverageMap::Raster raster = AssembleTiles(tiles);
  if (options.json) {
    json values = json::array();
    for (const float v : raster.values) values.push_back(v < 0.0f ? json(nullptr) : json(v));
    PrintJson({{"mission_id", status.mission_id()}, {"nu", raster.nu}, {"nv", raster.nv},
               {"pixel_m", raster.pixel_m}, {"row_major", "u fastest, v from 0 up"}, {"values", values}});
    return kExitOk;
  }
  HeatMapOptions style;
  style.ansi = !show.ascii && isatty(STDOUT_FILENO);
  style.max_columns = show.columns > 0 ? show.columns : TerminalColumns();
  std::cout << Format("mission %u, %s, coverage %s of %u cells\n", status.mission_id(),
                      PhaseName(status.phase()).c_str(), Percent(status.coverage_fraction()).c_str(),
                      status.total_cells())
            << RenderHeatMap(raster, style);
  return kExitOk;
}

namespace {
std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}
}  // namespace

int RunReport(const GlobalOptions& options, const ReportOptions& report_options) {
  // Local inputs first: a wrong file is a bad argument (exit 2), found before any DDS traffic.
  const Scenario scenario = LoadScenarioFile(report_options.scenario_file);
  const SimResult sim = LoadSimResultFile(report_options.sim_result_file);
  const auto surface = BuildSurface(scenario.site);

  TwinClient twin(options.connect);
  ReportInputs inputs;
  inputs.scenario = &scenario;
  inputs.scenario_file = report_options.scenario_file;
  inputs.surface = surface.get();
  inputs.sim = &sim;
  inputs.sim_result_file = report_options.sim_result_file;
  inputs.twin.status = twin.Status();
  const TwinClient::Robots robots = twin.RobotList();
  inputs.twin.robots = robots.robots;
  inputs.twin.robots_lost = robots.lost;
  inputs.twin.sources = twin.Sources();
  const std::string ot = twin.MapExport();
  inputs.generated_utc = UtcNow();

  // The exported map, loaded back into a map of the scenario: proves the file fits the scenario
  // and gives the raster for the picture.
  CoverageMap map(*surface, scenario.config.coverage);
  {
    std::istringstream in(ot);
    try {
      map.RaiseFromOt(in);
    } catch (const Error& e) {
      throw Error(ErrorCode::kInternal, "the twin's coverage map does not fit scenario " +
                                            report_options.scenario_file + ": " + e.what());
    }
  }
  inputs.ot_covered_fraction = map.covered_fraction();
  const json report = BuildReport(inputs);

  std::filesystem::create_directories(report_options.out_dir);
  const std::filesystem::path dir(report_options.out_dir);
  WriteFileAtomically((dir / "coverage.ot").string(), ot);

  SvgInputs svg;
  svg.title = Format("%s, mission %u: %s, coverage %.1f %%, %d of %zu sources found", scenario.site.name.c_str(),
                     inputs.twin.status.mission_id(), PhaseName(inputs.twin.status.phase()).c_str(),
                     100.0 * inputs.twin.status.coverage_fraction(),
                     report.at("sources_summary").at("found").get<int>(),
                     scenario.config.mission.ground_truth_uv_S.size());
  svg.u_length_m = surface->u_length_m();
  svg.v_length_m = surface->v_length_m();
  svg.wraps_u = surface->wraps_u();
  svg.obstacles = scenario.site.obstacles;
  const CoverageMap::Raster raster = map.Unrolled(scenario.config.coverage.resolution_m);
  svg.raster = &raster;
  svg.robots = &sim.robots;
  svg.truth_uv_S = scenario.config.mission.ground_truth_uv_S;
  svg.covered_threshold = scenario.config.coverage.covered_threshold;
  std::vector<Uv> found;
  for (const auto& s : inputs.twin.sources) found.emplace_back(s.uv().u_m(), s.uv().v_m());
  const SourceMatching matching = MatchSources(*surface, svg.truth_uv_S, found,
                                               scenario.config.mission.source_match_radius_m);
  for (std::size_t f = 0; f < found.size(); ++f) {
    SvgFoundSource entry{.source_id = inputs.twin.sources[f].source_id(), .uv_S = found[f], .truth_index = {}};
    for (std::size_t t = 0; t < matching.per_truth.size(); ++t) {
      if (matching.per_truth[t].found == f) entry.truth_index = t;
    }
    // A duplicate confirmation near a true source is still drawn joined to it.
    if (!entry.truth_index) {
      const bool unmatched = std::find(matching.unmatched.begin(), matching.unmatched.end(), f) !=
                             matching.unmatched.end();
      if (!unmatched) {
        double best = 1e300;
        for (std::size_t t = 0; t < svg.truth_uv_S.size(); ++t) {
          const double d = surface->Distance(svg.truth_uv_S[t], found[f]);
          if (d < best) {
            best = d;
            entry.truth_index = t;
          }
        }
      }
    }
    svg.found.push_back(entry);
  }
  WriteFileAtomically((dir / "surface.svg").string(), SurfaceSvg(svg));
  WriteFileAtomically((dir / "report.json").string(), report.dump(2) + "\n");

  if (options.json) {
    PrintJson(report);
  } else {
    PrintReport(report, std::cout);
    std::cout << "\nwrote " << (dir / "report.json").string() << ", " << (dir / "coverage.ot").string()
              << ", " << (dir / "surface.svg").string() << '\n';
  }
  return kExitOk;
}

}  // namespace swarmtwin::cli
