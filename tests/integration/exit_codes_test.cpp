// Every program's command line, run as a real process: a mistyped subcommand names the nearest
// ones, a bad flag or an input file that does not parse exits with the usage code of the shared
// table (services/common/exit_codes.hpp), and the message names the program and what was wrong.
#include "services/common/exit_codes.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

using namespace std::chrono_literals;
namespace test = swarmtwin::test;
using swarmtwin::kExitBadArguments;
using swarmtwin::kExitOk;

namespace {
const std::string kCli = test::kBinaryDir + "/clients/cli/swarmtwin";
const std::string kGateway = test::kBinaryDir + "/clients/gateway/swarmtwin-gateway";
const std::string kRecorder = test::kBinaryDir + "/clients/recorder/swarmtwin-recorder";
const std::string kField = test::kBinaryDir + "/services/sim/swarmtwin-field";
const std::string kCampaign = test::kBinaryDir + "/services/experiments/swarmtwin-campaign";

std::pair<int, std::string> RunProgram(std::vector<std::string> argv) { return test::RunCommand(std::move(argv), 60s); }

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST(CommandLine, AMistypedSubcommandNamesTheNearestOne) {
  const auto [code, output] = RunProgram({kCli, "stauts"});
  EXPECT_EQ(code, kExitBadArguments) << output;
  EXPECT_EQ(output, "swarmtwin: 'stauts' is not a subcommand. The most similar is: status\n");
}

TEST(CommandLine, AMistypedNestedSubcommandNamesItsParent) {
  const auto [code, output] = RunProgram({kCli, "--json", "map", "shwo"});
  EXPECT_EQ(code, kExitBadArguments) << output;
  EXPECT_EQ(output, "swarmtwin map: 'shwo' is not a subcommand. The most similar is: show\n");
}

TEST(CommandLine, AWordFarFromEverySubcommandListsThemAll) {
  const auto [code, output] = RunProgram({kCli, "explode"});
  EXPECT_EQ(code, kExitBadArguments) << output;
  EXPECT_TRUE(Contains(output, "swarmtwin: 'explode' is not a subcommand. The subcommands are: status, watch,"))
      << output;
}

TEST(CommandLine, NoSubcommandListsThemAll) {
  const auto [code, output] = RunProgram({kCli});
  EXPECT_EQ(code, kExitBadArguments) << output;
  EXPECT_TRUE(Contains(output, "swarmtwin: a subcommand is required: status, watch,")) << output;
}

TEST(CommandLine, TheTwinExitsWithTheUsageCodeNamingABadFlag) {
  const std::string scenario = test::ScenarioPath("scenario-1");
  {
    const auto [code, output] = RunProgram({test::kTwinExecutable, "--scenario", scenario, "--lease", "0"});
    EXPECT_EQ(code, kExitBadArguments) << output;  // CLI11's own code for this is 105
    EXPECT_TRUE(Contains(output, "swarmtwin-twin: --lease")) << output;
    EXPECT_TRUE(Contains(output, "(see 'swarmtwin-twin --help')")) << output;
  }
  {
    const auto [code, output] = RunProgram({test::kTwinExecutable, "--scenario", scenario, "--bogus"});
    EXPECT_EQ(code, kExitBadArguments) << output;
    EXPECT_TRUE(Contains(output, "swarmtwin-twin: ")) << output;
    EXPECT_TRUE(Contains(output, "--bogus")) << output;
  }
}

TEST(CommandLine, TheTwinExitsWithTheUsageCodeForAScenarioThatDoesNotParse) {
  const std::string dir = test::MakeTempDir("exit-codes");
  std::ofstream(dir + "/broken.json") << "{\"surface\": ";
  const auto [code, output] = RunProgram({test::kTwinExecutable, "--scenario", dir + "/broken.json"});
  EXPECT_EQ(code, kExitBadArguments) << output;
  EXPECT_TRUE(Contains(output, "swarmtwin-twin: " + dir + "/broken.json")) << output;
}

TEST(CommandLine, EveryProgramExitsWithTheUsageCodeForAnUnknownFlag) {
  for (const std::string& program : {kCli, test::kTwinExecutable, test::kSimExecutable, kGateway, kRecorder, kField,
                                     kCampaign}) {
    const auto [code, output] = RunProgram({program, "--no-such-flag"});
    EXPECT_EQ(code, kExitBadArguments) << program << "\n" << output;
    const std::string name = program.substr(program.rfind('/') + 1);
    EXPECT_TRUE(Contains(output, name + ": ")) << program << "\n" << output;
    EXPECT_TRUE(Contains(output, "--help")) << program << "\n" << output;
  }
}

TEST(CommandLine, HelpExitsZero) {
  for (const std::string& program : {kCli, test::kTwinExecutable, kGateway, kRecorder}) {
    const auto [code, output] = RunProgram({program, "--help"});
    EXPECT_EQ(code, kExitOk) << program << "\n" << output;
    EXPECT_TRUE(Contains(output, "--help")) << program << "\n" << output;
  }
}
