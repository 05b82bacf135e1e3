#include "clients/cli/operations.hpp"

#include "clients/cli/text_table.hpp"
#include "clients/cli/wire_json.hpp"
#include "services/dds/shutdown.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <map>
#include <thread>

namespace swarmtwin::cli {

namespace {
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// How often --follow asks for new events: the twin evaluates them every 100 ms.
constexpr std::chrono::milliseconds kFollowPoll{500};

constexpr std::array<std::string_view, 4> kSeverities{"info", "watch", "warning", "critical"};

int SeverityRank(std::string_view name) {
  const auto it = std::find(kSeverities.begin(), kSeverities.end(), name);
  return it == kSeverities.end() ? -1 : static_cast<int>(it - kSeverities.begin());
}

std::string UserOrLogin(std::string user) {
  if (!user.empty()) return user;
  const char* login = std::getenv("USER");
  return login && *login ? login : "operator";
}

// "+0.012 s" after the received stage, or "-" for a stage not reached.
std::string StageAfter(const msg::CommandProgress& p, msg::CommandStage stage) {
  const auto t = p.stage_wall_ns()[stage];
  if (t == 0) return "-";
  return Format("+%.3f s", static_cast<double>(t - p.stage_wall_ns()[msg::COMMAND_STAGE_RECEIVED]) / 1e9);
}

bool Ended(const msg::CommandProgress& p) { return p.outcome() != msg::COMMAND_OUTCOME_PENDING; }

std::string EventLine(const msg::MissionEvent& e) {
  return Format("%s  %10.1f s  %-8s  %-20s  %s", IsoTime(e.wall_time_ns()).c_str(), e.mission_time_s(),
                SeverityName(e.severity()).c_str(), e.kind().c_str(), e.message().c_str());
}
}  // namespace

int RunEvents(const GlobalOptions& options, const EventsOptions& events) {
  int least_rank = 0;
  if (events.severity) {
    least_rank = SeverityRank(*events.severity);
    if (least_rank < 0) {
      ThrowInvalidArgument("events --severity " + *events.severity +
                           " is not a severity; expected info, watch, warning or critical");
    }
  }
  const auto shown = [&](const msg::MissionEvent& e) {
    return SeverityRank(SeverityName(e.severity())) >= least_rank &&
           (!events.since_s || e.mission_time_s() >= *events.since_s);
  };
  TwinClient twin(options.connect);
  std::map<std::uint16_t, std::uint64_t> after;  // per shard, the newest seq printed
  const auto take = [&] {
    std::vector<msg::MissionEvent> fresh;
    for (const auto& e : twin.Events(after)) {
      after[e.shard_index()] = std::max(after[e.shard_index()], e.seq());
      if (shown(e)) fresh.push_back(e);
    }
    return fresh;
  };
  if (!events.follow) {
    const auto list = take();
    if (options.json) {
      json out = json::array();
      for (const auto& e : list) out.push_back(ToJson(e));
      std::cout << out.dump(2) << std::endl;
    } else {
      for (const auto& e : list) std::cout << EventLine(e) << '\n';
      std::cout << list.size() << " event(s)" << std::endl;
    }
    return kExitOk;
  }
  // --follow: one line (or one JSON object) per event as it comes, until Ctrl-C or --timeout.
  const auto deadline = Clock::now() + options.connect.timeout;
  while (true) {
    for (const auto& e : take()) std::cout << (options.json ? ToJson(e).dump() : EventLine(e)) << std::endl;
    if (options.timeout_given && Clock::now() >= deadline) return kExitOk;
    if (ShutdownSignal::WaitFor(kFollowPoll)) return kExitInterrupted;
  }
}

int RunAlarms(const GlobalOptions& options) {
  TwinClient twin(options.connect);
  const auto alarms = twin.Alarms();
  if (options.json) {
    json out = json::array();
    for (const auto& a : alarms) out.push_back(ToJson(a));
    std::cout << out.dump(2) << std::endl;
    return kExitOk;
  }
  TextTable table({"alarm", "severity", "kind", "state", "raised at s", "acknowledged by", "text"});
  for (const auto& a : alarms) {
    std::string state = a.active() ? "ACTIVE" : "cleared";
    if (a.shelved_until_ns() != 0) state += ", shelved";
    table.AddRow({std::to_string(a.alarm_id()), SeverityName(a.severity()), a.kind().to_string(), state,
                  Format("%.1f", a.raised_mission_s()), a.acknowledged() ? a.acknowledged_by().to_string() : "-",
                  a.text().to_string()});
  }
  const auto unacknowledged = std::count_if(alarms.begin(), alarms.end(), [](const auto& a) { return !a.acknowledged(); });
  table.Print(std::cout, std::to_string(alarms.size()) + " alarm(s), " + std::to_string(unacknowledged) +
                             " not acknowledged");
  return kExitOk;
}

int RunAlarmAction(const GlobalOptions& options, const std::string& action, std::uint64_t alarm_id, std::string user) {
  const msg::AlarmAction wire = action == "ack"      ? msg::ALARM_ACTION_ACKNOWLEDGE
                                : action == "shelve" ? msg::ALARM_ACTION_SHELVE
                                                     : msg::ALARM_ACTION_UNSHELVE;
  user = UserOrLogin(std::move(user));
  TwinClient twin(options.connect);
  const msg::Alarm alarm = twin.AlarmAction(alarm_id, wire, user);
  if (options.json) {
    std::cout << ToJson(alarm).dump(2) << std::endl;
  } else {
    std::cout << "alarm " << alarm.alarm_id() << " (" << alarm.kind() << "): " << action << " by " << user
              << (alarm.active() ? "; its condition still holds" : "; cleared and acknowledged: closed") << std::endl;
  }
  return kExitOk;
}

int RunCommand(const GlobalOptions& options, const std::string& command, const CommandOptions& how) {
  static const std::map<std::string, msg::CommandKind> kKinds{
      {"start", msg::COMMAND_KIND_START}, {"pause", msg::COMMAND_KIND_PAUSE},
      {"resume", msg::COMMAND_KIND_RESUME}, {"abort", msg::COMMAND_KIND_ABORT}};
  const auto it = kKinds.find(command);
  if (it == kKinds.end()) {
    throw Error(ErrorCode::kInvalidArgument, "command '" + command + "' is not one of start, pause, resume, abort");
  }
  TwinClient twin(options.connect);
  const TwinClient::Issued issued = twin.Issue(it->second, UserOrLogin(how.user));
  if (issued.progress.empty()) {
    throw Error(ErrorCode::kInternal, command + ": the twin applied it but sent no progress record (an older twin?)");
  }
  const std::uint64_t id = issued.progress.front().command_id();
  const std::size_t shards = issued.progress.size();
  if (!how.wait) {
    if (options.json) {
      std::cout << json{{"command", command}, {"command_id", std::to_string(id)}, {"status", ToJson(issued.status)}}.dump(2)
                << std::endl;
    } else {
      std::cout << command << ": applied as command " << id << "; mission " << issued.status.mission_id() << " is now "
                << PhaseName(issued.status.phase()) << " (not waiting for the robots: swarmtwin commands)" << std::endl;
    }
    return kExitOk;
  }
  // Waits for every shard's verification to end (the twin times the robots out itself), printing
  // each stage of the first shard as it passes.
  std::vector<msg::CommandProgress> progress = issued.progress;
  std::size_t printed = 0;
  const auto print_stages = [&](const msg::CommandProgress& p) {
    for (; printed < msg::COMMAND_STAGE_COUNT && p.stage_wall_ns()[printed] != 0; ++printed) {
      const auto stage = static_cast<msg::CommandStage>(printed);
      std::string detail;
      if (stage == msg::COMMAND_STAGE_APPLIED) detail = Format("%u robot(s) to acknowledge", p.robots_expected());
      if (stage == msg::COMMAND_STAGE_ACKNOWLEDGED) detail = Format("by %u robot(s)", p.robots_acknowledged());
      std::cout << Format("  %-13s %s  mission %.1f s  %s", StageName(stage).c_str(),
                          stage == msg::COMMAND_STAGE_RECEIVED ? IsoTime(p.stage_wall_ns()[printed]).c_str()
                                                               : StageAfter(p, stage).c_str(),
                          p.stage_mission_s()[printed], detail.c_str())
                << std::endl;
    }
  };
  if (!options.json) {
    std::cout << command << ": command " << id << " from " << progress.front().issued_by() << "; mission "
              << issued.status.mission_id() << " is now " << PhaseName(issued.status.phase()) << std::endl;
  }
  // The twin gives the robots 15 s; the wait covers that whatever --timeout says of one query.
  const auto wait = std::max<std::chrono::milliseconds>(options.connect.timeout, std::chrono::seconds(30));
  const auto deadline = Clock::now() + wait;
  while (true) {
    if (!options.json) print_stages(progress.front());
    if (progress.size() >= shards && std::all_of(progress.begin(), progress.end(), Ended)) break;
    if (Clock::now() >= deadline) {
      throw Error(ErrorCode::kTimeout, command + ": command " + std::to_string(id) +
                                           " was applied but its verification had not ended after " +
                                           Format("%.0f s", std::chrono::duration<double>(wait).count()) +
                                           "; see swarmtwin commands");
    }
    if (ShutdownSignal::WaitFor(std::chrono::milliseconds(200))) return kExitInterrupted;
    progress = twin.Commands(id);
  }
  const auto worst = std::find_if(progress.begin(), progress.end(),
                                  [](const auto& p) { return p.outcome() != msg::COMMAND_OUTCOME_COMPLETE; });
  if (options.json) {
    json shards_json = json::array();
    for (const auto& p : progress) shards_json.push_back(ToJson(p));
    std::cout << json{{"command", command}, {"command_id", std::to_string(id)},
                      {"outcome", OutcomeName((worst == progress.end() ? progress.front() : *worst).outcome())},
                      {"progress", shards_json}, {"status", ToJson(twin.Status())}}
                     .dump(2)
              << std::endl;
  } else if (worst == progress.end()) {
    std::cout << command << ": complete; every live robot shows it" << std::endl;
  }
  if (worst == progress.end()) return kExitOk;
  std::cerr << "swarmtwin: " << command << " command " << id << " " << OutcomeName(worst->outcome()) << " at "
            << StageName(worst->failed_stage()) << ": " << worst->reason() << std::endl;
  return kExitFailed;
}

int RunCommands(const GlobalOptions& options) {
  TwinClient twin(options.connect);
  const auto commands = twin.Commands(0);
  if (options.json) {
    json out = json::array();
    for (const auto& p : commands) out.push_back(ToJson(p));
    std::cout << out.dump(2) << std::endl;
    return kExitOk;
  }
  TextTable table({"command", "kind", "by", "received (UTC)", "authorized", "applied", "acknowledged", "complete", "outcome",
                   "robots", "reason"});
  for (const auto& p : commands) {
    table.AddRow({std::to_string(p.command_id()), CommandKindName(p.kind()), p.issued_by().to_string(),
                  IsoTime(p.stage_wall_ns()[msg::COMMAND_STAGE_RECEIVED]),
                  StageAfter(p, msg::COMMAND_STAGE_AUTHORIZED), StageAfter(p, msg::COMMAND_STAGE_APPLIED),
                  StageAfter(p, msg::COMMAND_STAGE_ACKNOWLEDGED), StageAfter(p, msg::COMMAND_STAGE_COMPLETE),
                  OutcomeName(p.outcome()), Format("%u/%u", p.robots_acknowledged(), p.robots_expected()),
                  p.reason().size() == 0 ? "-" : p.reason().to_string()});
  }
  table.Print(std::cout, std::to_string(commands.size()) + " command(s), newest first");
  return kExitOk;
}

}  // namespace swarmtwin::cli
