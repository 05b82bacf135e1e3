// swarmtwin-twin: the twin service of one mission. See twin/service/README.md.
#include "services/common/command_line.hpp"
#include "services/dds/shutdown.hpp"
#include "services/scenario/site.hpp"
#include "twin/service/twin_service.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

using namespace swarmtwin;

int main(int argc, char** argv) {
  ShutdownSignal::Install();
  CLI::App app{
      "swarmtwin-twin: the digital twin of one inspection mission. Ingests robot states, vibration\n"
      "samples and source reports over DDS; keeps the coverage certainty map (OctoMap), confirmed\n"
      "sources and robot registry; publishes mission status, sources and coverage tiles; answers\n"
      "queries; checkpoints to --state-dir and resumes from it. Stops on SIGINT/SIGTERM."};
  std::string scenario_path;
  std::uint32_t mission_id = 1;
  std::string state_dir;
  bool no_restore = false;
  double checkpoint_period_s = 10.0;
  double lease_s = 5.0;
  std::string security_dir;
  std::string shard = "0/1";
  bool shared_memory = false;
  std::string history_file;
  double seek_interval_s = 30.0;
  OperationsParams operations;
  double operations_period_s = 0.1;
  app.add_option("--scenario", scenario_path, "scenario JSON (surface, obstacles, coverage map, ground truth)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--mission-id", mission_id, "mission id; records of other missions are rejected")
      ->capture_default_str();
  app.add_option("--state-dir", state_dir, "folder for checkpoints (none: no checkpoints)");
  app.add_flag("--no-restore", no_restore, "start empty even if --state-dir holds checkpoints");
  app.add_option("--checkpoint-period", checkpoint_period_s, "seconds between checkpoints")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--lease", lease_s, "seconds of silence after which a robot is LOST")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--security", security_dir,
                 "DDS Security: the mission PKI of scripts/make-pki (default: $SWARMTWIN_SECURITY_DIR; "
                 "none: security off); the twin uses its identity 'twin'");
  app.add_option("--shard", shard,
                 "K/M: be shard K of a twin sharded by region into M strips along u; hold, count and "
                 "export only the cells of strip K (SCALE.md; operators' clients merge the shards)")
      ->capture_default_str();
  // Off by default: the twin is the process that restarts from its checkpoints after a crash, and
  // a restarted Fast DDS 2.9 process can stay cut off from its shared-memory peers (RELIABILITY.md,
  // "What was found", 8). UDP on loopback carries the twin's traffic (BENCHMARKS.md a).
  app.add_flag("--shared-memory", shared_memory,
               "also exchange data over shared memory (faster on one host; a twin restarted after "
               "SIGKILL may then stay cut off, RELIABILITY.md)");
  app.add_option("--history", history_file,
                 "the mission's recording (swarmtwin-recorder --out): answer queries --at T from it")
      ->check(CLI::ExistingFile);
  app.add_option("--seek-interval", seek_interval_s, "mission seconds between the history's seek points")
      ->check(CLI::Range(0.1, 1e6))
      ->capture_default_str();
  app.add_option("--alarm-stuck", operations.stuck_s,
                 "alarm: a robot that should move and moved under 2 cm in this many mission seconds is stuck")
      ->check(CLI::Range(0.1, 1e6))
      ->capture_default_str();
  app.add_option("--alarm-stall", operations.stall_s,
                 "alarm: coverage not rising for this many mission seconds while the mission runs")
      ->check(CLI::Range(0.1, 1e6))
      ->capture_default_str();
  app.add_option("--alarm-rejections", operations.rejection_rate_per_s,
                 "alarm: records rejected faster than this per second (over 10 s)")
      ->check(CLI::Range(0.001, 1e9))
      ->capture_default_str();
  app.add_option("--operations-period", operations_period_s,
                 "seconds between evaluations of events and alarms (a larger value costs less and tells later)")
      ->check(CLI::Range(0.01, 1e6))
      ->capture_default_str();
  app.add_option("--command-timeout", operations.commands.acknowledge_timeout_s,
                 "seconds the live robots have to show a command in their state before its verification times out")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  if (const auto code = ParseCommandLine(app, argc, argv)) return *code;

  try {
    // The twin reads only the mission site of the scenario: it knows what robots report, never
    // the simulator's field or the robots' settings.
    const MissionSite site = LoadMissionSiteFile(scenario_path);
    const auto surface = BuildSurface(site);
    TwinModelParams params;
    params.mission_id = MissionId(mission_id);
    params.coverage = site.coverage;
    params.coverage.shard = ParseShard(shard);
    params.completion_coverage = site.completion_coverage;
    params.ground_truth_uv_S = site.ground_truth_uv_S;
    params.robots.lease = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(lease_s));

    twin::TwinServiceOptions options;
    if (!state_dir.empty()) options.state_dir = state_dir;
    options.restore = !no_restore;
    options.checkpoint_period = std::chrono::milliseconds(static_cast<int64_t>(checkpoint_period_s * 1000));
    if (!history_file.empty()) options.history_file = history_file;
    options.history_seek_interval_s = seek_interval_s;
    options.operations = operations;
    options.operations_period = std::chrono::milliseconds(static_cast<int64_t>(operations_period_s * 1000));

    swarmtwin::dds::Participant participant(swarmtwin::dds::ParticipantOptions{
        .name = "swarmtwin-twin", .security_dir = security_dir, .identity = "twin", .shared_memory = shared_memory});
    twin::TwinService service(participant, *surface, params, options);
    const MissionStatus status = service.status();
    std::fprintf(stderr,
                 "swarmtwin-twin: mission %u, shard %d of %d, scenario '%s', %zu coverage cells, domain %d; "
                 "waiting for robots%s\n",
                 mission_id, status.shard.index, status.shard.count, site.name.c_str(), status.total_cells,
                 participant.domain_id(),
                 participant.secure() ? " (DDS Security on)" : "");
    service.RunUntilShutdown();
    std::fprintf(stderr, "swarmtwin-twin: stopped (signal %d), coverage %.1f %%\n",
                 ShutdownSignal::signal_number(), 100.0 * service.status().coverage_fraction);
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-twin: %s\n", e.what());
    return ExitCodeFor(e);
  }
}
