#pragma once
/// The command line of every swarmtwin program: CLI11 parsing with one behaviour on bad input
/// (a message on stderr and kExitBadArguments, services/common/exit_codes.hpp) and, for programs
/// with subcommands, a suggestion of the nearest subcommand for a mistyped one, as git does.

#include "services/common/exit_codes.hpp"

#include <cstddef>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace swarmtwin {

/// The exit code for an exception that ended main(): for swarmtwin::Error, kExitTimeout for
/// kTimeout and kExitBadArguments for kInvalidArgument and kNotFound (a value or a file the command
/// line named is wrong); kExitFailed for every other error.
int ExitCodeFor(const std::exception& error);

/// Optimal string alignment distance (Damerau–Levenshtein without repeated edits of a substring):
/// insertions, deletions, substitutions and swaps of two adjacent characters count one each.
/// ASCII letters compare case-insensitively.
std::size_t EditDistance(std::string_view a, std::string_view b);

/// The candidates nearest to `typed`, in their given order: those at the smallest edit distance,
/// if it is at most 1 for words of up to 4 characters, 2 up to 8, 3 beyond; a candidate that
/// starts with `typed` (2 characters or more) counts as distance 1. Empty when none is near.
std::vector<std::string> NearestWords(std::string_view typed, const std::vector<std::string>& candidates);

/// The message for `typed` that is not one of `subcommands` of `program` (e.g. "swarmtwin map"):
/// "swarmtwin: 'stauts' is not a subcommand. The most similar is: status"; when nothing is near,
/// it lists the subcommands instead.
std::string UnknownSubcommandMessage(std::string_view program, std::string_view typed,
                                     const std::vector<std::string>& subcommands);

/// Parses argv into app. Returns nullopt when the program should go on; otherwise the code main()
/// returns: kExitOk after --help (printed on stdout), kExitBadArguments after a message on stderr
/// that names the program and the error (for a mistyped subcommand, the nearest ones).
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv);

}  // namespace swarmtwin
