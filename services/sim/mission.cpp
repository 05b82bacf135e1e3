#include "services/sim/mission.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <utility>

#include "services/common/error.hpp"
#include "services/common/range.hpp"

namespace swarmtwin {
namespace {

// Stream tags of DeriveSeed.
constexpr std::uint64_t kStartStream = 1;
constexpr std::uint64_t kControllerStream = 2;
constexpr std::uint64_t kSensorStream = 3;

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::string UvText(const Uv& uv_S) {
  return "(" + std::to_string(uv_S.x()) + ", " + std::to_string(uv_S.y()) + ")";
}

}  // namespace

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ index) ^ (stream * 0xD1B54A32D192ED03ULL));
}

void MissionParams::Validate() const {
  if (robot_count < 1 || robot_count > 1000) {
    throw Error(ErrorCode::kInvalidArgument,
                "MissionParams::robot_count: expected an integer in [1, 1000], got " +
                    std::to_string(robot_count));
  }
  for (const RobotId& robot : local_robots) {
    if (robot.value() < 1 || static_cast<int>(robot.value()) > robot_count) {
      throw Error(ErrorCode::kInvalidArgument,
                  "MissionParams::local_robots: robot id " + std::to_string(robot.value()) +
                      " is outside [1, " + std::to_string(robot_count) + "]");
    }
  }
  if (!start_uv_S.empty() && static_cast<int>(start_uv_S.size()) != robot_count) {
    throw Error(ErrorCode::kInvalidArgument,
                "MissionParams::start_uv_S: expected none or one per robot (" +
                    std::to_string(robot_count) + "), got " + std::to_string(start_uv_S.size()));
  }
  RequireIn(start_clearance_m, AtLeast(0.0), "MissionParams::start_clearance_m");
  RequireIn(start_separation_m, AtLeast(0.0), "MissionParams::start_separation_m");
  RequireIn(time_limit_s, Above(0.0), "MissionParams::time_limit_s");
  RequireIn(real_time_factor, AtLeast(0.0), "MissionParams::real_time_factor");
  RequireIn(coverage_record_period_s, Above(0.0), "MissionParams::coverage_record_period_s");
  if (track_every_ticks < 1) {
    throw Error(ErrorCode::kInvalidArgument,
                "MissionParams::track_every_ticks: expected an integer >= 1, got " +
                    std::to_string(track_every_ticks));
  }
  for (const Uv& uv_S : ground_truth_uv_S) {
    if (!uv_S.allFinite()) {
      throw Error(
          ErrorCode::kInvalidArgument,
          "MissionParams::ground_truth_uv_S: expected finite positions, got " + UvText(uv_S));
    }
  }
  RequireIn(source_match_radius_m, Above(0.0), "MissionParams::source_match_radius_m");
}

bool MissionResult::AllSourcesFound() const {
  return std::all_of(sources.begin(), sources.end(),
                     [](const SourceOutcome& source) { return source.found; });
}

std::vector<StartPose> DrawStartPoses(const Surface& surface, const MissionParams& params,
                                      double body_clearance_m) {
  params.Validate();
  std::mt19937_64 rng(DeriveSeed(params.seed, 0, kStartStream));
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  std::vector<StartPose> poses;
  poses.reserve(static_cast<std::size_t>(params.robot_count));
  if (!params.start_uv_S.empty()) {
    for (std::size_t i = 0; i < params.start_uv_S.size(); ++i) {
      const Uv& uv_S = params.start_uv_S[i];
      if (!BodyFits(surface, uv_S, body_clearance_m)) {
        throw Error(ErrorCode::kInvalidArgument,
                    "DrawStartPoses: start_uv_S[" + std::to_string(i) + "] = " + UvText(uv_S) +
                        " is off the patch, in an obstacle or within " +
                        std::to_string(body_clearance_m) + " m of one");
      }
      poses.push_back(StartPose{uv_S, heading(rng)});
    }
    return poses;
  }
  const double clearance_m = std::max(params.start_clearance_m, body_clearance_m);
  std::uniform_real_distribution<double> u(0.0, surface.u_length_m());
  std::uniform_real_distribution<double> v(0.0, surface.v_length_m());
  constexpr int kAttemptsPerRobot = 10000;
  for (int robot = 0; robot < params.robot_count; ++robot) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerRobot && !placed; ++attempt) {
      const Uv uv_S(u(rng), v(rng));
      if (!BodyFits(surface, uv_S, clearance_m)) continue;
      const bool separated = std::all_of(poses.begin(), poses.end(), [&](const StartPose& pose) {
        return surface.Distance(pose.uv_S, uv_S) >= params.start_separation_m;
      });
      if (!separated) continue;
      poses.push_back(StartPose{uv_S, heading(rng)});
      placed = true;
    }
    if (!placed) {
      throw Error(ErrorCode::kInvalidArgument,
                  "DrawStartPoses: could not place robot " + std::to_string(robot + 1) + " of " +
                      std::to_string(params.robot_count) + " with " + std::to_string(clearance_m) +
                      " m clearance and " + std::to_string(params.start_separation_m) +
                      " m separation; use fewer robots or smaller start_clearance_m / "
                      "start_separation_m");
    }
  }
  return poses;
}

