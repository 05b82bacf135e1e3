// swarmtwin-sim: a simulated swarm running the paper's inspection algorithm over DDS.
#include "services/common/atomic_file.hpp"
#include "services/common/command_line.hpp"
#include "services/dds/security.hpp"
#include "services/dds/shutdown.hpp"
#include "services/sim/scenario.hpp"
#include "services/sim/dds_transport.hpp"
#include "services/sim/mission.hpp"
#include "services/sim/result_json.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

namespace swarmtwin::sim {
namespace {

struct Options {
  std::string scenario_path;
  std::uint32_t mission_id{1};
  std::optional<std::uint64_t> seed;
  std::optional<int> robots;
  std::vector<std::uint32_t> local_robots;
  std::optional<double> real_time_factor;
  std::optional<double> time_limit_s;
  std::string result_path;
  std::string replica_path;
  double wait_for_twin_s{0.0};
  int twin_shards{1};  // status writers to wait for: the shards of a twin sharded by region
  double linger_s{0.0};
  double progress_every_s{300.0};
  std::string security_dir;
};

void WriteResult(const MissionResult& result, const std::string& path) {
  WriteFileAtomically(path, ToJson(result).dump(1) + "\n");
}

int Run(const Options& options) {
  Scenario scenario = LoadScenarioFile(options.scenario_path);
  MissionConfig config = scenario.config;
  if (options.seed) config.mission.seed = *options.seed;
  if (options.robots) config.mission.robot_count = *options.robots;
  if (options.real_time_factor) config.mission.real_time_factor = *options.real_time_factor;
  if (options.time_limit_s) config.mission.time_limit_s = *options.time_limit_s;
  for (std::uint32_t id : options.local_robots) config.mission.local_robots.emplace_back(id);
  config.mission.Validate();
  const auto surface = BuildSurface(scenario.site);
  const auto field = BuildField(scenario, *surface);

  std::vector<RobotId> robots = config.mission.local_robots;
  if (robots.empty()) {
    for (int i = 1; i <= config.mission.robot_count; ++i) robots.emplace_back(static_cast<std::uint32_t>(i));
  }

  // With DDS Security every robot is a participant of its own, with robot N's identity and
  // writing in partition robot/N (services/dds/partitions.hpp); the first also reads for all.
  std::vector<std::unique_ptr<dds::Participant>> robot_participants;
  std::map<RobotId, dds::Participant*> own;
  if (dds::SecurityDir(options.security_dir)) {
    for (const RobotId robot : robots) {
      const std::string identity = "robot-" + std::to_string(robot.value());
      robot_participants.push_back(std::make_unique<dds::Participant>(dds::ParticipantOptions{
          .name = "swarmtwin-sim " + identity, .security_dir = options.security_dir, .identity = identity}));
      own[robot] = robot_participants.back().get();
    }
  }
  std::unique_ptr<dds::Participant> shared;
  if (robot_participants.empty()) {
    shared = std::make_unique<dds::Participant>(dds::ParticipantOptions{.name = "swarmtwin-sim"});
  }
  dds::Participant& participant = shared ? *shared : *robot_participants.front();
  if (options.wait_for_twin_s > 0.0) {
    dds::Reader<msg::MissionStatus> status(participant);
    if (!status.WaitForMatch(options.twin_shards,
                             std::chrono::milliseconds(static_cast<int64_t>(options.wait_for_twin_s * 1000)))) {
      throw Error(ErrorCode::kTimeout, "not " + std::to_string(options.twin_shards) +
                                           " twin (swarmtwin/twin/status writer) on domain " +
                                           std::to_string(participant.domain_id()) + " within " +
                                           std::to_string(options.wait_for_twin_s) + " s (" +
                                           std::to_string(status.matched()) + " appeared)");
    }
  }
  DdsSwarmTransport transport(participant, *surface, robots,
                              DdsTransportOptions{.mission_id = options.mission_id, .robot_participants = own});
  Mission mission(*surface, *field, config, transport);
  double next_progress_s = 0.0;
  mission.SetTickHook([&](const TickReport& tick) {
    if (tick.time_s >= next_progress_s) {
      std::fprintf(stderr, "swarmtwin-sim: t = %7.0f s, coverage %5.1f %%\n", tick.time_s,
                   100.0 * tick.covered_fraction);
      next_progress_s += options.progress_every_s;
    }
  });
  std::fprintf(stderr, "swarmtwin-sim: scenario '%s', %zu of %d robots, seed %llu, mission %u, domain %d\n",
               scenario.site.name.c_str(), robots.size(), config.mission.robot_count,
               static_cast<unsigned long long>(config.mission.seed), options.mission_id,
               participant.domain_id());
  const auto wall_start = std::chrono::steady_clock::now();
  while (!ShutdownSignal::requested() && mission.Step()) {
    if (config.mission.real_time_factor > 0.0) {
      const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(mission.time_s() / config.mission.real_time_factor));
      std::this_thread::sleep_until(due);
    }
  }
  const MissionResult result = mission.Result();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::fprintf(stderr,
               "swarmtwin-sim: %s at t = %.0f s (coverage %.1f %%, %zu/%zu sources found), "
               "%.2f s wall, %.0fx real time\n",
               ShutdownSignal::requested() ? "interrupted" : "finished", result.end_time_s,
               100.0 * result.final_covered_fraction,
               static_cast<std::size_t>(std::count_if(result.sources.begin(), result.sources.end(),
                                                      [](const auto& s) { return s.found; })),
               result.sources.size(), wall_s, result.end_time_s / std::max(wall_s, 1e-9));
  if (!options.result_path.empty()) WriteResult(result, options.result_path);
  if (!options.replica_path.empty()) mission.replica().WriteOtFile(options.replica_path);
  if (!transport.WaitForAcknowledgments(std::chrono::seconds(10))) {
    std::fprintf(stderr, "swarmtwin-sim: not every reader acknowledged the last samples within 10 s\n");
  }
  if (options.linger_s > 0.0) {
    ShutdownSignal::WaitFor(std::chrono::milliseconds(static_cast<int64_t>(options.linger_s * 1000)));
  }
  return 0;
}

}  // namespace
}  // namespace swarmtwin::sim

