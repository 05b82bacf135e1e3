#include "services/sim/dds_transport.hpp"

#include "services/common/error.hpp"

#include <thread>

namespace swarmtwin::sim {

using wire::ForRobot;
using wire::ToMsg;

DdsSwarmTransport::DdsSwarmTransport(dds::Participant& participant, const Surface& surface,
                                     const std::vector<RobotId>& local_robots,
                                     DdsTransportOptions options)
    : surface_(surface),
      context_{.surface = &surface, .mission_id = options.mission_id},
      options_(options),
      local_(local_robots.begin(), local_robots.end()),
      router_(local_robots),
      state_reader_(participant),
      sample_reader_(participant),
      report_reader_(participant),
      niche_reader_(participant),
      command_reader_(participant) {
  for (const RobotId robot : local_robots) {
    const auto own = options_.robot_participants.find(robot);
    if (own != options_.robot_participants.end()) {
      own_writers_[robot] = std::make_unique<RobotWriters>(*own->second);
    } else if (!shared_writers_) {
      shared_writers_ = std::make_unique<RobotWriters>(participant);
    }
  }
  // Lockstep needs every local message back through the readers: a robot's writers on another
  // participant must be matched with them before the first step.
  if (own_writers_.empty()) return;
  const std::size_t writers = own_writers_.size() + (shared_writers_ ? 1 : 0);
  const auto matched = [&] {
    return state_reader_.WaitForMatch(writers, options_.discovery_timeout) &&
           sample_reader_.WaitForMatch(writers, options_.discovery_timeout) &&
           report_reader_.WaitForMatch(writers, options_.discovery_timeout) &&
           niche_reader_.WaitForMatch(writers, options_.discovery_timeout);
  };
  if (!matched()) {
    throw Error(ErrorCode::kTimeout,
                "DdsSwarmTransport: the robots' own participants were not all matched within " +
                    std::to_string(options_.discovery_timeout.count()) + " ms (state reader: " +
                    std::to_string(state_reader_.matched()) + " of " + std::to_string(writers) +
                    " writers, niche reader: " + std::to_string(niche_reader_.matched()) + ")");
  }
}

DdsSwarmTransport::RobotWriters& DdsSwarmTransport::WritersOf(RobotId robot) {
  const auto own = own_writers_.find(robot);
  if (own != own_writers_.end()) return *own->second;
  SWARMTWIN_DEMAND(shared_writers_ != nullptr);
  return *shared_writers_;
}

void DdsSwarmTransport::Publish(const SwarmOutbox& outbox) {
  const RobotId robot = outbox.robot_id;
  RobotWriters& writers = WritersOf(robot);
  if (!outbox.samples.empty()) {
    samples_sent_[robot] += outbox.samples.size();
    for (std::size_t i = 0; i < outbox.samples.size(); i += msg::MAX_SAMPLES_PER_BATCH) {
      const auto end = std::min(outbox.samples.size(), i + msg::MAX_SAMPLES_PER_BATCH);
      const std::vector<Sample> part(outbox.samples.begin() + static_cast<std::ptrdiff_t>(i),
                                     outbox.samples.begin() + static_cast<std::ptrdiff_t>(end));
      writers.sample.Write(ToMsg(robot, batch_seq_[robot]++, part, context_));
      ++published_;
    }
  }
  if (outbox.state) {
    writers.state.Write(ToMsg(*outbox.state, samples_sent_[robot], context_));
    ++published_;
  }
  for (const auto& declaration : outbox.declarations) {
    writers.report.Write(ToMsg(declaration, context_));
    ++published_;
  }
  for (const auto& message : outbox.niche_messages) {
    writers.niche.Write(ToMsg(message, context_));
    ++published_;
  }
}

void DdsSwarmTransport::Drain() {
  // Messages of another mission on the same domain are not for this swarm.
  auto foreign = [&](std::uint32_t mission_id) {
    if (mission_id == context_.mission_id) return false;
    ++dropped_;
    return true;
  };
  auto arrived = [&](RobotId sender) -> SwarmOutbox& {
    if (local_.count(sender)) ++received_local_;
    SwarmOutbox& outbox = arrived_[sender];
    outbox.robot_id = sender;
    return outbox;
  };
  for (const auto& wire : sample_reader_.Take()) {
    if (foreign(wire.mission_id())) continue;
    auto samples = ForRobot(wire);
    auto& outbox = arrived(RobotId(wire.robot_id()));
    outbox.samples.insert(outbox.samples.end(), samples.begin(), samples.end());
  }
  for (const auto& wire : state_reader_.Take()) {
    if (foreign(wire.mission_id())) continue;
    const auto state = ForRobot(wire);
    if (!state) {
      ++dropped_;
      if (local_.count(RobotId(wire.robot_id()))) ++received_local_;
      continue;
    }
    // Keep-last semantics: a newer state replaces an older one not yet delivered.
    arrived(state->robot_id).state = *state;
  }
  for (const auto& wire : report_reader_.Take()) {
    if (foreign(wire.mission_id())) continue;
    const auto declaration = ForRobot(wire);
    auto& outbox = arrived(RobotId(wire.robot_id()));
    if (declaration) outbox.declarations.push_back(*declaration);
  }
  for (const auto& wire : niche_reader_.Take()) {
    if (foreign(wire.mission_id())) continue;
    const auto message = ForRobot(wire);
    if (!message) {
      ++dropped_;
      if (local_.count(RobotId(wire.from_robot()))) ++received_local_;
      continue;
    }
    arrived(message->from).niche_messages.push_back(*message);
  }
  for (const auto& wire : command_reader_.Take()) {
    if (foreign(wire.mission_id())) continue;
    if (const auto command = ForRobot(wire)) {
      commands_.push_back(*command);
    } else {
      ++dropped_;
    }
  }
}

void DdsSwarmTransport::EndStep(std::int64_t step) {
  const auto deadline = std::chrono::steady_clock::now() + options_.delivery_timeout;
  Drain();
  while (received_local_ < published_) {
    if (std::chrono::steady_clock::now() >= deadline) {
      throw Error(ErrorCode::kTimeout,
                  "DdsSwarmTransport: step " + std::to_string(step) + ": only " +
                      std::to_string(received_local_) + " of " + std::to_string(published_) +
                      " messages came back through DDS within " +
                      std::to_string(options_.delivery_timeout.count()) + " ms");
    }
    state_reader_.WaitForData(std::chrono::milliseconds(1));
    Drain();
  }
  for (auto& [sender, outbox] : arrived_) router_.Publish(outbox);
  arrived_.clear();
  router_.EndStep(step);
  for (const auto& command : commands_) router_.InjectCommand(command);
  commands_.clear();
}

SwarmInbox DdsSwarmTransport::Collect(RobotId robot) { return router_.Collect(robot); }

bool DdsSwarmTransport::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  auto acknowledged = [&](RobotWriters& w) {
    return w.state.WaitForAcknowledgments(timeout) && w.sample.WaitForAcknowledgments(timeout) &&
           w.report.WaitForAcknowledgments(timeout) && w.niche.WaitForAcknowledgments(timeout);
  };
  if (shared_writers_ && !acknowledged(*shared_writers_)) return false;
  for (auto& [robot, writers] : own_writers_) {
    if (!acknowledged(*writers)) return false;
  }
  return true;
}

}  // namespace swarmtwin::sim
