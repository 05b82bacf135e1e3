// The command line every swarmtwin program shares: subcommand suggestions, the usage exit code, and
// the exit-code table of services/common/exit_codes.hpp, which README.md documents row by row.
#include "services/common/command_line.hpp"
#include "services/common/error.hpp"

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

using namespace swarmtwin;

namespace {
const std::vector<std::string> kCliCommands{"status", "watch",   "robots", "sources", "map",   "coverage",
                                            "command", "report", "replay", "recording"};
}  // namespace

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndAdjacentSwapsAsOne) {
  EXPECT_EQ(EditDistance("status", "status"), 0u);
  EXPECT_EQ(EditDistance("stauts", "status"), 1u);  // swap
  EXPECT_EQ(EditDistance("sttus", "status"), 1u);   // deletion
  EXPECT_EQ(EditDistance("statuss", "status"), 1u); // insertion
  EXPECT_EQ(EditDistance("stotus", "status"), 1u);  // substitution
  EXPECT_EQ(EditDistance("", "map"), 3u);
  EXPECT_EQ(EditDistance("map", ""), 3u);
  EXPECT_EQ(EditDistance("ca", "abc"), 3u);  // optimal string alignment: no edit of a swapped pair
}

TEST(EditDistance, IgnoresTheCaseOfLetters) { EXPECT_EQ(EditDistance("STATUS", "status"), 0u); }

TEST(NearestWords, SuggestsTheSubcommandOneTypoAway) {
  EXPECT_EQ(NearestWords("stauts", kCliCommands), std::vector<std::string>{"status"});
  EXPECT_EQ(NearestWords("robts", kCliCommands), std::vector<std::string>{"robots"});
  EXPECT_EQ(NearestWords("mpa", kCliCommands), std::vector<std::string>{"map"});
  EXPECT_EQ(NearestWords("Watch", kCliCommands), std::vector<std::string>{"watch"});
}

TEST(NearestWords, ListsEveryCandidateAtTheSmallestDistanceInTheirOrder) {
  EXPECT_EQ(NearestWords("rep", kCliCommands), (std::vector<std::string>{"report", "replay"}));
  EXPECT_EQ(NearestWords("re", kCliCommands), (std::vector<std::string>{"report", "replay", "recording"}));
}

TEST(NearestWords, KeepsOnlyTheNearestWhenOneIsCloserThanTheOthers) {
  EXPECT_EQ(NearestWords("replya", kCliCommands), std::vector<std::string>{"replay"});
}

TEST(NearestWords, SuggestsNothingForAWordFarFromEveryCandidate) {
  EXPECT_TRUE(NearestWords("explode", kCliCommands).empty());
  EXPECT_TRUE(NearestWords("x", kCliCommands).empty());
  EXPECT_TRUE(NearestWords("mop", {"status"}).empty());
  EXPECT_TRUE(NearestWords("stauts", {}).empty());
}

TEST(NearestWords, AllowsMoreTyposInLongerWords) {
  EXPECT_EQ(NearestWords("recrdng", kCliCommands), std::vector<std::string>{"recording"});  // 2 of 9
  EXPECT_TRUE(NearestWords("wtch", {"watch"}).size() == 1);                               // 1 of 4
  EXPECT_TRUE(NearestWords("wxyz", {"watch"}).empty());                                   // 3 of 4
}

TEST(UnknownSubcommandMessage, NamesTheTypedWordAndTheNearestSubcommand) {
  EXPECT_EQ(UnknownSubcommandMessage("swarmtwin", "stauts", kCliCommands),
            "swarmtwin: 'stauts' is not a subcommand. The most similar is: status");
  EXPECT_EQ(UnknownSubcommandMessage("swarmtwin", "rep", kCliCommands),
            "swarmtwin: 'rep' is not a subcommand. The most similar are: report, replay");
}

TEST(UnknownSubcommandMessage, ListsEverySubcommandWhenNoneIsNear) {
  EXPECT_EQ(UnknownSubcommandMessage("swarmtwin map", "bogus", {"export", "show"}),
            "swarmtwin map: 'bogus' is not a subcommand. The subcommands are: export, show");
}

TEST(ExitCodeFor, MapsErrorCodesToTheSharedTable) {
  EXPECT_EQ(ExitCodeFor(Error(ErrorCode::kInvalidArgument, "x")), kExitBadArguments);
  EXPECT_EQ(ExitCodeFor(Error(ErrorCode::kNotFound, "x")), kExitBadArguments);
  EXPECT_EQ(ExitCodeFor(Error(ErrorCode::kTimeout, "x")), kExitTimeout);
  EXPECT_EQ(ExitCodeFor(Error(ErrorCode::kMiddleware, "x")), kExitFailed);
  EXPECT_EQ(ExitCodeFor(std::runtime_error("x")), kExitFailed);
}