int main(int argc, char** argv) {
  swarmtwin::ShutdownSignal::Install();
  swarmtwin::sim::Options options;
  CLI::App app{
      "swarmtwin-sim: simulated inchworm robots inspecting a surface with the paper's algorithm\n"
      "(Lévy walk, PSO with two-robot niches, directed walk, potential-field collision avoidance),\n"
      "in lockstep simulated time, publishing on the IDL topics exactly what real robots would."};
  app.add_option("--scenario", options.scenario_path, "scenario JSON")->required()->check(CLI::ExistingFile);
  app.add_option("--mission-id", options.mission_id, "mission id written on every sample")->capture_default_str();
  app.add_option("--seed", options.seed, "override the scenario's seed");
  app.add_option("--robots", options.robots, "override the number of robots")->check(CLI::Range(1, 1000));
  app.add_option("--robot-id", options.local_robots,
                 "simulate only these robots (repeatable; default: all). Run one process per robot, "
                 "each with the same scenario and seed and a real-time factor, for a swarm of "
                 "separate robot processes; their missions are then not lockstep, as with real robots.");
  app.add_option("--real-time-factor", options.real_time_factor,
                 "simulated seconds per wall second (0: as fast as possible)")->check(CLI::Range(0.0, 1e6));
  app.add_option("--time-limit", options.time_limit_s, "mission time limit, s")->check(CLI::Range(1.0, 1e7));
  app.add_option("--result", options.result_path, "write the mission result as JSON to this file");
  app.add_option("--replica-out", options.replica_path,
                 "write the robots' coverage replica as an OctoMap .ot file at the end");
  app.add_option("--wait-for-twin", options.wait_for_twin_s,
                 "wait up to this many seconds for a twin before starting (0: do not wait)")
      ->capture_default_str();
  app.add_option("--twin-shards", options.twin_shards,
                 "with --wait-for-twin: wait for this many twins' status writers (a sharded twin's M "
                 "shards: a shard that matches after the start misses what the robots' history no longer holds)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--linger", options.linger_s,
                 "keep the robots' writers (and their history) alive this long after the mission")
      ->capture_default_str();
  app.add_option("--progress-every", options.progress_every_s, "mission seconds between progress lines")
      ->capture_default_str();
  app.add_option("--security", options.security_dir,
                 "DDS Security: the mission PKI of scripts/make-pki (default: $SWARMTWIN_SECURITY_DIR; "
                 "none: security off); robot N uses its identity robot-N");
  if (const auto code = swarmtwin::ParseCommandLine(app, argc, argv)) return *code;
  try {
    return swarmtwin::sim::Run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmtwin-sim: %s\n", e.what());
    return swarmtwin::ExitCodeFor(e);
  }
}
