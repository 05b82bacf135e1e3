#include "services/controller/paper_walk.hpp"

#include <cmath>
#include <numbers>

namespace swarmtwin {
namespace {

int StepsFor(double distance_m, double step_m) {
  return static_cast<int>(std::ceil(distance_m / step_m));
}

}  // namespace

PaperWalk::PaperWalk(const Surface& surface, const PaperWalkParams& params, const NicheRules& rules, GoalWalk& goal,
                     std::mt19937_64& rng)
    : surface_(surface), params_(params), rules_(rules), goal_(goal), rng_(rng) {}

ControlState PaperWalk::Wander() {
  walk_steps_left_ = 0;
  return ControlState::kRandomWalk;
}

ControlState PaperWalk::Redirect(const Uv& uv_S, const CoverageMap& replica) {
  const std::optional<Uv> goal_S = ChooseDirectedWalkGoal(replica, params_.directed_walk, rng_);
  if (!goal_S) return Wander();
  return WalkTo(uv_S, *goal_S);
}

ControlState PaperWalk::WalkTo(const Uv& uv_S, const Uv& goal_uv_S) {
  goal_.SetGoal(goal_uv_S);
  const double length_m = goal_.planner.PathLength(uv_S).value_or(surface_.Distance(uv_S, goal_.goal_uv_S));
  goal_.steps_left = static_cast<int>(std::ceil(params_.directed_walk.timeout_factor *
                                                StepsFor(length_m, params_.motion.max_step_m))) +
                     10;
  return ControlState::kDirectedWalk;
}

WalkBehaviour::Decision PaperWalk::Walk(ControlState mode, const Uv& uv_S, double amplitude_mps2, bool cue,
                                        const Excluded&, const std::map<RobotId, PeerState>&,
                                        const CoverageMap&) {
  if (cue) return Decision{mode, BestReading{uv_S, amplitude_mps2}};
  if (mode == ControlState::kDirectedWalk && DirectedWalkOver(uv_S)) return Decision{Wander(), std::nullopt};
  return Decision{mode, std::nullopt};
}

bool PaperWalk::DirectedWalkOver(const Uv& uv_S) const {
  return surface_.Distance(uv_S, goal_.goal_uv_S) <= params_.directed_walk.arrival_radius_m || goal_.steps_left <= 0;
}

Uv PaperWalk::Velocity(ControlState mode, const Uv& uv_S, double heading_rad, const AvoidanceHistory& history) {
  const double step_m = params_.motion.max_step_m;
  if (mode == ControlState::kRandomWalk) {
    // A new walk when the current one is used up, after a CA episode (the old heading led
    // into the wall, obstacle or robot), and when CA has cancelled the walk's last step (the
    // heading points into a corner or wall whose repulsion balances it: without a new
    // heading the robot stood still until the walk's budget ran out, up to 80 steps).
    const bool cancelled = history.last_ca && history.ca_active && history.last_uv_S &&
                           surface_.Distance(*history.last_uv_S, uv_S) < 0.1 * step_m;
    if (walk_steps_left_ <= 0 || (history.last_ca && !history.ca_active) || cancelled) {
      StartWalkSegment(heading_rad);
    }
    --walk_steps_left_;
    return step_m * HeadingVector(walk_heading_rad_);
  }
  return goal_.Step(surface_, uv_S, step_m);
}

void PaperWalk::StartWalkSegment(double heading_rad) {
  std::uniform_real_distribution<double> heading(0.0, 2.0 * std::numbers::pi);
  walk_heading_rad_ = heading(rng_);
  const double length_m = SampleLevyLength(params_.levy, rng_);
  const double turn_rad = std::abs(WrapAngle(walk_heading_rad_ - heading_rad));
  walk_steps_left_ = StepsFor(length_m, params_.motion.max_step_m) +
                     StepsFor(turn_rad, params_.motion.max_turn_rad);
}

std::vector<Uv> PaperWalk::PeersToRepel(const std::map<RobotId, PeerState>& peers) const {
  std::vector<Uv> peers_uv_S;
  peers_uv_S.reserve(peers.size());
  for (const auto& [peer_id, peer] : peers) peers_uv_S.push_back(peer.uv_S);
  return peers_uv_S;
}

Uv PaperWalk::ExplorationStep(double, double step_m, std::mt19937_64& rng) const {
  // A uniformly random direction (the body turns towards it by at most max_turn_rad per step):
  // keeping the current heading would explore only along one line.
  std::uniform_real_distribution<double> direction(-std::numbers::pi, std::numbers::pi);
  return step_m * HeadingVector(direction(rng));
}

}  // namespace swarmtwin
