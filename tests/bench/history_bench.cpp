// swarmtwin-bench-history: what a recording costs to read back (BENCHMARKS.md h.): its samples
// and bytes per sample, the offline replay into the twin model (samples/s), building the seek
// points, and the model at T for T across the mission, with the seek points in memory and loaded
// from the .seek file. Prints one JSON object on stdout.
#include "services/common/command_line.hpp"
#include "services/scenario/site.hpp"
#include "twin/history/mission_history.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

using namespace swarmtwin;
using Clock = std::chrono::steady_clock;

namespace {
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmtwin-bench-history: reads a recording back: offline replay, seek points, the model at T"};
  std::string file;
  std::string scenario;
  std::uint32_t mission_id = 1;
  double seek_interval_s = 30;
  int points = 5;
  app.add_option("file", file, "the recording")->required()->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario, "the mission's scenario")->required()->check(CLI::ExistingFile);
  app.add_option("--mission-id", mission_id)->capture_default_str();
  app.add_option("--seek-interval", seek_interval_s, "mission seconds between seek points")->capture_default_str();
  app.add_option("--points", points, "how many mission times T to ask for")->check(CLI::Range(1, 100))->capture_default_str();
  if (const auto code = ParseCommandLine(app, argc, argv)) return *code;
  try {
    const MissionSite site = LoadMissionSiteFile(scenario);
    const auto surface = BuildSurface(site);
    TwinModelParams params;
    params.mission_id = MissionId(mission_id);
    params.coverage = site.coverage;
    params.completion_coverage = site.completion_coverage;

    auto t0 = Clock::now();
    const history::RecordingFile recording(file);
    const double open_s = Since(t0);
    std::uint64_t batches = 0;
    std::uint64_t samples = 0;
    std::uint64_t messages = 0;
    // This pass reads, decompresses and decodes every message (RecordingFile decodes each once):
    // the part of a replay before the model.
    t0 = Clock::now();
    recording.ForEach([&](const history::Recorded& r) {
      ++messages;
      if (const auto* b = std::get_if<msg::VibrationSampleBatch>(r.decoded)) {
        ++batches;
        samples += b->samples().size();
      }
      return true;
    });
    const double decode_s = Since(t0);
    const auto bytes = std::filesystem::file_size(file);

    std::filesystem::remove(file + ".seek");
    const twin::MissionHistory plain(recording, *surface, params, {.seek_interval_s = seek_interval_s, .use_seek_file = false});
    twin::FeedCounts counts;
    t0 = Clock::now();
    const auto replayed = plain.Replay(&counts);
    const double replay_s = Since(t0);

    t0 = Clock::now();
    const twin::MissionHistory built(recording, *surface, params, {.seek_interval_s = seek_interval_s});
    const double build_s = Since(t0);
    t0 = Clock::now();
    const twin::MissionHistory loaded(recording, *surface, params, {.seek_interval_s = seek_interval_s});
    const double load_s = Since(t0);

    nlohmann::json at = nlohmann::json::array();
    for (int k = 0; k < points; ++k) {
      const double t = built.end_s() * (k + 0.5) / points;
      twin::FeedCounts fed;
      t0 = Clock::now();
      const auto model = built.At(t, &fed);
      const double in_memory_s = Since(t0);
      t0 = Clock::now();
      const auto again = loaded.At(t);
      const double from_file_s = Since(t0);
      at.push_back({{"t_s", t}, {"s", in_memory_s}, {"from_seek_file_s", from_file_s}, {"samples_fed", fed.samples},
                    {"same", model->ExportOt() == again->ExportOt()}});
    }
    std::printf("%s\n", nlohmann::json{{"file", file},
                                       {"bytes", bytes},
                                       {"messages", messages},
                                       {"batches", batches},
                                       {"samples", samples},
                                       {"bytes_per_sample", samples > 0 ? static_cast<double>(bytes) / samples : 0.0},
                                       {"open_s", open_s},
                                       {"decode_s", decode_s},
                                       {"decode_samples_per_s", decode_s > 0 ? samples / decode_s : 0.0},
                                       {"replay_s", replay_s},
                                       {"replay_samples", counts.samples},
                                       {"replay_rejected", counts.rejected},
                                       {"replay_samples_per_s", replay_s > 0 ? counts.samples / replay_s : 0.0},
                                       {"covered_cells", replayed->status().covered_cells},
                                       {"end_s", built.end_s()},
                                       {"seek_points", built.seek_points()},
                                       {"seek_build_s", build_s},
                                       {"seek_load_s", load_s},
                                       {"seek_loaded", loaded.seek_source()},
                                       {"at", at}}
                                .dump()
                                .c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-bench-history: %s\n", e.what());
    return 1;
  }
}
