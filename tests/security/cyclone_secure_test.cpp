// DDS Security with Cyclone DDS 0.10.2 (Debian's libdds_security_{auth,ac,crypto}.so) on the same
// mission PKI. Secure Cyclone <-> Cyclone works, so the PKI and config/dds/cyclonedds-secure.xml
// are right for Cyclone. Secure Cyclone <-> Fast DDS 2.9.1 works or fails depending on which side
// begins the handshake, which the peers' certificate subjects decide (the lower authenticated
// GUID, a hash of the subject name, begins): Cyclone begins with ECDH and Fast DDS answers; Fast
// DDS 2.9.1 always begins with DH+MODP-2048-256, whose public key Cyclone 0.10 cannot decode
// (Fast-DDS#3802, cyclonedds#1547). With the twin's identity "twin", Cyclone as operator-1 begins
// (it works) and Cyclone as robot-1 does not (it fails). The failing case is pinned down exactly,
// so that the day a vendor fixes it, the test fails and says so.
#include "services/dds/request_reply.hpp"
#include "tests/security/pki.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace test = swarmtwin::test;
using namespace std::chrono_literals;

#ifndef SWARMTWIN_CYCLONE_CLIENT
#error "SWARMTWIN_CYCLONE_CLIENT must name the swarmtwin-cyclone executable"
#endif

namespace {
const std::string kCyclone = SWARMTWIN_CYCLONE_CLIENT;

class CycloneSecureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::MakeTempDir("cyclone-secure");
    pki_ = dir_ + "/pki";
    test::MakePki(pki_, {"--robots", "1-2"});
  }

 public:
  // swarmtwin-cyclone with the loopback profile plus the security section, as `identity`.
  std::vector<std::string> Cyclone(const std::string& identity, std::vector<std::string> args) const {
    std::vector<std::string> argv{
        "/usr/bin/env",
        "CYCLONEDDS_URI=file://" + test::kSourceDir + "/config/dds/cyclonedds-loopback.xml,file://" +
            test::kSourceDir + "/config/dds/cyclonedds-secure.xml",
        "SWARMTWIN_SECURITY_DIR=" + pki_, "SWARMTWIN_SECURITY_IDENTITY=" + identity, kCyclone};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }

 protected:
  std::string dir_;
  std::string pki_;
};
}  // namespace

TEST_F(CycloneSecureTest, SecureCycloneTalksToSecureCycloneOnTheMissionPki) {
  test::ChildProcess reader(Cyclone("operator-1", {"echo", "--topic", "twin/status", "--count", "3",
                                                   "--timeout", "60"}),
                            dir_ + "/echo.log");
  const auto [code, output] =
      test::RunCommand(Cyclone("twin", {"publish", "--topic", "twin/status", "--count", "3", "--timeout", "60"}),
                       90s);
  EXPECT_EQ(code, 0) << output;
  EXPECT_EQ(reader.WaitExit(60s), 0) << reader.Output();
  EXPECT_NE(reader.Output().find("\"sample\""), std::string::npos) << reader.Output();
}

namespace {
// Runs `swarmtwin-cyclone echo --topic twin/status --count 1` as `identity` against a secure
// Fast DDS twin, with Cyclone's discovery trace (where its handshake outcome is logged) in a file.
struct EchoOutcome {
  int exit_code{-1};
  std::string output;
  std::string trace;
};
EchoOutcome EchoTwinStatus(const CycloneSecureTest& t, const std::string& dir, const std::string& pki,
                           const std::string& identity);
}  // namespace

TEST_F(CycloneSecureTest, SecureCycloneReadsTheFastDdsTwinWhenCycloneBeginsTheHandshake) {
  const EchoOutcome outcome = EchoTwinStatus(*this, dir_, pki_, "operator-1");
  EXPECT_EQ(outcome.exit_code, 0) << outcome.output << "\n" << outcome.trace;
  EXPECT_NE(outcome.output.find("\"sample\""), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.trace.find(") succeeded"), std::string::npos) << outcome.trace;
}

