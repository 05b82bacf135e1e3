#include "services/controller/controller.hpp"

#include "services/common/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>

#include "services/common/error.hpp"
#include "services/controller/paper_walk.hpp"
#include "services/controller/parameters.hpp"
#include "services/controller/sweep_walk.hpp"

namespace swarmtwin {
namespace {

bool IsWalkingState(ControlState state) {
  return state == ControlState::kRandomWalk || state == ControlState::kDirectedWalk;
}

// A recruit still farther than NicheRules::rejoin_distance_m from the niche's best after
// kRejoinSteps of PSO (a minute; a free robot covers 1 m in 20 steps) walks to it by the planner.
constexpr int kRejoinSteps = 20;

// The paper's walk, or the sweep's (which walks as the paper's once its plan is exhausted).
std::unique_ptr<WalkBehaviour> MakeWalk(RobotId id, const Surface& surface, const ControllerParams& params,
                                        GoalWalk& goal, std::mt19937_64& rng) {
  const PaperWalkParams paper{params.motion, params.levy, params.directed_walk};
  if (params.strategy == Strategy::kSweep) {
    return std::make_unique<SweepWalk>(id, surface, params.sweep, params.cue.noise_sigma_mps2, paper, goal, rng);
  }
  NicheRules rules;
  rules.exclusion_radius_m = params.exclusion_radius_m;
  rules.declared_exclusion_m = params.exclusion_radius_m;
  return std::make_unique<PaperWalk>(surface, paper, rules, goal, rng);
}

// The sweep explains readings by the declared sources' models (SweepParams::explain_declared);
// the paper, and the sweep without them, takes readings as they are.
std::unique_ptr<DeclarationPolicy> MakeDeclarationPolicy(const Surface& surface, const ControllerParams& params) {
  if (params.strategy != Strategy::kSweep || !params.sweep.explain_declared) {
    return std::make_unique<RawReadingsPolicy>();
  }
  const SweepParams& sweep = params.sweep;
  DeclaredFieldPolicyParams policy;
  policy.cue = params.cue;
  policy.field = sweep.declared_field;
  policy.refit_period_steps = sweep.refit_period_steps;
  policy.declared_exclusion_m = sweep.declared_exclusion_m;
  policy.joint_fit = sweep.joint_fit;
  policy.joint_min_chi2_drop = sweep.joint_min_chi2_drop;
  policy.joint = sweep.joint;
  policy.split_peaks = sweep.split_peaks;
  policy.refine_declarations = sweep.refine_declarations;
  policy.refine_min_shift_m = sweep.refine_min_shift_m;
  policy.declare_fitted = sweep.declare_fitted;
  return std::make_unique<DeclaredFieldPolicy>(surface, policy);
}

}  // namespace

void ControllerParams::Validate() const {
  motion.Validate();
  for (const ControllerParameter& parameter : ControllerParameters()) {
    if (const std::string problem = parameter.Check(*this); !problem.empty()) {
      throw Error(ErrorCode::kInvalidArgument, "controller." + std::string(parameter.key) + ": " + problem);
    }
  }
  if (!(cue.threshold_mps2() > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                "controller.cue: the threshold background + k_sigma * noise must be > 0, got " +
                    FormatNumber(cue.threshold_mps2()));
  }
  RequireIn(coverage_threshold, Positive(1.0), "controller.coverage_threshold");
}

Controller::Controller(RobotId id, const Surface& surface, ControllerParams params,
                       std::uint64_t seed)
    : id_(id),
      surface_(surface),
      params_(std::move(params)),
      rng_(seed),
      goal_walk_(surface, params_.planner),
      niche_bracket_(params_.confirmation.bracket) {
  params_.Validate();
  if (params_.wait_for_start) {
    started_ = false;
    mode_ = ControlState::kPaused;
    reported_ = ControlState::kPaused;
  }
  policy_ = MakeDeclarationPolicy(surface_, params_);
  walk_ = MakeWalk(id_, surface_, params_, goal_walk_, rng_);
  params_.exclusion_radius_m = walk_->rules().exclusion_radius_m;
  if (started_) {
    mode_ = walk_->Start();
    reported_ = mode_;
  }
  last_mode_ = mode_;
}

ControllerOutput Controller::Step(const RobotObservation& observation, const SwarmInbox& inbox,
                                  const CoverageMap& replica) {
  if (!std::isfinite(observation.time_s) || !observation.uv_S.allFinite() ||
      !std::isfinite(observation.heading_rad) || !std::isfinite(observation.amplitude_mps2)) {
    throw Error(ErrorCode::kInvalidArgument, "Controller::Step: observation of robot " +
                                                 std::to_string(id_.value()) +
                                                 " must be finite (time, uv, heading, amplitude)");
  }
  if (last_time_s_ && observation.time_s < *last_time_s_) {
    throw Error(ErrorCode::kInvalidArgument, "Controller::Step: time must not decrease, got " +
                                                 FormatNumber(observation.time_s) + " after " +
                                                 FormatNumber(*last_time_s_));
  }
  AccountTime(observation.time_s);
  uv_S_ = observation.uv_S;
  heading_rad_ = observation.heading_rad;
  time_s_ = observation.time_s;

  ControllerOutput out;
  out.outbox.robot_id = id_;
  HandlePeerStates(inbox.states);
  HandleCommands(inbox.commands, out);
  policy_->Observe(inbox.samples, Sample{id_, sample_seq_, time_s_, uv_S_, observation.amplitude_mps2});
  HandleDeclarations(inbox.declarations, replica, out);
  if (IsActive()) {
    HandleSamples(inbox.samples);
    HandleNicheMessages(inbox.niche_messages, out);
  }
  if (IsActive() && replica.covered_fraction() >= params_.coverage_threshold) ReachedCoverageThreshold(out);
  if (refine_due_ && mode_ == ControlState::kDone) RefineDeclarations(out);

  const bool ca_active = IsActive() && Move(observation, replica, out);
  reported_ = ca_active ? ControlState::kCollisionAvoidance : mode_;

  PeerState state;
  state.robot_id = id_;
  state.seq = state_seq_++;
  state.mission_time_s = time_s_;
  state.uv_S = uv_S_;
  state.heading_rad = heading_rad_;
  state.control_state = reported_;
  state.niche_partner = partner_;
  state.seconds_in_state = seconds_;
  out.outbox.state = state;

  last_mode_ = mode_;
  last_ca_ = ca_active;
  last_uv_S_ = uv_S_;
  return out;
}

void Controller::ReachedCoverageThreshold(ControllerOutput& out) {
  const auto excluded = [this](const Uv& uv_S, double amplitude_mps2) {
    return NearDeclaredSource(uv_S, amplitude_mps2) || NearActiveNiche(uv_S) || NearAbandonedPeak(uv_S);
  };
  switch (walk_->AtCoverageThreshold(Localising(), uv_S_, *policy_, params_.cue.threshold_mps2(), excluded)) {
    case WalkBehaviour::AtThreshold::kStop:
      LeaveNiche(out);
      mode_ = ControlState::kDone;
      break;
    case WalkBehaviour::AtThreshold::kKeepGoing:
      break;
    case WalkBehaviour::AtThreshold::kRevisit:
      mode_ = ControlState::kDirectedWalk;
      break;
    case WalkBehaviour::AtThreshold::kFinished:
      mode_ = ControlState::kDone;
      walk_finished_ = true;
      refine_due_ = true;
      break;
  }
}

bool Controller::Move(const RobotObservation& observation, const CoverageMap& replica, ControllerOutput& out) {
  UpdateMode(observation, replica, out);
  const RepulsionSum repulsion = TotalRepulsion(surface_, uv_S_, walk_->PeersToRepel(peers_), params_.collision);
  Uv velocity_S = ModeVelocity(repulsion.active_terms > 0);
  // Right of way (the sweep's) acts on the behaviour's step and the walls' and obstacles'
  // repulsion comes after it: turned the other way round, keeping to the right beside an
  // obstacle turned the repulsion's step back into the obstacle, and the body stood pressed
  // against it.
  const GiveWayOutcome way = walk_->GiveWay(id_, uv_S_, velocity_S, Localising(), peers_);
  velocity_S = way.velocity_S;
  if (repulsion.active_terms > 0) velocity_S += repulsion.velocity_S;
  out.command = CommandForVelocity(heading_rad_, velocity_S, params_.motion);
  out.outbox.samples.push_back(Sample{id_, sample_seq_++, time_s_, uv_S_, observation.amplitude_mps2});
  return repulsion.active_terms > 0 || way.acted;
}

void Controller::AccountTime(double time_s) {
  if (last_time_s_) seconds_[static_cast<std::size_t>(reported_)] += time_s - *last_time_s_;
  last_time_s_ = time_s;
}

bool Controller::IsActive() const {
  return mode_ != ControlState::kPaused && mode_ != ControlState::kDone;
}

bool Controller::Localising() const {
  return partner_.has_value() || mode_ == ControlState::kPso || mode_ == ControlState::kNicheApproach;
}

bool Controller::IsFree() const { return IsWalkingState(mode_) && !partner_ && !pending_recruit_; }

void Controller::HandleCommands(const std::vector<MissionCommand>& commands,
                                ControllerOutput& out) {
  for (const MissionCommand& command : commands) {
    switch (command.kind) {
      case MissionCommandKind::kStart:
        if (!started_) {
          started_ = true;
          EnterRandomWalk();
        }
        break;
      case MissionCommandKind::kPause:
        if (IsActive()) {
          mode_before_pause_ = mode_;
          mode_ = ControlState::kPaused;
        }
        break;
      case MissionCommandKind::kResume:
        if (started_ && mode_ == ControlState::kPaused) mode_ = mode_before_pause_;
        break;
      case MissionCommandKind::kAbort:
        if (mode_ != ControlState::kDone) {
          LeaveNiche(out);
          mode_ = ControlState::kDone;
        }
        break;
    }
  }
}

void Controller::HandlePeerStates(const std::vector<PeerState>& states) {
  for (const PeerState& peer : states) {
    if (peer.robot_id == id_) continue;
    auto it = peers_.find(peer.robot_id);
    if (it == peers_.end()) {
      peers_.emplace(peer.robot_id, peer);
    } else if (peer.seq >= it->second.seq) {
      it->second = peer;
    }
  }
}

void Controller::HandleDeclarations(const std::vector<SourceDeclaration>& declarations,
                                    const CoverageMap& replica, ControllerOutput& out) {
  for (const SourceDeclaration& declaration : declarations) {
    if (!seen_declarations_.insert({declaration.robot_id, declaration.seq}).second) continue;
    // The declared models stay where the sources were declared (RefineDeclarations).
    if (declaration.refines_seq) continue;
    // A robot that is done refits its declarations once a new one may change their fits.
    refine_due_ = refine_due_ || walk_finished_;
    AddKnownSource(declaration);
    if (!IsActive()) continue;
    const bool member =
        std::find(declaration.niche_members.begin(), declaration.niche_members.end(), id_) !=
        declaration.niche_members.end();
    if (member && partner_ && *partner_ == declaration.robot_id) {
      // Our niche's initiator declared the source: the niche is done, re-initialise by DW.
      ClearNiche();
      EnterDirectedWalk(replica);
      continue;
    }
    const bool stronger =
        pbest_.amplitude_mps2 > declaration.peak_mps2 + 3.0 * params_.cue.noise_sigma_mps2;
    const bool localising_it =
        (mode_ == ControlState::kPso && !stronger &&
         surface_.Distance(pbest_.uv_S, declaration.uv_S) <= params_.exclusion_radius_m) ||
        (mode_ == ControlState::kNicheApproach &&
         surface_.Distance(goal_walk_.goal_uv_S, declaration.uv_S) <= params_.exclusion_radius_m);
    if (localising_it) {
      // Someone else declared the peak we were climbing: it is not found twice.
      LeaveNiche(out);
      EnterDirectedWalk(replica);
    }
  }
}

void Controller::HandleSamples(const std::vector<Sample>& samples) {
  if (!partner_) return;
  // The niche is local: a recruit's readings far from the initiator's peak (e.g. taken near
  // another source on its way here) must not become the niche's best. The initiator's readings
  // are the niche's own, wherever its climb leads: a recruit that measured them against its own
  // best lost them once the initiator had climbed more than the radius away from it, and then
  // stayed on its own weaker best for the rest of the niche's life, so that the two bests never
  // met and the source went unconfirmed.
  for (const Sample& sample : samples) {
    if (sample.robot_id != *partner_) continue;
    if (initiator_ && surface_.Distance(sample.uv_S, pbest_.uv_S) > params_.exclusion_radius_m) continue;
    const std::optional<double>& rejoin_m = walk_->rules().rejoin_distance_m;
    if (rejoin_m && initiator_ && !partner_arrived_) {
      // The recruit's readings are the niche's from where it rejoins it (NicheRules): those of
      // its walk here may lie on a neighbour's flank.
      if (surface_.Distance(sample.uv_S, pbest_.uv_S) > *rejoin_m) continue;
      partner_arrived_ = true;
    }
    const double amplitude = policy_->Effective(sample.uv_S, sample.amplitude_mps2);
    if (!partner_best_) {
      partner_best_ = BestReading{sample.uv_S, amplitude};
    } else {
      TrackBest(*partner_best_, sample.uv_S, amplitude);
    }
    if (initiator_) AddNicheReading(BestReading{sample.uv_S, amplitude});
  }
}

void Controller::HandleNicheMessages(const std::vector<NicheMessage>& messages,
                                     ControllerOutput& out) {
  std::vector<const NicheMessage*> requests;
  for (const NicheMessage& message : messages) {
    if (message.to != id_ || message.from == id_) continue;
    switch (message.kind) {
      case NicheMessageKind::kRequest:
        requests.push_back(&message);
        break;
      case NicheMessageKind::kAccept:
        if (mode_ == ControlState::kPso && initiator_ && !partner_ && pending_recruit_ &&
            *pending_recruit_ == message.from && message.niche_id == niche_id_) {
          partner_ = message.from;
          partner_best_.reset();
          partner_arrived_ = false;
          pending_recruit_.reset();
        } else {
          // A late or stale acceptance: tell the robot it is not needed.
          SendNiche(NicheMessageKind::kRelease, message.from, message.niche_id, uv_S_, out);
        }
        break;
      case NicheMessageKind::kDecline:
        if (pending_recruit_ && *pending_recruit_ == message.from &&
            message.niche_id == niche_id_) {
          declined_.insert(message.from);
          pending_recruit_.reset();
          recruit_wait_steps_ = params_.niche.recruit_retry_steps;  // ask the next one now
        }
        break;
      case NicheMessageKind::kRelease:
        if (partner_ && *partner_ == message.from && message.niche_id == niche_id_) {
          if (initiator_ && mode_ == ControlState::kPso) {
            // The recruit gave up; keep climbing and recruit another neighbour.
            declined_.insert(message.from);
            partner_.reset();
            partner_best_.reset();
            partner_arrived_ = false;
            recruit_wait_steps_ = params_.niche.recruit_retry_steps;
          } else {
            ClearNiche();
            EnterRandomWalk();
          }
        }
        break;
    }
  }
  if (!requests.empty()) AnswerNicheRequests(requests, out);
}

void Controller::AnswerNicheRequests(const std::vector<const NicheMessage*>& requests, ControllerOutput& out) {
  // Accept the nearest requester if free (ties: lower id, the inbox order); decline the others.
  const NicheMessage* chosen = nullptr;
  if (IsFree()) {
    double best_distance = std::numeric_limits<double>::infinity();
    for (const NicheMessage* request : requests) {
      const auto peer = peers_.find(request->from);
      const Uv& where_S = peer != peers_.end() ? peer->second.uv_S : request->target_uv_S;
      const double distance = surface_.Distance(uv_S_, where_S);
      if (distance < best_distance) {
        best_distance = distance;
        chosen = request;
      }
    }
  }
  for (const NicheMessage* request : requests) {
    if (request == chosen) continue;
    SendNiche(NicheMessageKind::kDecline, request->from, request->niche_id, uv_S_, out);
  }
  if (chosen == nullptr) return;
  partner_ = chosen->from;
  partner_best_.reset();
  niche_id_ = chosen->niche_id;
  initiator_ = false;
  EnterNicheApproach(chosen->target_uv_S);
  SendNiche(NicheMessageKind::kAccept, chosen->from, chosen->niche_id, chosen->target_uv_S, out);
}

bool Controller::NearDeclaredSource(const Uv& uv_S, double amplitude_mps2) const {
  const double radius_m = walk_->rules().declared_exclusion_m;
  // A reading clearly stronger than a declared source's peak is not that source's field: the
  // declaration was a weaker peak (a shell's side lobe) and the stronger one is still to find.
  const double margin_mps2 = 3.0 * params_.cue.noise_sigma_mps2;
  for (const SourceDeclaration& source : known_sources_) {
    if (surface_.Distance(uv_S, source.uv_S) <= radius_m &&
        amplitude_mps2 <= source.peak_mps2 + margin_mps2) {
      return true;
    }
  }
  return false;
}

bool Controller::NearActiveNiche(const Uv& uv_S) const {
  for (const auto& [peer_id, peer] : peers_) {
    if (partner_ && peer_id == *partner_) continue;
    const bool localising = peer.control_state == ControlState::kPso || peer.niche_partner.has_value();
    if (localising && peer.niche_partner != id_ &&
        surface_.Distance(uv_S, peer.uv_S) <= params_.exclusion_radius_m) {
      return true;
    }
  }
  return false;
}

bool Controller::CueDetected(double amplitude_mps2) const {
  const double margin_mps2 = policy_->CueMargin(uv_S_);
  return amplitude_mps2 > params_.cue.threshold_mps2() + margin_mps2 &&
         !NearDeclaredSource(uv_S_, amplitude_mps2) &&
         !NearActiveNiche(uv_S_) && !NearAbandonedPeak(uv_S_);
}

bool Controller::NearAbandonedPeak(const Uv& uv_S) const {
  return std::any_of(abandoned_S_.begin(), abandoned_S_.end(), [&](const Uv& peak_S) {
    return surface_.Distance(uv_S, peak_S) <= walk_->rules().declared_exclusion_m;
  });
}

void Controller::TrackBest(BestReading& best, const Uv& uv_S, double amplitude_mps2) {
  if (amplitude_mps2 > best.amplitude_mps2) best = BestReading{uv_S, amplitude_mps2};
}

bool Controller::YieldsToOtherNiche() const {
  const std::uint32_t own_lowest =
      partner_ ? std::min(id_.value(), partner_->value()) : id_.value();
  for (const auto& [peer_id, peer] : peers_) {
    if (partner_ && peer_id == *partner_) continue;
    if (peer.niche_partner == id_) continue;
    const bool in_niche = peer.control_state == ControlState::kPso ||
                          (peer.niche_partner && peer.control_state == ControlState::kCollisionAvoidance);
    if (!in_niche) continue;
    if (surface_.Distance(peer.uv_S, pbest_.uv_S) > params_.exclusion_radius_m) continue;
    const std::uint32_t other_lowest = peer.niche_partner
                                           ? std::min(peer_id.value(), peer.niche_partner->value())
                                           : peer_id.value();
    if (other_lowest < own_lowest) return true;
  }
  return false;
}

void Controller::AddNicheReading(const BestReading& reading) {
  niche_bracket_.Add(surface_, reading.uv_S, reading.amplitude_mps2);
  if (walk_->rules().peak_band_sigmas) niche_readings_.push_back(reading);
}

NichePeak Controller::CurrentPeak() const {
  return NichePeak{niche_id_, *niche_bracket_.best_uv_S(), niche_bracket_.best_mps2(), revisit_niche_};
}

bool Controller::ConfirmationHolds() {
  if (!initiator_ || !partner_ || !partner_best_) return false;
  return surface_.Distance(pbest_.uv_S, partner_best_->uv_S) <= params_.confirmation.radius_m &&
         niche_bracket_.Complete(surface_) && policy_->NeedsSource(CurrentPeak());
}

void Controller::UpdateMode(const RobotObservation& observation, const CoverageMap& replica,
                            ControllerOutput& out) {
  const double amplitude = policy_->Effective(observation.uv_S, observation.amplitude_mps2);
  switch (mode_) {
    case ControlState::kRandomWalk:
    case ControlState::kDirectedWalk:
      WalkStep(amplitude, replica, out);
      break;
    case ControlState::kNicheApproach:
      ApproachStep(amplitude, out);
      break;
    case ControlState::kPso:
      ClimbStep(amplitude, replica, out);
      break;
    default:
      break;
  }
}

void Controller::WalkStep(double amplitude, const CoverageMap& replica, ControllerOutput& out) {
  const auto excluded = [this](const Uv& uv_S, double amplitude_mps2) {
    return NearDeclaredSource(uv_S, amplitude_mps2) || NearActiveNiche(uv_S) || NearAbandonedPeak(uv_S);
  };
  const WalkBehaviour::Decision decision =
      walk_->Walk(mode_, uv_S_, amplitude, CueDetected(amplitude), excluded, peers_, replica);
  mode_ = decision.mode;
  if (decision.climb_from) EnterPso(*decision.climb_from, /*initiator=*/true, out);
}

void Controller::ApproachStep(double amplitude, ControllerOutput& out) {
  // Only the cue of the niche's own peak counts: on its way a recruit may cross another
  // source's cue, which it must not start climbing.
  const double to_target_m = surface_.Distance(uv_S_, goal_walk_.goal_uv_S);
  const double cue_radius_m = walk_->rules().rejoin_distance_m.value_or(params_.exclusion_radius_m);
  if ((CueDetected(amplitude) && to_target_m <= cue_radius_m) ||
      to_target_m <= params_.niche.approach_arrival_radius_m) {
    EnterPso(BestReading{uv_S_, amplitude}, /*initiator=*/false, out);
  } else if (goal_walk_.steps_left <= 0) {
    LeaveNiche(out);
    EnterRandomWalk();
  }
}

void Controller::ClimbStep(double amplitude, const CoverageMap& replica, ControllerOutput& out) {
  TrackBest(pbest_, uv_S_, amplitude);
  if (initiator_) AddNicheReading(BestReading{uv_S_, amplitude});
  ++pso_steps_;
  if (NearDeclaredSource(pbest_.uv_S, pbest_.amplitude_mps2) || (initiator_ && NearAbandonedPeak(pbest_.uv_S))) {
    // Climbing a peak that is already declared, or one whose niche it abandoned (from a start
    // beyond its radius): re-initialise as after a declaration.
    LeaveNiche(out);
    EnterDirectedWalk(replica);
    return;
  }
  if (pso_steps_ > params_.niche.max_pso_steps || (initiator_ && YieldsToOtherNiche())) {
    if (walk_->rules().avoids_abandoned_peaks && pso_steps_ > params_.niche.max_pso_steps) {
      abandoned_S_.push_back(pbest_.uv_S);
    }
    LeaveNiche(out);
    EnterRandomWalk();
    return;
  }
  if (ConfirmationHolds()) {
    Declare(replica, out);
    return;
  }
  const std::optional<double>& rejoin_m = walk_->rules().rejoin_distance_m;
  if (rejoin_m && !initiator_ && partner_best_ && pso_steps_ >= kRejoinSteps &&
      partner_best_->amplitude_mps2 > pbest_.amplitude_mps2 &&
      surface_.Distance(uv_S_, partner_best_->uv_S) > *rejoin_m) {
    // A minute into its climb the recruit is still far from the niche's best: PSO's pull and
    // an obstacle's repulsion balance (a recruit stood behind a box for the niche's whole life,
    // and the source was never confirmed). It walks there by the planner.
    EnterNicheApproach(partner_best_->uv_S);
    return;
  }
  if (initiator_ && !partner_) {
    ++recruit_wait_steps_;
    if (recruit_wait_steps_ >= params_.niche.recruit_retry_steps) {
      pending_recruit_.reset();
      Recruit(out);
    }
  }
}

Uv Controller::ModeVelocity(bool ca_active) {
  const double step_m = params_.motion.max_step_m;
  switch (mode_) {
    case ControlState::kRandomWalk:
    case ControlState::kDirectedWalk:
      return walk_->Velocity(mode_, uv_S_, heading_rad_, AvoidanceHistory{ca_active, last_ca_, last_uv_S_});
    case ControlState::kNicheApproach:
      return goal_walk_.Step(surface_, uv_S_, step_m);
    case ControlState::kPso: {
      const Uv v_prev_S = (last_mode_ == ControlState::kPso && last_uv_S_)
                              ? surface_.Displacement(*last_uv_S_, uv_S_)
                              : Uv::Zero();
      const BestReading& gbest =
          (partner_best_ && partner_best_->amplitude_mps2 > pbest_.amplitude_mps2) ? *partner_best_
                                                                                   : pbest_;
      Uv velocity_S = PsoVelocity(params_.pso, v_prev_S, surface_.Displacement(uv_S_, pbest_.uv_S),
                                  surface_.Displacement(uv_S_, gbest.uv_S), rng_);
      velocity_S = LimitLength(velocity_S, step_m);
      if (velocity_S.norm() < params_.pso.min_step_m) {
        velocity_S = walk_->ExplorationStep(heading_rad_, params_.pso.min_step_m, rng_);
      }
      return velocity_S;
    }
    default:
      return Uv::Zero();
  }
}

void Controller::EnterRandomWalk() { mode_ = walk_->Wander(); }

void Controller::EnterDirectedWalk(const CoverageMap& replica) { mode_ = walk_->Redirect(uv_S_, replica); }

void Controller::EnterNicheApproach(const Uv& target_uv_S) {
  walk_->BeginApproach();
  mode_ = ControlState::kNicheApproach;
  goal_walk_.SetGoal(target_uv_S);
  goal_walk_.steps_left = params_.niche.approach_timeout_steps;
}

void Controller::EnterPso(const BestReading& start, bool initiator, ControllerOutput& out) {
  const bool on_revisit = walk_->BeginClimb();
  if (initiator) revisit_niche_ = on_revisit;
  mode_ = ControlState::kPso;
  pbest_ = start;
  pso_steps_ = 0;
  if (!initiator) return;  // a recruit keeps its niche
  initiator_ = true;
  niche_bracket_.Reset();
  niche_readings_.clear();
  AddNicheReading(start);
  niche_id_ = (static_cast<std::uint64_t>(id_.value()) << 32) | ++niche_counter_;
  partner_.reset();
  partner_best_.reset();
  partner_arrived_ = false;
  declined_.clear();
  pending_recruit_.reset();
  if (walk_->rules().recruit_delay_steps > 0) {
    // Recruit once the climb has gone on for a while (the PSO step's counter reaches the retry
    // count after the delay): a start on a declared source's flank is abandoned before anyone
    // leaves its lane for it.
    recruit_wait_steps_ = params_.niche.recruit_retry_steps - walk_->rules().recruit_delay_steps;
    return;
  }
  Recruit(out);
}

void Controller::Recruit(ControllerOutput& out) {
  recruit_wait_steps_ = 0;
  std::optional<RobotId> nearest;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const auto& [peer_id, peer] : peers_) {
    if (!IsWalkingState(peer.control_state) || peer.niche_partner || declined_.count(peer_id) > 0) {
      continue;
    }
    const double distance = surface_.Distance(uv_S_, peer.uv_S);
    if (distance < best_distance) {  // peers_ is ordered by id: ties go to the lower id
      best_distance = distance;
      nearest = peer_id;
    }
  }
  if (!nearest) return;  // nobody free: retry after recruit_retry_steps
  pending_recruit_ = nearest;
  SendNiche(NicheMessageKind::kRequest, *nearest, niche_id_, pbest_.uv_S, out);
}

