// swarmtwin watch: live mission progress from the twin's status and source topics.
#include "clients/cli/commands.hpp"
#include "clients/cli/inbox.hpp"
#include "clients/cli/text_table.hpp"
#include "clients/cli/wire_json.hpp"
#include "services/dds/endpoint.hpp"
#include "services/common/control_state.hpp"
#include "services/dds/shutdown.hpp"

#include <unistd.h>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <iostream>
#include <langinfo.h>
#include <map>
#include <optional>

namespace swarmtwin::cli {

namespace {
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// A terminal is redrawn at most this often: smooth to the eye, cheap on a slow link.
constexpr auto kRedrawPeriod = std::chrono::milliseconds(200);
// Without --timeout, watch waits this long for a first status before it reports no twin.
constexpr auto kDefaultFirstStatusWait = std::chrono::seconds(5);
// 40 characters: the block's widest line stays under 100 columns.
constexpr int kBarWidth = 40;
// A status that counts more confirmed sources than have arrived on the source topic is held back
// this long, so that a line never shows a count without the sources (both topics are
// transient-local and replay within milliseconds on loopback).
constexpr auto kSourceWait = std::chrono::seconds(1);

bool Utf8Terminal() {
  std::setlocale(LC_CTYPE, "");
  const std::string codeset = nl_langinfo(CODESET);
  return codeset == "UTF-8" || codeset == "utf8";
}

std::string ProgressBar(double fraction, double threshold, bool utf8) {
  const double progress = threshold > 0.0 ? std::clamp(fraction / threshold, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::floor(progress * kBarWidth));
  std::string bar = "[";
  for (int i = 0; i < kBarWidth; ++i) bar += i < filled ? (utf8 ? "\u2588" : "#") : (utf8 ? "\u00b7" : ".");
  return bar + "]";
}

// "RW 5  PSO 2  ..." for the terminal block, "RW=5 PSO=2 ..." for plain lines.
std::string StatesText(const msg::MissionStatus& s, bool spaced) {
  std::string out;
  for (std::size_t i = 0; i < kControlStateCount; ++i) {
    out += (i ? (spaced ? "  " : " ") : "") + StateNameAt(i) + (spaced ? " " : "=") +
           std::to_string(s.robots_by_state()[i]);
  }
  return out;
}

// What a sharded twin's merged view lacks: shards never heard or gone, shards silent ("" if nothing).
std::string Warning(const wire::MergedStatus& merged) {
  std::string out = wire::DescribeMissing(merged);
  const std::string silent = wire::DescribeSilent(merged);
  if (!silent.empty()) out += (out.empty() ? "" : "; ") + silent;
  return out;
}

std::vector<std::string> Block(const msg::MissionStatus& s,
                               const std::map<std::uint32_t, msg::ConfirmedSource>& sources, bool utf8,
                               const std::string& warning) {
  const double threshold = s.coverage_threshold();
  std::vector<std::string> lines;
  lines.push_back(Format("mission %u  %-8s  mission time %s (%s s)", s.mission_id(), PhaseName(s.phase()).c_str(),
                         FormatDuration(s.elapsed_s()).c_str(), FormatSeconds(s.elapsed_s(), 0).c_str()));
  lines.push_back(Format("coverage %s %5.1f %% of %.0f %% threshold (%3.0f %% of the way)",
                         ProgressBar(s.coverage_fraction(), threshold, utf8).c_str(),
                         100.0 * s.coverage_fraction(), 100.0 * threshold,
                         threshold > 0.0 ? 100.0 * std::min(1.0, s.coverage_fraction() / threshold) : 0.0));
  lines.push_back(Format("robots   %u alive, %u lost   ", s.robots_alive(), s.robots_lost()) + StatesText(s, true));
  std::string found = Format("sources  %u confirmed", s.sources_confirmed());
  for (const auto& [id, src] : sources) {
    found += Format("  #%u (%.2f, %.2f) at %.0f s", id, src.uv().u_m(), src.uv().v_m(), src.time_found_s());
  }
  lines.push_back(found);
  if (!warning.empty()) lines.push_back("warning  " + warning);
  return lines;
}

std::string Line(const msg::MissionStatus& s, const std::string& warning) {
  return Format("t=%ss phase=%s coverage=%.1f%%/%.0f%% sources=%u robots=%u lost=%u ", FormatSeconds(s.elapsed_s()).c_str(),
                PhaseName(s.phase()).c_str(), 100.0 * s.coverage_fraction(), 100.0 * s.coverage_threshold(),
                s.sources_confirmed(), s.robots_alive(), s.robots_lost()) +
         StatesText(s, false) + (warning.empty() ? "" : " warning: " + warning);
}
}  // namespace

int RunWatch(const GlobalOptions& options, const WatchOptions& watch) {
  const auto start = Clock::now();
  // Without --timeout the watch has no end but the mission's (or Ctrl-C).
  const bool bounded = options.timeout_given;
  const Clock::time_point deadline = bounded ? start + options.connect.timeout : Clock::time_point::max();
  const auto first_status_deadline =
      bounded ? deadline : start + std::chrono::duration_cast<Clock::duration>(kDefaultFirstStatusWait);
  const bool tty = isatty(STDOUT_FILENO) && !options.json;
  const bool utf8 = tty && Utf8Terminal();
  const auto interval = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(std::max(0.0, watch.interval_s)));