namespace {
// An app shaped like the operator CLI: global options, subcommands, a nested pair under "map".
struct Parsed {
  std::optional<int> code;
  std::string err;
  std::string out;
};

Parsed Parse(std::vector<std::string> args) {
  CLI::App app{"test app", "swarmtwin"};
  app.require_subcommand(1);
  app.fallthrough();
  double timeout = 0;
  app.add_option("--timeout", timeout)->check(CLI::Range(0.01, 10.0));
  app.add_subcommand("status", "status");
  app.add_subcommand("robots", "robots");
  auto* map = app.add_subcommand("map", "map");
  map->require_subcommand(1);
  map->add_subcommand("export", "export");
  map->add_subcommand("show", "show");
  args.insert(args.begin(), "/some/bin/swarmtwin");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  Parsed p;
  p.code = ParseCommandLine(app, static_cast<int>(argv.size()), argv.data());
  p.out = testing::internal::GetCapturedStdout();
  p.err = testing::internal::GetCapturedStderr();
  return p;
}
}  // namespace

TEST(ParseCommandLine, GoesOnAfterAGoodCommandLine) {
  const Parsed p = Parse({"--timeout", "2", "status"});
  EXPECT_EQ(p.code, std::nullopt);
  EXPECT_EQ(p.err, "");
}

TEST(ParseCommandLine, SuggestsTheNearestSubcommandAndExitsWithTheUsageCode) {
  const Parsed p = Parse({"stauts"});
  EXPECT_EQ(p.code, kExitBadArguments);
  EXPECT_EQ(p.err, "swarmtwin: 'stauts' is not a subcommand. The most similar is: status\n");
}

TEST(ParseCommandLine, SuggestsANestedSubcommandNamingItsParent) {
  const Parsed p = Parse({"--timeout", "1", "map", "shwo"});
  EXPECT_EQ(p.code, kExitBadArguments);
  EXPECT_EQ(p.err, "swarmtwin map: 'shwo' is not a subcommand. The most similar is: show\n");
}

TEST(ParseCommandLine, ListsTheSubcommandsWhenNoneIsGiven) {
  const Parsed p = Parse({});
  EXPECT_EQ(p.code, kExitBadArguments);
  EXPECT_EQ(p.err, "swarmtwin: a subcommand is required: status, robots, map (see 'swarmtwin --help')\n");
}

TEST(ParseCommandLine, NamesAnUnknownOptionWhereASubcommandIsRequired) {
  const Parsed p = Parse({"--bogus"});
  EXPECT_EQ(p.code, kExitBadArguments);
  EXPECT_EQ(p.err,
            "swarmtwin: '--bogus' is not an option here; a subcommand is required: status, robots, map "
            "(see 'swarmtwin --help')\n");
}

TEST(ParseCommandLine, NamesTheOptionOfAValueOutOfRange) {
  const Parsed p = Parse({"status", "--timeout", "-1"});
  EXPECT_EQ(p.code, kExitBadArguments);
  EXPECT_NE(p.err.find("swarmtwin status: --timeout"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("(see 'swarmtwin status --help')"), std::string::npos) << p.err;
}

TEST(ParseCommandLine, PrintsHelpOnStdoutAndExitsZero) {
  const Parsed p = Parse({"--help"});
  EXPECT_EQ(p.code, kExitOk);
  EXPECT_NE(p.out.find("test app"), std::string::npos) << p.out;
  EXPECT_EQ(p.err, "");
}

// ---- the exit-code table: the header's enum, README.md's table ----

namespace {
std::map<int, std::string> ReadHeaderTable() {
  std::ifstream in(std::string(SWARMTWIN_SOURCE_DIR) + "/services/common/exit_codes.hpp");
  std::map<int, std::string> rows;
  const std::regex row(R"(^\s*kExit[A-Za-z]+ = ([0-9]+),\s*///< (.+)$)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) rows[std::stoi(m[1])] = m[2];
  }
  return rows;
}

std::map<int, std::string> ReadReadmeTable() {
  std::ifstream in(std::string(SWARMTWIN_SOURCE_DIR) + "/README.md");
  std::map<int, std::string> rows;
  const std::regex row(R"(^\| ([0-9]+) \| (.+) \|$)");
  bool in_section = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) in_section = line.find("Exit codes") != std::string::npos;
    std::smatch m;
    if (in_section && std::regex_search(line, m, row)) rows[std::stoi(m[1])] = m[2];
  }
  return rows;
}
}  // namespace

TEST(ExitCodes, TheHeaderTableHoldsEveryCode) {
  const auto rows = ReadHeaderTable();
  ASSERT_EQ(rows.size(), 7u);  // the parser sees every enumerator
  for (int code : {kExitOk, kExitFailed, kExitBadArguments, kExitTimeout, kExitDataLost, kExitCheckFailed,
                   kExitInterrupted}) {
    EXPECT_TRUE(rows.count(code)) << code;
  }
}

TEST(ExitCodes, TheReadmeTableEqualsTheHeader) {
  const auto header = ReadHeaderTable();
  const auto readme = ReadReadmeTable();
  EXPECT_EQ(readme, header);
}
