#pragma once
/// The simulated swarm's messages over real DDS: every robot's state, samples, source
/// declarations and niche messages are written on the IDL topics (exactly what real robots write,
/// so the twin and any other DDS application see them), and everything robots receive is read back
/// from those topics — including messages of robots in other processes or of other vendors.
///
/// One writer per topic serves all robots of this process (robot/state and robot/samples are keyed
/// by robot id, so each robot is its own instance with its own transient-local history).
/// Lockstep: EndStep waits until this process's own readers have received everything its robots
/// published in the step, then routes what arrived to the robots' inboxes (never a robot's own
/// messages; niche messages only to their addressee), sorted by SortForDelivery. With only local
/// robots the mission is then the same as over InProcessTransport for the same seed. Messages
/// of remote robots are delivered at the first EndStep after they arrive.
/// Used from the mission's thread only.

#include "services/dds/endpoint.hpp"
#include "services/sim/in_process_transport.hpp"
#include "services/wire/robot_wire.hpp"

#include <chrono>
#include <map>
#include <memory>
#include <set>

namespace swarmtwin::sim {

struct DdsTransportOptions {
  std::uint32_t mission_id{1};
  /// How long EndStep waits for the process's own messages to come back through DDS.
  std::chrono::milliseconds delivery_timeout{std::chrono::seconds(10)};
  /// Robots that write through a participant of their own (with DDS Security: robot N's
  /// identity, writing in partition robot/N); the others write through the transport's
  /// participant. Each must outlive the transport.
  std::map<RobotId, dds::Participant*> robot_participants;
  /// With robot_participants, how long the constructor waits until the transport's readers have
  /// matched every local robot's writers (with DDS Security: the participants' handshakes).
  std::chrono::milliseconds discovery_timeout{std::chrono::seconds(60)};
};

class DdsSwarmTransport final : public SwarmTransport {
 public:
  /// `participant` and `surface` must outlive the transport.
  /// @throws swarmtwin::Error (kTimeout) if robots with participants of their own were not
  /// matched within options.discovery_timeout.
  DdsSwarmTransport(dds::Participant& participant, const Surface& surface,
                    const std::vector<RobotId>& local_robots, DdsTransportOptions options);

  void Publish(const SwarmOutbox& outbox) override;
  /// @throws swarmtwin::Error (kTimeout) if the step's own messages did not come back in time.
  void EndStep(std::int64_t step) override;
  SwarmInbox Collect(RobotId robot) override;

  /// True once every reliable reader (the twin among them) acknowledged all that was written.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  /// Messages received that were malformed (an enumerator out of range) or of another mission,
  /// and dropped.
  std::uint64_t dropped() const { return dropped_; }

 private:
  void Drain();

  struct RobotWriters {
    explicit RobotWriters(dds::Participant& participant)
        : state(participant), sample(participant), report(participant), niche(participant) {}
    dds::Writer<msg::RobotState> state;
    dds::Writer<msg::VibrationSampleBatch> sample;
    dds::Writer<msg::SourceReport> report;
    dds::Writer<msg::NicheMessage> niche;
  };
  RobotWriters& WritersOf(RobotId robot);

  const Surface& surface_;
  wire::WireContext context_;
  DdsTransportOptions options_;
  std::set<RobotId> local_;
  InProcessTransport router_;
  std::map<RobotId, std::uint64_t> batch_seq_;
  std::map<RobotId, std::uint64_t> samples_sent_;
  std::uint64_t published_{0};      // local messages written
  std::uint64_t received_local_{0};  // local messages read back
  std::uint64_t dropped_{0};
  std::map<RobotId, SwarmOutbox> arrived_;  // by sender, since the last EndStep
  std::vector<MissionCommand> commands_;

  // The writers of robots without a participant of their own (one set for all of them), and
  // of each robot with one.
  std::unique_ptr<RobotWriters> shared_writers_;
  std::map<RobotId, std::unique_ptr<RobotWriters>> own_writers_;
  dds::Reader<msg::RobotState> state_reader_;
  dds::Reader<msg::VibrationSampleBatch> sample_reader_;
  dds::Reader<msg::SourceReport> report_reader_;
  dds::Reader<msg::NicheMessage> niche_reader_;
  dds::Reader<msg::MissionCommand> command_reader_;
};

}  // namespace swarmtwin::sim