  swarmtwin::dds::ParticipantOptions participant_options;
  participant_options.profile_file = options.connect.profile_file;
  participant_options.domain_id = options.connect.domain_id;
  participant_options.name = "swarmtwin-cli-watch";
  swarmtwin::dds::Participant participant(participant_options);
  // Read, not taken: each shard's writer liveliness shows on the instance it wrote
  // (services/wire/shard_status.hpp), so that a shard whose process is gone is named missing.
  wire::StatusTopicReader status_reader(participant);
  Inbox<msg::ConfirmedSource> source_inbox(participant);

  wire::ShardStatusBoard board;  // a sharded twin: one status per shard, merged
  std::optional<wire::MergedStatus> merged;
  std::optional<msg::MissionStatus> status;
  std::map<std::uint32_t, msg::ConfirmedSource> sources;
  std::optional<msg::MissionPhase> shown_phase;
  Clock::time_point last_print{};
  int drawn_lines = 0;
  bool changed = false;
  Clock::time_point first_status_at{};

  std::string last_line;  // piped output repeats no line (the twin re-sends status at 1 Hz)
  auto print = [&] {
    if (!status) return;
    if (options.json) {
      json line = ToJson(*merged);
      json list = json::array();
      for (const auto& [id, s] : sources) list.push_back(ToJson(s));
      line["sources"] = list;
      const std::string text = line.dump();
      if (text != last_line) std::cout << text << std::endl;
      last_line = text;
    } else if (tty) {
      const auto lines = Block(*status, sources, utf8, Warning(*merged));
      if (drawn_lines > 0) std::cout << "\x1b[" << drawn_lines << "F";  // back to the block's start
      for (const auto& l : lines) std::cout << "\x1b[2K" << l << '\n';
      std::cout.flush();
      drawn_lines = static_cast<int>(lines.size());
    } else {
      const std::string text = Line(*status, Warning(*merged));
      if (text != last_line) std::cout << text << std::endl;
      last_line = text;
    }
    last_print = Clock::now();
    shown_phase = status->phase();
    changed = false;
  };

  while (true) {
    for (const auto& instance : status_reader.Read(std::chrono::milliseconds(100))) {
      try {
        if (instance.fresh) {
          if (!status) first_status_at = Clock::now();
          merged = board.Update(instance.status);
          status = merged->status;
          changed = true;
        }
        if (board.SetAlive(instance.status, instance.alive)) {
          merged = board.Current();
          status = merged->status;
          changed = true;
        }
      } catch (const Error& e) {
        std::cerr << "swarmtwin: watch: status ignored: " << e.what() << "\n";
      }
    }
    // A shard (or the twin) that stopped sends nothing: its silence shows on the clock.
    if (const auto now_view = board.Current(); merged && now_view && now_view->silent_shards != merged->silent_shards) {
      merged = now_view;
      status = merged->status;
      changed = true;
    }
    for (auto& s : source_inbox.Take()) {
      const bool is_new = sources.find(s.source_id()) == sources.end();
      if (is_new && !tty && !options.json && status) {
        std::cout << Format("source %u confirmed at (%.3f, %.3f) m, mission time %.1f s, by %zu robot(s)",
                            s.source_id(), s.uv().u_m(), s.uv().v_m(), s.time_found_s(), s.confirmed_by().size())
                  << std::endl;
      }
      sources[s.source_id()] = std::move(s);
      changed = true;
    }
    const auto now = Clock::now();
    if (!status && now >= first_status_deadline) {
      const double waited_s = std::chrono::duration<double>(now - start).count();
      throw Error(ErrorCode::kTimeout,
                  Format("no twin status arrived on swarmtwin/twin/status within %.1f s: no swarmtwin-twin "
                         "publishes on ", waited_s) +
                      DescribeConnection(options.connect) + " (is it running, with the same profile?)");
    }
    if (status) {
      const bool phase_changed = !shown_phase || *shown_phase != status->phase();
      const auto period = tty ? std::chrono::duration_cast<Clock::duration>(kRedrawPeriod) : interval;
      const bool sources_pending =
          status->sources_confirmed() > sources.size() && now - first_status_at < kSourceWait;
      if (changed && !sources_pending && (phase_changed || now - last_print >= period)) print();
      const auto phase = status->phase();
      if (watch.until_complete && phase == msg::MISSION_PHASE_COMPLETE) {
        if (changed) print();
        return kExitOk;
      }
      if (watch.until_complete && phase == msg::MISSION_PHASE_ABORTED) {
        if (changed) print();
        std::cerr << "swarmtwin: watch: mission " << status->mission_id() << " was ABORTED\n";
        return kExitFailed;
      }
    }
    if (ShutdownSignal::requested()) {
      if (changed) print();
      return kExitInterrupted;
    }
    if (bounded && now >= deadline) {
      if (changed) print();
      if (watch.until_complete) {
        throw Error(ErrorCode::kTimeout,
                    Format("watch --until-complete: the mission was not complete after the --timeout of %.1f s "
                           "(phase %s)",
                           std::chrono::duration<double>(options.connect.timeout).count(),
                           status ? PhaseName(status->phase()).c_str() : "unknown"));
      }
      return kExitOk;
    }
  }
}

}  // namespace swarmtwin::cli