void Controller::Declare(const CoverageMap& replica, ControllerOutput& out) {
  SourceDeclaration declaration;
  declaration.robot_id = id_;
  declaration.seq = declaration_seq_++;
  declaration.mission_time_s = time_s_;
  const Uv proposed_S = walk_->rules().peak_band_sigmas ? PeakCentroid() : *niche_bracket_.best_uv_S();
  declaration.uv_S = policy_->DeclaredPosition(CurrentPeak(), proposed_S);
  declaration.peak_mps2 = niche_bracket_.best_mps2();
  declaration.niche_members = {id_, *partner_};
  seen_declarations_.insert({declaration.robot_id, declaration.seq});
  AddKnownSource(declaration);
  out.outbox.declarations.push_back(declaration);
  ClearNiche();
  EnterDirectedWalk(replica);
}

void Controller::AddKnownSource(const SourceDeclaration& declaration) {
  known_sources_.push_back(declaration);
  policy_->AddSource(declaration);
}

void Controller::RefineDeclarations(ControllerOutput& out) {
  refine_due_ = false;
  for (const SourceDeclaration& declaration : policy_->Refine(id_, time_s_, declaration_seq_)) {
    seen_declarations_.insert({id_, declaration.seq});
    // A new source the refinements' fits needed (the policy has added it already).
    if (!declaration.refines_seq) known_sources_.push_back(declaration);
    out.outbox.declarations.push_back(declaration);
  }
}

