// swarmtwin: the operator CLI of the swarmtwin digital twin. See clients/cli/README.md.
#include "clients/cli/commands.hpp"
#include "clients/cli/operations.hpp"
#include "clients/cli/history_twin.hpp"
#include "clients/cli/replay.hpp"
#include "services/common/command_line.hpp"
#include "services/dds/shutdown.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>

using namespace swarmtwin;
using namespace swarmtwin::cli;

namespace {
constexpr const char* kDescription =
    "swarmtwin: the operator's command line for a running swarmtwin digital twin.\n"
    "\n"
    "The twin (swarmtwin-twin) keeps the authoritative picture of an inspection mission: the\n"
    "coverage certainty map of the spacecraft surface, the failure sources the robots confirmed and\n"
    "every robot's state. This tool asks it over DDS (the same loopback profile and domain as the\n"
    "twin: $SWARMTWIN_DDS_PROFILE, $SWARMTWIN_DOMAIN_ID, or --profile / --domain) and prints tables,\n"
    "or JSON with --json. Surface coordinates are metres: u = arc length around the cylinder,\n"
    "v = axial position.";

constexpr const char* kFooter =
    "\nExamples:\n"
    "  swarmtwin status                      phase, coverage, sources, robots of the mission\n"
    "  swarmtwin watch --until-complete      live progress; exits 0 at COMPLETE, 1 if ABORTED\n"
    "  swarmtwin robots --json               every robot's state as JSON\n"
    "  swarmtwin sources                     the confirmed failure sources\n"
    "  swarmtwin coverage at 2.0 3.0         certainty of the cell at u = 2 m, v = 3 m\n"
    "  swarmtwin coverage region 0 1 0 1     coverage of the square u, v in [0, 1] m\n"
    "  swarmtwin coverage least --k 3        the 3 least covered 0.5 m windows\n"
    "  swarmtwin map export coverage.ot      the coverage map as an OctoMap file (octovis, convert_octree)\n"
    "  swarmtwin map show                    the unrolled surface as a heat map in the terminal\n"
    "  swarmtwin command pause               pause the robots (resume, abort, start likewise)\n"
    "  swarmtwin report --sim-result missions/x/sim-result.json \\\n"
    "      --scenario config/scenarios/scenario-1.json --out missions/x\n"
    "                                        report.json, coverage.ot, surface.svg and tables\n"
    "  swarmtwin status --at 600             the mission at t = 600 s (a twin with --history FILE)\n"
    "  swarmtwin sources --recording missions/x/mission.mcap --at 600\n"
    "                                        the same from the recording alone\n"
    "  swarmtwin replay missions/x/mission.mcap --max-rate\n"
    "                                        a recorded mission back onto DDS, for a fresh twin\n"
    "\n"
    "Run 'swarmtwin COMMAND --help' for a command's options. Global options (--json, --timeout,\n"
    "--domain, --profile) may stand before or after the command.\n"
    "\n"
    "Exit codes: 0 ok; 1 the twin refused the request (its message is printed), the mission was\n"
    "ABORTED (watch --until-complete), or a file could not be written; 2 bad arguments or input\n"
    "files; 3 no twin answered within --timeout; 130 interrupted.\n";
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "swarmtwin"};
  app.footer(kFooter);
  app.require_subcommand(1);
  app.fallthrough();

  GlobalOptions global;
  double timeout_s = 5.0;
  std::string profile;
  int domain = -1;
  app.add_flag("--json", global.json, "print JSON instead of tables (watch: one JSON object per line)");
  auto* timeout_option =
      app.add_option("--timeout", timeout_s,
                     "seconds to wait for the twin's answer (watch: bounds the whole watch)")
          ->check(CLI::Range(0.01, 1e6))
          ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default: $SWARMTWIN_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--profile", profile,
                 "Fast DDS XML profile (default: $SWARMTWIN_DDS_PROFILE, else config/dds/fastdds-loopback.xml)")
      ->check(CLI::ExistingFile);
  double at_s = 0;
  auto* at_option = app.add_option("--at", at_s,
                                   "status, robots, sources, map export, coverage: the mission at this mission time (s), "
                                   "rebuilt by a twin started with --history FILE")
                        ->check(CLI::Range(0.0, 1e9));
  std::string recording;
  auto* recording_option =
      app.add_option("--recording", recording,
                     "with status, robots, sources, map export, coverage: ask a private twin started on this recording "
                     "(at --at T, else its end) instead of a running one")
          ->check(CLI::ExistingFile);
  std::string security_dir;
  std::string identity;
  app.add_option("--security", security_dir,
                 "DDS Security: the mission PKI of scripts/make-pki (default: $SWARMTWIN_SECURITY_DIR; none: off)");
  app.add_option("--identity", identity,
                 "the identity in that PKI, operator-K or monitor-K (default: $SWARMTWIN_SECURITY_IDENTITY)");

  auto* status = app.add_subcommand("status", "mission phase, coverage, sources, robots and sample counters");
  status->footer("\nExample: swarmtwin status --json");

  WatchOptions watch;
  auto* watch_cmd = app.add_subcommand("watch", "live mission progress until Ctrl-C, --timeout or --until-complete");
  watch_cmd->add_flag("--until-complete", watch.until_complete,
                      "exit 0 when the mission is COMPLETE, 1 when it is ABORTED");
  watch_cmd->add_option("--interval", watch.interval_s, "least seconds between plain lines when piped")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  watch_cmd->footer(
      "\nShows a bar towards the coverage threshold, the sources found, the robots by control state,\n"
      "lost robots, the mission time and the phase, from the twin's status and source topics.\n"
      "On a terminal the block is redrawn in place; piped, it prints one plain line per update (at\n"
      "most one per --interval, and at every phase change and new source); --json prints one JSON\n"
      "object per update. --timeout bounds the whole watch (exit 3 if --until-complete did not see\n"
      "the end by then); without it the watch runs on, but reports no twin (exit 3) if no status\n"
      "arrives within 5 s.\n"
      "\nExample: swarmtwin watch --until-complete --timeout 3600");

  auto* robots = app.add_subcommand("robots", "every robot the twin knows: state, position, partner, link");
  robots->footer("\nExample: swarmtwin robots");
  auto* sources = app.add_subcommand("sources", "the failure sources the twin confirmed");
  sources->footer("\nExample: swarmtwin sources --json");

  auto* map = app.add_subcommand("map", "the coverage map: export it, or show it in the terminal");
  map->require_subcommand(1);
  map->footer("\nExamples: swarmtwin map export coverage.ot; swarmtwin map show");
  std::string map_file;
  auto* map_export = map->add_subcommand(
      "export", "write the coverage map as an OctoMap .ot file (atomically: a temporary file, then renamed)");
  map_export->add_option("FILE", map_file, "output file, e.g. coverage.ot")->required();
  map_export->footer("\nExample: swarmtwin map export coverage.ot && convert_octree coverage.ot copy.ot");
  MapShowOptions show;
  auto* map_show = map->add_subcommand("show", "the unrolled surface as a heat map in the terminal");
  map_show->add_flag("--ascii", show.ascii, "ASCII shades even on a terminal");
  map_show->add_option("--columns", show.columns, "width to fit (default: the terminal's, else 80)")
      ->check(CLI::Range(20, 1000));
  map_show->footer(
      "\nu runs right, v up, two characters per 10 cm cell. On a terminal: ANSI 256-colour blocks\n"
      "(dark purple = never seen, yellow = certain); piped or with --ascii: the shades \" .:-=+*#%@\"\n"
      "for certainty 0 to 1 and XX for obstacles. Read from the twin's coverage tile topic\n"
      "(transient-local: the whole map arrives at once). --json prints the raster instead.\n"
      "\nExample: swarmtwin map show --ascii | less");

  auto* coverage = app.add_subcommand("coverage", "coverage certainty at a point, of a region, least covered");
  coverage->require_subcommand(1);
  coverage->footer(
      "\nExamples: swarmtwin coverage at 2.0 3.0; swarmtwin coverage region 0 1 0 1;\n"
      "          swarmtwin coverage least --k 3");
  double u = 0.0, v = 0.0;
  auto* at = coverage->add_subcommand("at", "certainty of the coverage cell at surface point (U, V) metres");
  at->add_option("U", u, "u (m), arc length")->required();
  at->add_option("V", v, "v (m), axial position")->required();
  at->footer("\nExample: swarmtwin coverage at 2.0 3.0");
  double u0 = 0.0, u1 = 0.0, v0 = 0.0, v1 = 0.0;
  auto* region = coverage->add_subcommand("region", "covered fraction and mean certainty of u in [U0, U1], v in [V0, V1]");
  region->add_option("U0", u0, "u min (m)")->required();
  region->add_option("U1", u1, "u max (m)")->required();
  region->add_option("V0", v0, "v min (m)")->required();
  region->add_option("V1", v1, "v max (m)")->required();
  region->footer("\nExample: swarmtwin coverage region 0 2 0 2");
  std::uint32_t k = 5;
  double window_m = 0.0;
  auto* least = coverage->add_subcommand("least", "the k least covered square windows, least first");
  least->add_option("--k", k, "how many windows")->check(CLI::Range(1, 64))->capture_default_str();
  least->add_option("--window", window_m, "window edge in metres (default: the twin's, 0.5 m)")
      ->check(CLI::Range(0.01, 1000.0));
  least->footer("\nExample: swarmtwin coverage least --k 3 --window 1.0");

  std::string action;
  auto* command = app.add_subcommand(
      "command", "send a mission command: pause or resume the robots, abort the mission, start it");
  command->add_option("ACTION", action, "pause, resume, abort or start")
      ->required()
      ->check(CLI::IsMember({"pause", "resume", "abort", "start"}));
  CommandOptions command_how;
  bool no_wait = false;
  command->add_flag("--no-wait", no_wait, "return once the twin applied it, without waiting for the robots");
  command->add_option("--as", command_how.user, "who commands, for the event log (default: $USER)");
  command->footer("\nWaits until every live robot shows the command in its state (the twin verifies it), printing\n"
                  "each stage: received, authorized, applied, acknowledged, complete; exit 1 if it failed or timed out.\n"
                  "Example: swarmtwin command pause; swarmtwin command resume --no-wait");
  auto* commands_cmd = app.add_subcommand("commands", "the latest commands and the stages of their verification");

  EventsOptions events;
  double events_since_s = 0;
  std::string events_severity;
  auto* events_cmd = app.add_subcommand("events", "the mission's events: phases, robots lost, sources, commands, alarms");
  events_cmd->add_flag("--follow,-f", events.follow, "print new events as they come, until Ctrl-C or --timeout");
  auto* since_option = events_cmd->add_option("--since", events_since_s, "only events at or after this mission time (s)")
                           ->check(CLI::Range(0.0, 1e9));
  auto* severity_option =
      events_cmd->add_option("--severity", events_severity, "only events at least this severe: info, watch, warning, critical");
  events_cmd->footer("\nExample: swarmtwin events --follow --severity warning");

  auto* alarms_cmd = app.add_subcommand("alarms", "the mission's alarms; acknowledge or shelve one (operators)");
  std::string alarm_action;
  std::uint64_t alarm_id = 0;
  std::string alarm_user;
  for (const char* name : {"ack", "shelve", "unshelve"}) {
    auto* sub = alarms_cmd->add_subcommand(name, std::string(name == std::string("ack") ? "acknowledge" : name) + " alarm ID");
    sub->add_option("ID", alarm_id, "the alarm's id (swarmtwin alarms)")->required();
    sub->add_option("--as", alarm_user, "who acts, for the event log (default: $USER)");
    sub->callback([&alarm_action, name] { alarm_action = name; });
  }
  alarms_cmd->footer("\nAn alarm stays listed until its condition cleared and an operator acknowledged it.\n"
                     "Example: swarmtwin alarms; swarmtwin alarms ack 3");

  ReportOptions report;
  auto* report_cmd = app.add_subcommand("report", "the mission report: report.json, coverage.ot, surface.svg and tables");
  report_cmd->add_option("--sim-result", report.sim_result_file, "swarmtwin-sim --result file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  report_cmd->add_option("--scenario", report.scenario_file, "the mission's scenario file")
      ->required()
      ->check(CLI::ExistingFile);
  report_cmd->add_option("--out", report.out_dir, "output folder (created if missing)")->required();
  report_cmd->footer(
      "\nQueries the running twin (status, sources, robots, map export) and sets what it knows against\n"
      "the scenario's ground truth and the simulator's result: sources found vs true (position, error,\n"
      "time found), the time to the coverage threshold, the time in each control state per robot and\n"
      "summed. Writes DIR/report.json, DIR/coverage.ot (the twin's OctoMap) and DIR/surface.svg (the\n"
      "unrolled surface: coverage, obstacles, robot tracks, true and found sources), and prints tables.\n"
      "\nExample: swarmtwin report --sim-result sim-result.json --scenario config/scenarios/scenario-1.json --out out");

  ReplayOptions replay;
  double from_s = 0;
  double to_s = 0;
  auto* replay_cmd = app.add_subcommand("replay", "write a recording's robot-side topics back onto DDS, for a fresh twin");
  replay_cmd->add_option("file", replay.file, "the recording (swarmtwin-recorder's MCAP file)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* rate_option = replay_cmd->add_option("--rate", replay.rate, "x real time, by the recorded receive times")
                          ->check(CLI::Range(0.001, 1e6))
                          ->capture_default_str();
  replay_cmd->add_flag("--max-rate", replay.max_rate, "as fast as the readers acknowledge")->excludes(rate_option);
  auto* from_option = replay_cmd->add_option("--from", from_s, "start at this mission time (s)")->check(CLI::Range(0.0, 1e9));
  auto* to_option = replay_cmd->add_option("--to", to_s, "stop after this mission time (s)")->check(CLI::Range(0.0, 1e9));
  replay_cmd->add_option("--topics", replay.topics,
                         "topic names to replay (default: swarmtwin/robot/state, swarmtwin/robot/samples, "
                         "swarmtwin/robot/source_report, swarmtwin/mission/command: what a twin reads)");
  replay_cmd->footer(
      "\nThe records keep their robot ids and sequence numbers; start the twin with the recording's mission\n"
      "id (swarmtwin-twin --mission-id N) and a fresh --state-dir. Mission time is the recording's mission\n"
      "clock: the latest mission time of the robot-side records before a message.\n"
      "\nExample: swarmtwin replay missions/x/mission.mcap --max-rate");

  std::string recording_file;
  auto* recording_cmd = app.add_subcommand("recording", "what a recording holds: chunks, messages per topic, metadata");
  recording_cmd->add_option("file", recording_file, "the recording (MCAP)")->required()->check(CLI::ExistingFile);

  if (const auto code = ParseCommandLine(app, argc, argv)) return *code;

  global.connect.timeout = std::chrono::milliseconds(static_cast<long long>(std::ceil(timeout_s * 1000.0)));
  global.timeout_given = timeout_option->count() > 0;
  global.connect.profile_file = profile;
  global.connect.domain_id = domain;
  if (at_option->count() > 0 || recording_option->count() > 0) {
    // map show draws the live coverage tiles (a topic, not a query): the map at T is map export.
    if (*watch_cmd || *command || *report_cmd || *replay_cmd || *recording_cmd || *map_show || *events_cmd ||
        *alarms_cmd || *commands_cmd) {
      std::cerr << "swarmtwin: --at and --recording apply to status, robots, sources, map export and coverage only "
                   "(the map at T: swarmtwin map export FILE.ot --at T)\n";
      return kExitBadArguments;
    }
    // Without --at, a recording answers for its end (any time past it is the end).
    global.connect.at_mission_time_s = at_option->count() > 0 ? at_s : 1e9;
  }
  // Every participant of this process reads the PKI from the environment (services/dds/security.hpp).
  if (!security_dir.empty()) setenv("SWARMTWIN_SECURITY_DIR", security_dir.c_str(), 1);
  if (!identity.empty()) setenv("SWARMTWIN_SECURITY_IDENTITY", identity.c_str(), 1);

  // watch stops cleanly on Ctrl-C; the signal mask must be set before DDS starts its threads.
  if (*watch_cmd || *replay_cmd || *events_cmd || *command) ShutdownSignal::Install();
  if (since_option->count() > 0) events.since_s = events_since_s;
  if (severity_option->count() > 0) events.severity = events_severity;
  if (from_option->count() > 0) replay.from_s = from_s;
  if (to_option->count() > 0) replay.to_s = to_s;

  try {
    std::optional<HistoryTwin> history_twin;
    if (!recording.empty()) {
      history_twin.emplace(recording, global.connect);
      global.connect = history_twin->connect();
    }
    if (*status) return RunStatus(global);
    if (*watch_cmd) return RunWatch(global, watch);
    if (*robots) return RunRobots(global);
    if (*sources) return RunSources(global);
    if (*map_export) return RunMapExport(global, map_file);
    if (*map_show) return RunMapShow(global, show);
    if (*at) return RunCoverageAt(global, u, v);
    if (*region) return RunCoverageRegion(global, u0, u1, v0, v1);
    if (*least) return RunCoverageLeast(global, k, window_m);
    command_how.wait = !no_wait;
    if (*command) return RunCommand(global, action, command_how);
    if (*commands_cmd) return RunCommands(global);
    if (*events_cmd) return RunEvents(global, events);
    if (!alarm_action.empty()) return RunAlarmAction(global, alarm_action, alarm_id, alarm_user);
    if (*alarms_cmd) return RunAlarms(global);
    if (*report_cmd) return RunReport(global, report);
    if (*replay_cmd) return RunReplay(global, replay);
    if (*recording_cmd) return RunRecordingInfo(global, recording_file);
  } catch (const Error& e) {
    std::cerr << "swarmtwin: " << e.what() << '\n';
    return ExitCodeFor(e);
  } catch (const std::exception& e) {
    std::cerr << "swarmtwin: " << e.what() << '\n';
    return kExitFailed;
  }
  std::cerr << "swarmtwin: no command given (see --help)\n";
  return kExitBadArguments;
}
