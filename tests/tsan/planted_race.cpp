// A data race planted on purpose in our own listener code, for the ThreadSanitizer build only: the
// callback of a services/dds Reader runs on a Fast DDS receive thread and increments a counter that
// the main thread reads without a lock. The samples come from a second process (this program run
// with "write"): within one process Fast DDS delivers on the writer's thread, and its own
// (intercepted) mutexes would then order the accesses. tsan_planted_race.sh runs it with
// tests/tsan.supp in force and passes only if TSan reports the race with a frame of this file, i.e.
// the suppressions hide Fast DDS's own reports and not a race of ours that a Fast DDS thread calls.
#include "services/dds/endpoint.hpp"
#include "tests/integration/dds_samples.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
using namespace std::chrono_literals;

namespace {
constexpr int kSamples = 10;
int samples_seen = 0;  // written by the listener, read by main, unsynchronised: the planted race

void PlantedRaceListener(const msg::MissionCommand&, const eprosima::fastdds::dds::SampleInfo&) { ++samples_seen; }

int Write() {
  sdds::Participant participant;
  sdds::Writer<msg::MissionCommand> writer(participant);
  if (!writer.WaitForMatch(1, 30s)) return 2;
  for (int i = 0; i < kSamples; ++i) writer.Write(swarmtwin::test::MakeSample<msg::MissionCommand>(i % 3));
  return writer.WaitForAcknowledgments(30s) ? 0 : 3;
}
}  // namespace

extern char** environ;

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "write") == 0) return Write();
  sdds::Participant participant;
  sdds::Reader<msg::MissionCommand> reader(participant, PlantedRaceListener);
  char write_arg[] = "write";
  char* child_argv[] = {argv[0], write_arg, nullptr};
  pid_t child = 0;
  if (posix_spawn(&child, "/proc/self/exe", nullptr, nullptr, child_argv, environ) != 0) {
    std::perror("planted_race: posix_spawn");
    return 4;
  }
  int seen = 0;
  for (int i = 0; i < 3000 && seen < kSamples; ++i) {  // at most 30 s, no middleware call
    std::this_thread::sleep_for(10ms);
    seen = samples_seen;  // the racing read
  }
  int status = 0;
  waitpid(child, &status, 0);
  std::printf("planted_race: the listener saw %d samples; the writer exited %d\n", seen, WEXITSTATUS(status));
  return seen > 0 ? 0 : 5;
}
