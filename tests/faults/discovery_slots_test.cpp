// Discovery under the loss-injecting test transport ($SWARMTWIN_DDS_TEST_LOSS) when participants
// sit in slots 4 and up. Unicast discovery reaches a participant only through the metatraffic
// ports of the slots it probes; Fast DDS's test transport by itself probes slots 0-3 only, so a
// twin started after four participants (slot 4 or up) and a fifth participant (slot 5) never met.
// That was the rare "robot found no twin within 30 s" of the fault tier: the twin process starts
// more slowly than the robot processes started with it. This test takes slots 0-4 in its own
// process first, so that the twin lands in slot 5, and asks the twin from the participant in slot 4.
#include "tests/faults/fault_support.hpp"
#include "tests/support/twin_client.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <unistd.h>

namespace test = swarmtwin::test;
namespace sdds = swarmtwin::dds;
using namespace std::chrono_literals;

namespace {
// The RTPS port mapping's metatraffic unicast port of a slot.
unsigned MetatrafficPort(int domain_id, unsigned slot) { return 7400 + 250 * domain_id + 10 + 2 * slot; }

bool HasPort(const std::vector<unsigned>& ports, unsigned port) {
  return std::find(ports.begin(), ports.end(), port) != ports.end();
}
}  // namespace

TEST(DiscoverySlots, ParticipantsInSlotsFourAndFiveFindEachOtherUnderTheTestTransport) {
  setenv("SWARMTWIN_DDS_TEST_LOSS", "0", 1);
  std::vector<std::unique_ptr<sdds::Participant>> participants;
  for (int i = 0; i < 5; ++i) participants.push_back(std::make_unique<sdds::Participant>());
  const int domain = participants.front()->domain_id();
  const auto slot_port = [domain](unsigned slot) { return MetatrafficPort(domain, slot); };
  const auto own = test::UdpPortsOf(getpid());
  for (unsigned slot = 0; slot < 5; ++slot) {
    ASSERT_TRUE(HasPort(own, slot_port(slot))) << "this test needs slots 0-4 for itself; slot " << slot
                                                     << " (port " << slot_port(slot) << ") is not its own";
  }

  test::ChildProcess twin({test::kTwinExecutable, "--scenario", test::ScenarioPath("scenario-1-short")},
                          test::MakeTempDir("discovery-slots") + "/twin.log");
  ASSERT_TRUE(test::WaitUntil([&] { return HasPort(test::UdpPortsOf(twin.pid()), slot_port(5)); }, 30s))
      << "the twin did not take slot 5 (port " << slot_port(5) << "): " << twin.Output();

  sdds::QueryClient client(*participants.back());
  const auto status = test::QueryStatus(client, 30s);
  EXPECT_EQ(status.robots_alive(), 0u);
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
}