Mission::Mission(const Surface& surface, const VibrationField& field, MissionConfig config,
                 SwarmTransport& transport)
    : Mission(surface, field, std::move(config), &transport) {}

Mission::Mission(const Surface& surface, const VibrationField& field, MissionConfig config)
    : Mission(surface, field, std::move(config), nullptr) {}

Mission::Mission(const Surface& surface, const VibrationField& field, MissionConfig config,
                 SwarmTransport* transport)
    : surface_(surface),
      config_(std::move(config)),
      transport_(transport),
      replica_(surface, config_.coverage) {
  config_.mission.Validate();
  config_.body.Validate();
  config_.controller.Validate();
  // Every process draws the start poses of the whole swarm, so that the same seed places each
  // robot at the same spot wherever it is simulated.
  const std::vector<StartPose> all_starts =
      DrawStartPoses(surface_, config_.mission, config_.body.clearance_m);
  local_ = config_.mission.local_robots;
  if (local_.empty()) {
    for (int i = 1; i <= config_.mission.robot_count; ++i) local_.emplace_back(static_cast<std::uint32_t>(i));
  }
  std::sort(local_.begin(), local_.end());
  local_.erase(std::unique(local_.begin(), local_.end()), local_.end());
  if (transport_ == nullptr) {
    owned_transport_ = std::make_unique<InProcessTransport>(local_);
    transport_ = owned_transport_.get();
  }
  const std::size_t count = local_.size();
  controllers_.reserve(count);
  bodies_.reserve(count);
  for (const RobotId& id : local_) {
    const std::size_t index = id.value();  // 1-based: seeds are derived from the robot id
    const StartPose& start = all_starts[index - 1];
    starts_.push_back(start);
    controllers_.emplace_back(id, surface_, config_.controller,
                              DeriveSeed(config_.mission.seed, index, kControllerStream));
    bodies_.emplace_back(surface_, field, config_.body, config_.sensor,
                         DeriveSeed(config_.mission.seed, index, kSensorStream), start.uv_S,
                         start.heading_rad);
  }
  outboxes_.resize(count);
  tracks_.resize(count);
}

Mission::~Mission() = default;

double Mission::time_s() const { return static_cast<double>(tick_) * config_.body.gait_cycle_s; }

bool Mission::Step() {
  if (finished_) return false;
  const double now_s = time_s();
  for (std::size_t i = 0; i < controllers_.size(); ++i) {
    InchwormBody& body = bodies_[i];
    const SwarmInbox inbox = transport_->Collect(controllers_[i].id());
    ObserveRemote(inbox);
    RobotObservation observation;
    observation.time_s = now_s;
    observation.uv_S = body.uv_S();
    observation.heading_rad = body.heading_rad();
    observation.amplitude_mps2 = body.Sense();
    ControllerOutput output = controllers_[i].Step(observation, inbox, replica_);
    body.Execute(output.command);
    transport_->Publish(output.outbox);
    outboxes_[i] = std::move(output.outbox);
  }
  transport_->EndStep(tick_);
  for (const SwarmOutbox& outbox : outboxes_) {
    for (const Sample& sample : outbox.samples) replica_.Observe(sample.uv_S);
    declarations_.insert(declarations_.end(), outbox.declarations.begin(),
                         outbox.declarations.end());
  }
  Record(now_s);
  if (hook_) {
    TickReport report;
    report.tick = tick_;
    report.time_s = now_s;
    report.covered_fraction = replica_.covered_fraction();
    report.outboxes = &outboxes_;
    hook_(report);
  }
  ++tick_;
  const bool all_done = std::all_of(controllers_.begin(), controllers_.end(),
                                    [](const auto& c) { return c.mode() == ControlState::kDone; });
  finished_ = all_done || time_s() >= config_.mission.time_limit_s;
  return true;
}

bool Mission::IsLocal(RobotId robot) const {
  return std::binary_search(local_.begin(), local_.end(), robot);
}

