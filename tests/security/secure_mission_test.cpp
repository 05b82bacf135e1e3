// A whole mission with DDS Security (every robot a participant with its own certificate, writing
// in its own partition; the twin authenticated; everything encrypted) is the same mission as
// without security for the same seed, and the twin agrees on it.
#include "services/dds/request_reply.hpp"
#include "services/sim/sim_result.hpp"
#include "tests/security/pki.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <optional>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
struct MissionRun {
  nlohmann::json result;  // the whole document, for comparing runs
  std::optional<swarmtwin::SimResult> read;
  msg::MissionStatus status;
};

MissionRun Mission(const std::string& dir, const std::string& pki) {
  const std::string scenario = test::ScenarioPath("scenario-1-short");
  std::vector<std::string> security;
  if (!pki.empty()) security = {"--security", pki};
  std::vector<std::string> twin_argv{test::kTwinExecutable, "--scenario", scenario, "--state-dir",
                                     dir + "/state", "--lease", "60"};
  twin_argv.insert(twin_argv.end(), security.begin(), security.end());
  test::ChildProcess twin(twin_argv, dir + "/twin.log");
  std::vector<std::string> sim_argv{test::kSimExecutable, "--scenario", scenario, "--seed", "3",
                                    "--result", dir + "/result.json", "--wait-for-twin", "60"};
  sim_argv.insert(sim_argv.end(), security.begin(), security.end());
  test::ChildProcess sim(sim_argv, dir + "/sim.log");
  MissionRun run;
  const auto sim_exit = sim.WaitExit(240s);
  EXPECT_EQ(sim_exit, 0) << sim.Output();
  if (sim_exit != 0) return run;
  run.result = nlohmann::json::parse(test::ReadFile(dir + "/result.json"));
  run.read = swarmtwin::LoadSimResultFile(dir + "/result.json");

  sdds::Participant participant(
      sdds::ParticipantOptions{.name = "test operator", .security_dir = pki, .identity = "operator-1"});
  EXPECT_EQ(participant.secure(), !pki.empty());
  sdds::QueryClient client(participant);
  const std::size_t sources = run.read->sources.size();
  EXPECT_TRUE(test::WaitUntil(
      [&] {
        run.status = test::QueryStatus(client, 15s);
        return run.status.phase() == msg::MISSION_PHASE_COMPLETE && run.status.sources_confirmed() >= sources;
      },
      60s))
      << "phase " << run.status.phase() << "\n" << twin.Output();
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
  return run;
}
}  // namespace

TEST(SecureMission, SecureScenarioIIsTheSameMissionAsUnsecuredForTheSameSeed) {
  const std::string dir = test::MakeTempDir("secure-mission");
  test::MakePki(dir + "/pki", {"--robots", "1-4"});
  test::MakePki(dir + "/pki-sign", {"--robots", "1-4", "--protection", "sign"});
  for (const char* run : {"plain", "secure", "signed"}) std::filesystem::create_directories(dir + "/" + run);
  const MissionRun plain = Mission(dir + "/plain", "");
  const MissionRun secure = Mission(dir + "/secure", dir + "/pki");
  // Governance SIGN (authenticated, not encrypted) is the same mission too.
  const MissionRun signed_only = Mission(dir + "/signed", dir + "/pki-sign");
  EXPECT_EQ(signed_only.result, plain.result);
  EXPECT_EQ(signed_only.status.samples_accepted(), plain.status.samples_accepted());
  ASSERT_FALSE(plain.result.is_null());
  ASSERT_FALSE(secure.result.is_null());
  ASSERT_TRUE(secure.read && secure.read->time_to_threshold_s) << secure.result.dump(1);
  EXPECT_EQ(secure.result, plain.result);
  EXPECT_EQ(secure.status.samples_accepted(), plain.status.samples_accepted());
  EXPECT_EQ(secure.status.samples_rejected(), 0u);
  EXPECT_EQ(secure.status.covered_cells(), plain.status.covered_cells());
  EXPECT_EQ(secure.status.sources_confirmed(), plain.status.sources_confirmed());
  EXPECT_EQ(secure.status.time_complete_s(), plain.status.time_complete_s());
  EXPECT_EQ(secure.status.robots_alive(), 4u);
}

TEST(SecureMission, RobotsInSeparateSecureProcessesCompleteTheMissionTogether) {
  const std::string dir = test::MakeTempDir("secure-separate");
  const std::string pki = dir + "/pki";
  test::MakePki(pki, {"--robots", "1-4"});
  const std::string scenario = test::ScenarioPath("scenario-1-short");
  test::ChildProcess twin({test::kTwinExecutable, "--scenario", scenario, "--security", pki, "--lease", "60"},
                          dir + "/twin.log");
  std::vector<std::unique_ptr<test::ChildProcess>> robots;
  for (const char* id : {"1", "2", "3", "4"}) {
    robots.push_back(std::make_unique<test::ChildProcess>(
        std::vector<std::string>{test::kSimExecutable, "--scenario", scenario, "--security", pki, "--robot-id",
                                 id, "--real-time-factor", "400", "--wait-for-twin", "60", "--linger", "5"},
        dir + "/sim-" + id + ".log"));
  }
  for (auto& robot : robots) EXPECT_EQ(robot->WaitExit(240s), 0) << robot->Output();
  sdds::Participant participant(
      sdds::ParticipantOptions{.name = "test operator", .security_dir = pki, .identity = "operator-1"});
  sdds::QueryClient client(participant);
  msg::MissionStatus status;
  EXPECT_TRUE(test::WaitUntil(
      [&] { return (status = test::QueryStatus(client, 15s)).phase() == msg::MISSION_PHASE_COMPLETE; }, 60s))
      << "phase " << status.phase() << "\n" << twin.Output();
  EXPECT_EQ(status.robots_alive(), 4u);
  EXPECT_EQ(status.samples_rejected(), 0u);
  EXPECT_EQ(twin.Output().find("refused"), std::string::npos) << twin.Output();
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
}
