// The default DDS profiles keep every participant on this host: loopback only, no multicast.
#include "services/dds/participant.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {
std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
const std::string kDds = std::string(SWARMTWIN_SOURCE_DIR) + "/config/dds/";

std::vector<std::string> Addresses(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  const std::regex re("<" + tag + R"(>\s*([^<\s]+)\s*</)" + tag + ">");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}
}  // namespace

TEST(DefaultProfiles, FastDdsNamesNoInterfaceButLoopback) {
  const std::string xml = Read(kDds + "fastdds-loopback.xml");
  ASSERT_FALSE(xml.empty());
  const auto addresses = Addresses(xml, "address");
  ASSERT_FALSE(addresses.empty());
  for (const auto& a : addresses) EXPECT_EQ(a, "127.0.0.1");
  EXPECT_NE(xml.find("<interfaceWhiteList>"), std::string::npos);
  EXPECT_NE(xml.find("<useBuiltinTransports>false</useBuiltinTransports>"), std::string::npos);
  EXPECT_EQ(xml.find("MulticastLocatorList"), std::string::npos);
  EXPECT_EQ(xml.find("239."), std::string::npos);
}

TEST(DefaultProfiles, CycloneNamesNoInterfaceButLoopbackAndNoMulticast) {
  const std::string path = kDds + "cyclonedds-loopback.xml";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no Cyclone profile in this build";
  const std::string xml = Read(path);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  const std::regex iface(R"re(NetworkInterface[^>]*(name|address)="([^"]+)")re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(xml, m, iface)) << "no NetworkInterface in " << path;
  EXPECT_TRUE(m[2] == "lo" || m[2] == "127.0.0.1") << m[2];
  for (const auto& peer : Addresses(xml, "Peer")) EXPECT_EQ(peer, "127.0.0.1");
}

TEST(DefaultProfiles, NetworkProfileIsNotTheLoopbackFile) {
  // The opt-in network profile must never be what a participant loads without being asked:
  // without SWARMTWIN_DDS_PROFILE every participant loads the loopback file, which is not the
  // network file and names no address but loopback.
  ::unsetenv("SWARMTWIN_DDS_PROFILE");
  const std::filesystem::path loaded = swarmtwin::dds::DefaultProfileFile();
  EXPECT_EQ(loaded.filename(), "fastdds-loopback.xml");
  EXPECT_FALSE(std::filesystem::equivalent(loaded, kDds + "fastdds-network.xml"));
  for (const auto& a : Addresses(Read(loaded.string()), "address")) EXPECT_EQ(a, "127.0.0.1");
  ::setenv("SWARMTWIN_DDS_PROFILE", (kDds + "fastdds-network.xml").c_str(), 1);
  EXPECT_EQ(swarmtwin::dds::DefaultProfileFile(), kDds + "fastdds-network.xml");
  ::unsetenv("SWARMTWIN_DDS_PROFILE");
}