Uv Controller::PeakCentroid() const {
  // The best reading is the maximum of many noisy readings and sits wherever the noise put it on
  // the peak's flat top; the readings within peak_band_sigmas noise σ of it surround the peak,
  // and their centroid (taken relative to the best, so it is right across a cylinder's seam)
  // is a steadier estimate.
  const Uv& best_S = *niche_bracket_.best_uv_S();
  const double floor_mps2 =
      niche_bracket_.best_mps2() - *walk_->rules().peak_band_sigmas * params_.cue.noise_sigma_mps2;
  Uv sum_S = Uv::Zero();
  int count = 0;
  for (const BestReading& reading : niche_readings_) {
    if (reading.amplitude_mps2 < floor_mps2) continue;
    const Uv d_S = surface_.Displacement(best_S, reading.uv_S);
    if (d_S.norm() > params_.confirmation.bracket.probe_max_m) continue;
    sum_S += d_S;
    ++count;
  }
  if (count == 0) return best_S;
  return surface_.Normalize(best_S + sum_S / count);
}

void Controller::SendNiche(NicheMessageKind kind, RobotId to, std::uint64_t niche_id,
                           const Uv& target_uv_S, ControllerOutput& out) {
  out.outbox.niche_messages.push_back(
      NicheMessage{kind, id_, to, niche_id, niche_seq_++, target_uv_S, time_s_});
}

void Controller::LeaveNiche(ControllerOutput& out) {
  if (partner_) SendNiche(NicheMessageKind::kRelease, *partner_, niche_id_, uv_S_, out);
  ClearNiche();
}

void Controller::ClearNiche() {
  partner_.reset();
  partner_best_.reset();
  partner_arrived_ = false;
  pending_recruit_.reset();
  initiator_ = false;
  declined_.clear();
}

}  // namespace swarmtwin
