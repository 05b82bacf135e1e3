#include "services/dds/participant_slot.hpp"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace swarmtwin::dds {
namespace {

using namespace std::chrono_literals;

// Ports far from any DDS domain of the tests (the default mapping starts at 7400).
constexpr SlotPorts kPorts{.port_base = 41000, .domain_gain = 250, .participant_gain = 2,
                           .metatraffic_unicast_offset = 10, .user_unicast_offset = 11};
constexpr int kDomain = 3;

class SlotLeaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/swarmtwin-slots-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    folder_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::optional<SlotLease> Acquire() { return SlotLease::Acquire(kDomain, 4, 15s, kPorts, folder_); }

  // What a SIGKILLed holder leaves: the slot's file, unlocked, renewed `ago` before now.
  void LeaveCrashedHolder(int slot, std::chrono::seconds ago) {
    const std::string path = folder_ + "/swarmtwin_slot_d" + std::to_string(kDomain) + "_" + std::to_string(slot);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    const auto renewed = std::chrono::system_clock::now() - ago;
    const timespec when{std::chrono::system_clock::to_time_t(renewed), 0};
    const timespec times[2] = {when, when};
    ASSERT_EQ(::futimens(fd, times), 0);
    ::close(fd);
  }

  std::string folder_;
};

TEST_F(SlotLeaseTest, LiveLeasesTakeDifferentSlotsLowestFirst) {
  auto first = Acquire();
  auto second = Acquire();
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->slot(), 0);
  EXPECT_EQ(second->slot(), 1);
}

TEST_F(SlotLeaseTest, ASlotReleasedCleanlyIsFreeAtOnce) {
  { auto lease = Acquire(); ASSERT_TRUE(lease); EXPECT_EQ(lease->slot(), 0); }
  auto again = Acquire();
  ASSERT_TRUE(again);
  EXPECT_EQ(again->slot(), 0);
}

TEST_F(SlotLeaseTest, ACrashedHoldersSlotIsSkippedUntilItsQuarantineHasPassed) {
  LeaveCrashedHolder(0, 2s);    // killed 2 s ago: its peers may still write to its port
  LeaveCrashedHolder(1, 60s);   // killed a minute ago: forgotten by its peers (quarantine 15 s)
  auto lease = Acquire();
  ASSERT_TRUE(lease);
  EXPECT_EQ(lease->slot(), 1);
  auto next = Acquire();
  ASSERT_TRUE(next);
  EXPECT_EQ(next->slot(), 2);
}

TEST_F(SlotLeaseTest, ASlotWhoseUdpPortAnotherProcessBoundIsSkipped) {
  // A DDS participant without shared memory (no lease file) holding slot 0's metatraffic port.
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(kPorts.Metatraffic(kDomain, 0)));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(s, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  auto lease = Acquire();
  ::close(s);
  ASSERT_TRUE(lease);
  EXPECT_EQ(lease->slot(), 1);
}

TEST_F(SlotLeaseTest, NoFreeSlotGivesNoLeaseSoFastDdsChooses) {
  for (int slot = 0; slot < 4; ++slot) LeaveCrashedHolder(slot, 1s);
  EXPECT_FALSE(Acquire().has_value());
}

}  // namespace
}  // namespace swarmtwin::dds