void Mission::ObserveRemote(const SwarmInbox& inbox) {
  // Local robots' samples and declarations are taken from their outboxes after each tick; only
  // robots simulated elsewhere reach this process through the inboxes.
  if (local_.size() == static_cast<std::size_t>(config_.mission.robot_count)) return;
  for (const Sample& sample : inbox.samples) {
    if (!IsLocal(sample.robot_id) && surface_.IsInspectable(sample.uv_S)) replica_.Observe(sample.uv_S);
  }
  for (const SourceDeclaration& declaration : inbox.declarations) {
    if (!IsLocal(declaration.robot_id) &&
        remote_declarations_.emplace(declaration.robot_id, declaration.seq).second) {
      declarations_.push_back(declaration);
    }
  }
}

void Mission::Record(double time_s) {
  const double covered = replica_.covered_fraction();
  if (!time_to_threshold_s_ && covered >= config_.controller.coverage_threshold) {
    time_to_threshold_s_ = time_s;
  }
  if (time_s >= next_coverage_record_s_) {
    coverage_.push_back(CoveragePoint{time_s, covered});
    next_coverage_record_s_ += config_.mission.coverage_record_period_s;
  }
  if (tick_ % config_.mission.track_every_ticks == 0) {
    for (std::size_t i = 0; i < controllers_.size(); ++i) {
      tracks_[i].push_back(
          TrackPoint{time_s, outboxes_[i].state ? outboxes_[i].state->uv_S : bodies_[i].uv_S(),
                     controllers_[i].state()});
    }
  }
}

MissionResult Mission::Run() {
  const auto wall_start = std::chrono::steady_clock::now();
  const double factor = config_.mission.real_time_factor;
  while (Step()) {
    if (factor > 0.0) {
      std::this_thread::sleep_until(wall_start +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(time_s() / factor)));
    }
  }
  return Result();
}

MissionResult Mission::Result() const {
  MissionResult result;
  result.seed = config_.mission.seed;
  result.ticks = tick_;
  result.end_time_s = time_s();
  result.all_robots_done = std::all_of(controllers_.begin(), controllers_.end(), [](const auto& c) {
    return c.mode() == ControlState::kDone;
  });
  result.time_to_threshold_s = time_to_threshold_s_;
  result.final_covered_fraction = replica_.covered_fraction();
  result.declarations = declarations_;
  result.coverage = coverage_;
  if (result.coverage.empty() || result.coverage.back().time_s < result.end_time_s) {
    result.coverage.push_back(CoveragePoint{result.end_time_s, result.final_covered_fraction});
  }
  const std::vector<Uv>& truth = config_.mission.ground_truth_uv_S;
  for (const Uv& uv_S : truth) {
    SourceOutcome source;
    source.truth_uv_S = uv_S;
    result.sources.push_back(source);
  }
  // Each source as declared, where the last of its refinements put it, in the order declared.
  std::vector<SourceDeclaration> final_declarations;
  for (const SourceDeclaration& declaration : declarations_) {
    if (!declaration.refines_seq) {
      final_declarations.push_back(declaration);
      continue;
    }
    ++result.refinements;
    for (SourceDeclaration& declared : final_declarations) {
      if (declared.robot_id == declaration.robot_id && declared.seq == *declaration.refines_seq) {
        declared.uv_S = declaration.uv_S;
      }
    }
  }
  for (const SourceDeclaration& declaration : final_declarations) {
    std::optional<std::size_t> nearest;
    double nearest_m = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < truth.size(); ++s) {
      const double distance = surface_.Distance(truth[s], declaration.uv_S);
      if (distance < nearest_m) {
        nearest_m = distance;
        nearest = s;
      }
    }
    if (!nearest || nearest_m > config_.mission.source_match_radius_m) {
      ++result.unmatched_declarations;
      continue;
    }
    SourceOutcome& source = result.sources[*nearest];
    if (source.found) {
      ++result.duplicate_declarations;
      continue;
    }
    source.found = true;
    source.found_uv_S = declaration.uv_S;
    source.error_m = nearest_m;
    source.time_found_s = declaration.mission_time_s;
    source.declared_by = declaration.robot_id;
    source.niche_members = declaration.niche_members;
  }
  for (std::size_t i = 0; i < controllers_.size(); ++i) {
    RobotOutcome robot;
    robot.robot_id = controllers_[i].id();
    robot.start = starts_[i];
    robot.seconds_in_state = controllers_[i].seconds_in_state();
    robot.final_state = controllers_[i].state();
    robot.track = tracks_[i];
    result.robots.push_back(std::move(robot));
  }
  return result;
}

}  // namespace swarmtwin
