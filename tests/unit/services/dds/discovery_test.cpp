// SWARMTWIN_DISCOVERY picks the participant profile of every swarmtwin program.
#include "services/dds/discovery.hpp"

#include "services/common/error.hpp"
#include "services/dds/participant.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {
const std::string kDds = std::string(SWARMTWIN_SOURCE_DIR) + "/config/dds/";

class DiscoveryEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    ::unsetenv("SWARMTWIN_DISCOVERY");
    ::unsetenv("SWARMTWIN_DDS_PROFILE");
  }
  void TearDown() override { SetUp(); }
};
}  // namespace

TEST_F(DiscoveryEnv, UnsetOrSimpleKeepsTheRequestedProfileAndTheLoopbackFile) {
  EXPECT_FALSE(swarmtwin::dds::DiscoveryProfileName());
  EXPECT_EQ(swarmtwin::dds::ResolveParticipantProfile("swarmtwin_participant", false), "swarmtwin_participant");
  ::setenv("SWARMTWIN_DISCOVERY", "simple", 1);
  EXPECT_FALSE(swarmtwin::dds::DiscoveryProfileName());
  EXPECT_EQ(std::filesystem::path(swarmtwin::dds::DefaultProfileFile()).filename(), "fastdds-loopback.xml");
}

TEST_F(DiscoveryEnv, DsPicksTheClientProfileAndTheDiscoveryServerFile) {
  ::setenv("SWARMTWIN_DISCOVERY", "ds", 1);
  EXPECT_EQ(swarmtwin::dds::ResolveParticipantProfile("swarmtwin_participant", false), "swarmtwin_ds_client");
  EXPECT_EQ(std::filesystem::path(swarmtwin::dds::DefaultProfileFile()).filename(),
            "fastdds-discovery-server.xml");
  // A profile the caller chose on purpose is kept; a file named by SWARMTWIN_DDS_PROFILE wins.
  EXPECT_EQ(swarmtwin::dds::ResolveParticipantProfile("my_profile", false), "my_profile");
  ::setenv("SWARMTWIN_DDS_PROFILE", "/x/host.xml", 1);
  EXPECT_EQ(swarmtwin::dds::DefaultProfileFile(), "/x/host.xml");
}

TEST_F(DiscoveryEnv, AnyOtherValueNamesAProfile) {
  ::setenv("SWARMTWIN_DISCOVERY", "site_b_client", 1);
  EXPECT_EQ(swarmtwin::dds::ResolveParticipantProfile("swarmtwin_participant", false), "site_b_client");
}

TEST_F(DiscoveryEnv, DiscoveryServerWithSecurityIsRefusedNamingWhy) {
  ::setenv("SWARMTWIN_DISCOVERY", "ds", 1);
  try {
    swarmtwin::dds::ResolveParticipantProfile("swarmtwin_participant", true);
    FAIL() << "no error";
  } catch (const swarmtwin::Error& e) {
    EXPECT_EQ(e.code(), swarmtwin::ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("SWARMTWIN_DISCOVERY=ds: Fast DDS 2.9.1 has no secure Discovery Server"),
              std::string::npos)
        << e.what();
  }
}

TEST(DiscoveryServerProfile, NamesNoAddressButLoopbackAndNoMulticast) {
  std::ifstream in(kDds + "fastdds-discovery-server.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  ASSERT_FALSE(xml.empty());
  const std::regex re(R"(<address>\s*([^<\s]+)\s*</address>)");
  int n = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it, ++n) {
    EXPECT_EQ((*it)[1], "127.0.0.1");
  }
  EXPECT_GT(n, 0);
  EXPECT_EQ(xml.find("MulticastLocatorList"), std::string::npos);
  for (const char* profile : {"swarmtwin_ds_client", "swarmtwin_ds_server", "swarmtwin_ds_backup"}) {
    EXPECT_NE(xml.find(std::string("profile_name=\"") + profile + "\""), std::string::npos) << profile;
  }
}
