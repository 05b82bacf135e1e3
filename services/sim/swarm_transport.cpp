#include "services/sim/swarm_transport.hpp"

#include <algorithm>
#include <tuple>

namespace swarmtwin {

void SortForDelivery(SwarmInbox& inbox) {
  const auto by_robot_seq = [](const auto& a, const auto& b) {
    return std::tie(a.robot_id, a.seq) < std::tie(b.robot_id, b.seq);
  };
  std::stable_sort(inbox.states.begin(), inbox.states.end(), by_robot_seq);
  std::stable_sort(inbox.samples.begin(), inbox.samples.end(), by_robot_seq);
  std::stable_sort(inbox.declarations.begin(), inbox.declarations.end(), by_robot_seq);
  std::stable_sort(inbox.niche_messages.begin(), inbox.niche_messages.end(),
                   [](const NicheMessage& a, const NicheMessage& b) {
                     return std::tie(a.from, a.seq) < std::tie(b.from, b.seq);
                   });
  std::stable_sort(inbox.commands.begin(), inbox.commands.end(),
                   [](const MissionCommand& a, const MissionCommand& b) { return a.seq < b.seq; });
}

}  // namespace swarmtwin
