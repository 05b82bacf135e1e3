// DDS Security with Cyclone DDS 0.10.2 (Debian's libdds_security_{auth,ac,crypto}.so) on the same
// mission PKI: secure Cyclone <-> Cyclone works, so the PKI and config/dds/cyclonedds-secure.xml
// are right for Cyclone; secure Cyclone <-> Fast DDS 2.9.1 does not authenticate, upstream
// (Fast-DDS#3802, cyclonedds#1547). The second test pins down exactly how it fails, so that the
// day a vendor fixes it, it fails and says so.
#include "tests/security/pki.hpp"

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

TEST_F(CycloneSecureTest, SecureCycloneAndSecureFastDdsDoNotAuthenticateUpstream) {
  test::ChildProcess twin({test::kTwinExecutable, "--scenario", test::ScenarioPath("scenario-1-short"),
                           "--security", pki_},
                          dir_ + "/twin.log");
  const auto [code, output] = test::RunCommand(Cyclone("operator-1", {"status", "--timeout", "20"}), 60s);
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
  const std::string twin_log = twin.Output();
  if (code == 0) {
    FAIL() << "secure Cyclone DDS now gets an answer from the secure Fast DDS twin: the upstream "
              "handshake failure (Fast-DDS#3802, cyclonedds#1547) is gone; update SECURITY.md and "
              "this test.\n"
           << output;
  }
  EXPECT_EQ(code, 3) << "expected a timeout (exit 3)\n" << output;
  // The failure as seen here: the handshake between the two does not complete.
  const bool cyclone_saw_it = output.find("Failed to") != std::string::npos ||
                              output.find("handshake") != std::string::npos;
  const bool fastdds_saw_it = twin_log.find("SECURITY") != std::string::npos;
  EXPECT_TRUE(cyclone_saw_it || fastdds_saw_it)
      << "no handshake error logged by either side\ncyclone:\n" << output << "\ntwin:\n" << twin_log;
}