TEST_F(CycloneSecureTest, SecureCycloneCannotDecodeFastDdsDhKeyWhenFastDdsBeginsTheHandshake) {
  const EchoOutcome outcome = EchoTwinStatus(*this, dir_, pki_, "robot-1");
  if (outcome.exit_code == 0) {
    FAIL() << "secure Cyclone DDS as robot-1 now reads the secure Fast DDS twin: the upstream "
              "handshake failure (Fast-DDS#3802, cyclonedds#1547) is gone; update SECURITY.md and "
              "this test.\n"
           << outcome.output;
  }
  EXPECT_EQ(outcome.exit_code, 3) << "expected a timeout (exit 3)\n" << outcome.output;
  EXPECT_NE(outcome.trace.find("Begin handshake reply failed: Failed to convert octet sequence to ASN1 integer"),
            std::string::npos)
      << outcome.trace;
}

namespace {
EchoOutcome EchoTwinStatus(const CycloneSecureTest& t, const std::string& dir, const std::string& pki,
                           const std::string& identity) {
  test::ChildProcess twin({test::kTwinExecutable, "--scenario", test::ScenarioPath("scenario-1-short"),
                           "--security", pki},
                          dir + "/twin.log");
  const std::string trace_config = dir + "/trace-" + identity + ".xml";
  const std::string trace_file = dir + "/trace-" + identity + ".log";
  test::WriteFile(trace_config,
                  "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Tracing>"
                  "<Category>discovery</Category><OutputFile>" + trace_file +
                      "</OutputFile></Tracing></Domain></CycloneDDS>\n");
  auto argv = t.Cyclone(identity, {"echo", "--topic", "twin/status", "--count", "1", "--timeout", "20"});
  argv[1] += ",file://" + trace_config;
  EchoOutcome outcome;
  std::tie(outcome.exit_code, outcome.output) = test::RunCommand(argv, 60s);
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
  outcome.trace = test::ReadFile(trace_file);
  return outcome;
}
}  // namespace

TEST_F(CycloneSecureTest, ASecureCycloneRobotFeedsTheFastDdsTwinOnlyAsItself) {
  // robot-2 begins its handshake with the twin (see the file comment), so it authenticates.
  test::ChildProcess twin({test::kTwinExecutable, "--scenario", test::ScenarioPath("scenario-1-short"),
                           "--security", pki_},
                          dir_ + "/twin.log");
  swarmtwin::dds::Participant operator_participant(swarmtwin::dds::ParticipantOptions{
      .name = "test operator", .security_dir = pki_, .identity = "operator-1"});
  swarmtwin::dds::QueryClient client(operator_participant);
  swarmtwin::msg::MissionStatus status = test::QueryStatus(client, 30s);
  const auto robot = [&](const std::string& id, const std::string& partition) {
    return test::RunCommand(Cyclone("robot-2", {"robot", "--id", id, "--mission", "1", "--samples", "20",
                                                "--uv", "0.5,0.5", "1.5,1.5", "--partition", partition,
                                                "--quiet", "--timeout", "30"}),
                            60s);
  };
  const auto [own_code, own_output] = robot("2", "robot/2");
  ASSERT_EQ(own_code, 0) << own_output;
  EXPECT_TRUE(test::WaitUntil([&] { return (status = test::QueryStatus(client)).samples_accepted() == 20; }, 20s))
      << status.samples_accepted() << " accepted\n" << twin.Output();

  const auto [forged_code, forged_output] = robot("5", "robot/2");
  ASSERT_EQ(forged_code, 0) << forged_output;
  EXPECT_TRUE(test::WaitUntil([&] { return (status = test::QueryStatus(client)).samples_rejected() == 20; }, 20s))
      << status.samples_rejected() << " rejected\n" << twin.Output();
  EXPECT_EQ(status.samples_accepted(), 20u);
  EXPECT_NE(twin.Output().find("refused (other_robot"), std::string::npos) << twin.Output();

  // Its permissions do not let robot-2 write in robot 5's partition at all.
  const auto [denied_code, denied_output] = robot("5", "robot/5");
  EXPECT_EQ(denied_code, 4) << denied_output;
  EXPECT_NE(denied_output.find("Not Allowed By Security"), std::string::npos) << denied_output;
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
}
