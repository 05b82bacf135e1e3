#include "services/controller/sweep_walk.hpp"

#include <algorithm>
#include <limits>

namespace swarmtwin {
namespace {

// A recruit rejoins within twice the confirmation radius of the niche's best. The sweep's
// exclusion radius (1.5 m) reaches a close neighbour's cue region: a recruit that began its
// climb there, or whose readings on its walk there (a neighbour's flank, stronger than anything
// on this peak) became the niche's best, made a niche of two peaks that never confirmed either.
// A recruit that PSO's pull and an obstacle's repulsion hold away from the niche's best (behind
// a box, for the niche's whole life) walks there by the planner. The paper's niche keeps every
// reading of its recruit: its recruit climbs from the first cue within 1 m, and leaving them out
// there (until the recruit's first PSO state) lost sources of Scenario I.
constexpr double kRejoinDistanceM = 0.5;

}  // namespace

NicheRules SweepNicheRules(const SweepParams& sweep) {
  NicheRules rules;
  rules.exclusion_radius_m = sweep.exclusion_radius_m;
  rules.declared_exclusion_m = sweep.declared_exclusion_m;
  rules.rejoin_distance_m = kRejoinDistanceM;
  rules.avoids_abandoned_peaks = true;
  rules.recruit_delay_steps = sweep.recruit_delay_steps;
  rules.peak_band_sigmas = sweep.peak_band_sigmas;
  return rules;
}

SweepWalk::SweepWalk(RobotId id, const Surface& surface, const SweepParams& sweep, double noise_sigma_mps2,
                     const PaperWalkParams& paper, GoalWalk& goal, std::mt19937_64& rng)
    : params_(sweep),
      noise_sigma_mps2_(noise_sigma_mps2),
      rules_(SweepNicheRules(sweep)),
      sweeper_(id, surface, sweep),
      paper_(surface, paper, rules_, goal, rng),
      surface_(surface),
      max_step_m_(paper.motion.max_step_m),
      max_turn_rad_(paper.motion.max_turn_rad) {}

bool SweepWalk::EnterSweep() {
  if (sweeper_.exhausted()) return false;
  sweeping_ = true;
  sweep_aim_S_.reset();
  cue_track_.reset();  // a cue followed before a niche or PSO is stale
  cue_track_steps_ = 0;
  return true;
}

ControlState SweepWalk::Start() { return EnterSweep() ? ControlState::kDirectedWalk : paper_.Start(); }

ControlState SweepWalk::Wander() {
  revisiting_ = false;
  if (EnterSweep()) return ControlState::kDirectedWalk;
  sweeping_ = false;
  return paper_.Wander();
}

ControlState SweepWalk::Redirect(const Uv& uv_S, const CoverageMap& replica) {
  revisiting_ = false;
  if (EnterSweep()) return ControlState::kDirectedWalk;
  sweeping_ = false;
  return paper_.Redirect(uv_S, replica);  // the sweep is exhausted: the paper's DW from now on
}

WalkBehaviour::Decision SweepWalk::Walk(ControlState mode, const Uv& uv_S, double amplitude_mps2, bool cue,
                                        const Excluded& excluded, const std::map<RobotId, PeerState>& peers,
                                        const CoverageMap& replica) {
  if (sweeping_ && (cue_track_ || cue)) {
    // The sweep keeps to its lane while the cue rises (a line search along the lane), and
    // starts PSO from the lane's best reading once it falls clearly below it, or after
    // track_steps: the lane point nearest the peak is a better start than the cue's edge.
    if (!cue_track_ || amplitude_mps2 > cue_track_->amplitude_mps2) cue_track_ = BestReading{uv_S, amplitude_mps2};
    ++cue_track_steps_;
    const double falling_mps2 = params_.cue_fall_sigmas * noise_sigma_mps2_;
    if (amplitude_mps2 < cue_track_->amplitude_mps2 - falling_mps2 || cue_track_steps_ >= params_.track_steps) {
      const BestReading start = *cue_track_;
      cue_track_.reset();
      cue_track_steps_ = 0;
      if (!excluded(start.uv_S, start.amplitude_mps2)) return Decision{mode, start};
    }
    sweep_aim_S_ = sweeper_.Aim(uv_S, peers, replica);
    if (!sweep_aim_S_) return Decision{Redirect(uv_S, replica), std::nullopt};
    return Decision{mode, std::nullopt};
  }
  if (cue) return Decision{mode, BestReading{uv_S, amplitude_mps2}};
  if (mode == ControlState::kDirectedWalk && sweeping_) {
    sweep_aim_S_ = sweeper_.Aim(uv_S, peers, replica);
    if (!sweep_aim_S_) return Decision{Redirect(uv_S, replica), std::nullopt};
    return Decision{mode, std::nullopt};
  }
  if (mode == ControlState::kDirectedWalk && paper_.DirectedWalkOver(uv_S)) return Decision{Wander(), std::nullopt};
  return Decision{mode, std::nullopt};
}

Uv SweepWalk::Velocity(ControlState mode, const Uv& uv_S, double heading_rad, const AvoidanceHistory& history) {
  if (mode == ControlState::kDirectedWalk && sweeping_ && sweep_aim_S_) {
    return LimitLength(surface_.Displacement(uv_S, *sweep_aim_S_), max_step_m_);
  }
  return paper_.Velocity(mode, uv_S, heading_rad, history);
}

bool SweepWalk::BeginClimb() {
  const bool on_revisit = revisiting_;
  revisiting_ = false;
  sweeping_ = false;
  cue_track_.reset();
  cue_track_steps_ = 0;
  return on_revisit;
}

GiveWayOutcome SweepWalk::GiveWay(RobotId id, const Uv& uv_S, const Uv& velocity_S, bool localising,
                                  const std::map<RobotId, PeerState>& peers) {
  // A robot localising a source has priority over one that is not; between two alike, the
  // lower id.
  std::vector<NearbyRobot> robots;
  for (const auto& [peer_id, peer] : peers) {
    if (surface_.Distance(uv_S, peer.uv_S) >= params_.right_of_way.distance_m) continue;
    const bool theirs = peer.niche_partner.has_value() || peer.control_state == ControlState::kPso ||
                        peer.control_state == ControlState::kNicheApproach;
    robots.push_back(NearbyRobot{peer.uv_S, (theirs && !localising) || (theirs == localising && peer_id < id)});
  }
  const RightOfWayOutcome way = ApplyRightOfWay(surface_, uv_S, velocity_S, robots, waited_steps_, params_.right_of_way);
  waited_steps_ = way.waited ? waited_steps_ + 1 : 0;
  return GiveWayOutcome{way.velocity_S, way.acted};
}

Uv SweepWalk::ExplorationStep(double heading_rad, double step_m, std::mt19937_64& rng) const {
  // Within the steering limit, so that every exploration step moves the robot (a direction
  // behind it costs up to four steps of turning in place).
  std::uniform_real_distribution<double> turn(-max_turn_rad_, max_turn_rad_);
  return step_m * HeadingVector(heading_rad + turn(rng));
}

WalkBehaviour::AtThreshold SweepWalk::AtCoverageThreshold(bool localising, const Uv& uv_S, DeclarationPolicy& policy,
                                                          double threshold_mps2, const Excluded& excluded) {
  // The sweep finishes its plan, any localisation in progress and its revisits before it stops:
  // past the threshold, the rest of the lanes cost little and may hold a source.
  if (!sweeper_.exhausted() || localising || revisiting_) return AtThreshold::kKeepGoing;
  return StartRevisit(uv_S, policy, threshold_mps2, excluded) ? AtThreshold::kRevisit : AtThreshold::kFinished;
}

bool SweepWalk::StartRevisit(const Uv& uv_S, DeclarationPolicy& policy, double threshold_mps2,
                             const Excluded& excluded) {
  if (!params_.revisit || revisited_S_.size() >= static_cast<std::size_t>(params_.max_revisits)) return false;
  const auto revisited = [&](const Uv& cue_S) {
    return std::any_of(revisited_S_.begin(), revisited_S_.end(), [&](const Uv& before_S) {
      return surface_.Distance(cue_S, before_S) <= params_.revisit_radius_m;
    });
  };
  std::optional<Uv> nearest_S;
  double nearest_m = std::numeric_limits<double>::infinity();
  for (const auto& [cue_S, unexplained_mps2] : policy.UnexplainedCues(threshold_mps2)) {
    if (excluded(cue_S, unexplained_mps2) || revisited(cue_S)) continue;
    const double distance_m = surface_.Distance(uv_S, cue_S);
    if (distance_m < nearest_m) {
      nearest_m = distance_m;
      nearest_S = cue_S;
    }
  }
  if (!nearest_S) return false;
  revisited_S_.push_back(*nearest_S);
  sweeping_ = false;
  paper_.WalkTo(uv_S, *nearest_S);
  revisiting_ = true;
  return true;
}

}  // namespace swarmtwin
