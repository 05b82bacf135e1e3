#include "services/common/command_line.hpp"

#include "services/common/error.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>

namespace swarmtwin {
namespace {

char Fold(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

std::size_t AllowedDistance(std::size_t length) {
  if (length <= 4) return 1;
  if (length <= 8) return 2;
  return 3;
}

std::string JoinComma(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// The subcommands a user may type at `app` (option groups are unnamed subcommands in CLI11).
std::vector<std::string> SubcommandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub :
       app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty() && !s->get_disabled(); })) {
    names.push_back(sub->get_name());
  }
  return names;
}

}  // namespace

int ExitCodeFor(const std::exception& error) {
  const auto* e = dynamic_cast<const Error*>(&error);
  if (e == nullptr) return kExitFailed;
  if (e->code() == ErrorCode::kTimeout) return kExitTimeout;
  if (e->code() == ErrorCode::kInvalidArgument || e->code() == ErrorCode::kNotFound) return kExitBadArguments;
  return kExitFailed;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic programme: the swap of two adjacent characters looks two rows back.
  std::vector<std::size_t> two_back(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = Fold(a[i - 1]) == Fold(b[j - 1]);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && Fold(a[i - 1]) == Fold(b[j - 2]) && Fold(a[i - 2]) == Fold(b[j - 1])) {
        current[j] = std::min(current[j], two_back[j - 2] + 1);
      }
    }
    std::swap(two_back, previous);
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::vector<std::string> NearestWords(std::string_view typed, const std::vector<std::string>& candidates) {
  std::vector<std::size_t> distances;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    std::size_t d = EditDistance(typed, c);
    const bool prefix = typed.size() >= 2 && typed.size() < c.size() &&
                        EditDistance(typed, std::string_view(c).substr(0, typed.size())) == 0;
    if (prefix) d = std::min<std::size_t>(d, 1);
    distances.push_back(d);
    best = std::min(best, d);
  }
  std::vector<std::string> nearest;
  if (best > AllowedDistance(typed.size())) return nearest;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (distances[i] == best) nearest.push_back(candidates[i]);
  }
  return nearest;
}

std::string UnknownSubcommandMessage(std::string_view program, std::string_view typed,
                                     const std::vector<std::string>& subcommands) {
  std::string message = std::string(program) + ": '" + std::string(typed) + "' is not a subcommand. ";
  const std::vector<std::string> nearest = NearestWords(typed, subcommands);
  if (nearest.empty()) return message + "The subcommands are: " + JoinComma(subcommands);
  return message + (nearest.size() == 1 ? "The most similar is: " : "The most similar are: ") + JoinComma(nearest);
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      app.exit(e);  // --help, --help-all: printed on stdout
      return kExitOk;
    }
    // CLI11 names an automatically named app after argv[0], a path.
    std::string program = std::filesystem::path(app.get_name()).filename().string();
    const CLI::App* selected = &app;
    for (bool deeper = true; deeper;) {
      deeper = false;
      for (const CLI::App* sub : selected->get_subcommands()) {
        if (sub->get_name().empty()) continue;
        selected = sub;
        program += " " + sub->get_name();
        deeper = true;
        break;
      }
    }
    const std::vector<std::string> subcommands = SubcommandNames(*selected);
    if (!subcommands.empty()) {
      // A word that is neither an option nor a positional: what the user meant as a subcommand.
      const std::vector<std::string> unmatched = app.remaining(true);
      const auto typed = std::find_if(unmatched.begin(), unmatched.end(),
                                      [](const std::string& w) { return !w.empty() && w.front() != '-'; });
      if (typed != unmatched.end()) {
        std::cerr << UnknownSubcommandMessage(program, *typed, subcommands) << "\n";
        return kExitBadArguments;
      }
      if (selected->get_require_subcommand_min() > 0) {
        // CLI11 reports the missing subcommand before an unknown option; name both.
        std::cerr << program << ": "
                  << (unmatched.empty() ? "" : "'" + unmatched.front() + "' is not an option here; ")
                  << "a subcommand is required: " << JoinComma(subcommands) << " (see '" << program << " --help')\n";
        return kExitBadArguments;
      }
    }
    std::cerr << program << ": " << e.what() << " (see '" << program << " --help')\n";
    return kExitBadArguments;
  }
}

}  // namespace swarmtwin
