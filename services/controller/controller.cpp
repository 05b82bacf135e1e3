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

namespace swarmtwin {
namespace {

void RequireFinitePositive(double value, const std::string& name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "ControllerParams::" + name +
                                                 ": expected a finite number > 0, got " +
                                                 FormatNumber(value));
  }
}

void RequireFiniteNonNegative(double value, const std::string& name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "ControllerParams::" + name +
                                                 ": expected a finite number >= 0, got " +
                                                 FormatNumber(value));
  }
}

void RequireAtLeast(int value, int minimum, const std::string& name) {
  if (value < minimum) {
    throw Error(ErrorCode::kInvalidArgument,
                "ControllerParams::" + name + ": expected an integer >= " +
                    FormatNumber(minimum) + ", got " + FormatNumber(value));
  }
}

bool IsWalkingState(ControlState state) {
  return state == ControlState::kRandomWalk || state == ControlState::kDirectedWalk;
}

// A recruit that is still farther than kRejoinDistanceM (twice the confirmation radius) from
// the niche's best after kRejoinSteps of PSO (a minute; a free robot covers 1 m in 20 steps)
// walks to it by the planner (Strategy::kSweep).
constexpr int kRejoinSteps = 20;
constexpr double kRejoinDistanceM = 0.5;
int StepsFor(double distance_m, double step_m) {
  return static_cast<int>(std::ceil(distance_m / step_m));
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
  policy.flank_check = sweep.flank_check;
  policy.flank_margin = sweep.flank_margin;
  policy.joint_fit = sweep.joint_fit;
  policy.joint_min_chi2_drop = sweep.joint_min_chi2_drop;
  policy.joint = sweep.joint;
  policy.split_peaks = sweep.split_peaks;
  policy.refine_declarations = sweep.refine_declarations;
  policy.refine_min_shift_m = sweep.refine_min_shift_m;
  policy.declare_fitted = sweep.declare_fitted;
  return std::make_unique<DeclaredFieldPolicy>(surface, policy, params.confirmation.bracket);
}

}  // namespace

void ControllerParams::Validate() const {
  motion.Validate();
  levy.Validate();
  pso.Validate();
  directed_walk.Validate();
  planner.Validate();
  collision.Validate();
  sweep.Validate();
  RequireFiniteNonNegative(cue.background_mps2, "cue.background_mps2");
  RequireFiniteNonNegative(cue.noise_sigma_mps2, "cue.noise_sigma_mps2");
  RequireFinitePositive(cue.k_sigma, "cue.k_sigma");
  if (!(cue.threshold_mps2() > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                "ControllerParams::cue: threshold background + k_sigma * noise must be > 0, got " +
                    FormatNumber(cue.threshold_mps2()));
  }
  RequireAtLeast(niche.recruit_retry_steps, 1, "niche.recruit_retry_steps");
  RequireAtLeast(niche.approach_timeout_steps, 1, "niche.approach_timeout_steps");
  RequireFinitePositive(niche.approach_arrival_radius_m, "niche.approach_arrival_radius_m");
  RequireAtLeast(niche.max_pso_steps, 1, "niche.max_pso_steps");
  RequireFinitePositive(confirmation.radius_m, "confirmation.radius_m");
  confirmation.bracket.Validate();
  RequireFiniteNonNegative(exclusion_radius_m, "exclusion_radius_m");
  if (!std::isfinite(coverage_threshold) || coverage_threshold <= 0.0 || coverage_threshold > 1.0) {
    throw Error(ErrorCode::kInvalidArgument,
                "ControllerParams::coverage_threshold: expected a number in (0, 1], got " +
                    FormatNumber(coverage_threshold));
  }
}

Controller::Controller(RobotId id, const Surface& surface, ControllerParams params,
                       std::uint64_t seed)
    : id_(id),
      surface_(surface),
      params_(std::move(params)),
      rng_(seed),
      niche_bracket_(params_.confirmation.bracket),
      planner_(surface, params_.planner) {
  params_.Validate();
  if (params_.wait_for_start) {
    started_ = false;
    mode_ = ControlState::kPaused;
    reported_ = ControlState::kPaused;
  }
  policy_ = MakeDeclarationPolicy(surface_, params_);
  if (params_.strategy == Strategy::kSweep) {
    params_.exclusion_radius_m = params_.sweep.exclusion_radius_m;
    sweeper_.emplace(id_, surface_, params_.sweep);
    if (started_) {
      EnterSweep();
      reported_ = mode_;
    }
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
  if (IsActive() && replica.covered_fraction() >= params_.coverage_threshold) {
    if (!sweeper_) {
      LeaveNiche(out);
      mode_ = ControlState::kDone;
    } else if (sweeper_->exhausted() && !partner_ && mode_ != ControlState::kPso &&
               mode_ != ControlState::kNicheApproach && !revisiting_) {
      // The sweep finishes its plan, any localisation in progress and its revisits before it
      // stops: past the threshold, the rest of the lanes cost little and may hold a source.
      if (!StartRevisit()) {
        mode_ = ControlState::kDone;
        sweep_finished_ = true;
        refine_due_ = true;
      }
    }
  }
  if (refine_due_ && mode_ == ControlState::kDone) RefineDeclarations(out);

  reported_ = mode_;
  bool ca_active = false;
  if (IsActive()) {
    UpdateMode(observation, replica, out);
    std::vector<Uv> peers_uv_S;
    if (!sweeper_) {
      // The sweep replaces the repulsion between robots by right of way (below).
      peers_uv_S.reserve(peers_.size());
      for (const auto& [peer_id, peer] : peers_) peers_uv_S.push_back(peer.uv_S);
    }
    const RepulsionSum repulsion = TotalRepulsion(surface_, uv_S_, peers_uv_S, params_.collision);
    ca_active = repulsion.active_terms > 0;
    Uv velocity_S = ModeVelocity(ca_active);
    if (sweeper_) {
      // Right of way acts on the behaviour's step and the walls' and obstacles' repulsion comes
      // after it: turned the other way round, keeping to the right beside an obstacle turned the
      // repulsion's step back into the obstacle, and the body stood pressed against it (199
      // ticks in a generated scenario).
      const RightOfWayOutcome way =
          ApplyRightOfWay(surface_, uv_S_, velocity_S, NearbyForRightOfWay(), waited_steps_,
                          params_.sweep.right_of_way);
      velocity_S = way.velocity_S;
      waited_steps_ = way.waited ? waited_steps_ + 1 : 0;
      ca_active = ca_active || way.acted;
    }
    if (repulsion.active_terms > 0) velocity_S += repulsion.velocity_S;
    if (ca_active) {
      reported_ = ControlState::kCollisionAvoidance;
    } else {
      reported_ = mode_;
    }
    out.command = CommandForVelocity(heading_rad_, velocity_S, params_.motion);
    out.outbox.samples.push_back(
        Sample{id_, sample_seq_++, time_s_, uv_S_, observation.amplitude_mps2});
  } else {
    reported_ = mode_;
  }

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

void Controller::AccountTime(double time_s) {
  if (last_time_s_) seconds_[static_cast<std::size_t>(reported_)] += time_s - *last_time_s_;
  last_time_s_ = time_s;
}

bool Controller::IsActive() const {
  return mode_ != ControlState::kPaused && mode_ != ControlState::kDone;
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
    refine_due_ = refine_due_ || sweep_finished_;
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
         surface_.Distance(goal_uv_S_, declaration.uv_S) <= params_.exclusion_radius_m);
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
  // met and the source went unconfirmed (a source beside a wall in a generated scenario).
  for (const Sample& sample : samples) {
    if (sample.robot_id != *partner_) continue;
    if (initiator_ && surface_.Distance(sample.uv_S, pbest_.uv_S) > params_.exclusion_radius_m) continue;
    if (sweeper_ && initiator_ && !partner_arrived_) {
      // The sweep's recruit's readings are the niche's from where it begins its climb, within
      // kRejoinDistanceM of the niche's best. Those of its walk here may lie on a neighbour's
      // flank within the niche's 1.5 m radius: one stronger than anything on this peak stayed
      // the niche's best, 0.86 m from the initiator's, and the niche never confirmed it: a 900 s
      // niche, abandoned and formed again three times over. The paper mode keeps them: its
      // recruit climbs from the first cue within 1 m, and leaving them out there (until the
      // recruit's first PSO state) lost two sources of Scenario I in 100 seeds.
      if (surface_.Distance(sample.uv_S, pbest_.uv_S) > kRejoinDistanceM) continue;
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
  if (requests.empty()) return;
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
  const double radius_m =
      sweeper_ ? params_.sweep.declared_exclusion_m : params_.exclusion_radius_m;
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

bool Controller::OnDeclaredFlank(const Uv& uv_S) const {
  // A lane crossing a known source's cue region has its best reading level with the source along
  // the lane (the field falls off from the source), a second source's lane best lies level with
  // that source instead.
  if (!sweeper_ || params_.sweep.flank_band_m <= 0.0) return false;
  for (const SourceDeclaration& source : known_sources_) {
    const Uv d_S = surface_.Displacement(source.uv_S, uv_S);
    if (d_S.norm() <= params_.exclusion_radius_m && std::abs(d_S.y()) < params_.sweep.flank_band_m) {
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
    return surface_.Distance(uv_S, peak_S) <= params_.sweep.declared_exclusion_m;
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
  if (sweeper_) niche_readings_.push_back(reading);
  policy_->AddNicheReading(reading.uv_S, reading.amplitude_mps2);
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
      if (sweeping_ && (cue_track_ || CueDetected(amplitude))) {
        // The sweep keeps to its lane while the cue rises (a line search along the lane), and
        // starts PSO from the lane's best reading once it falls clearly below it, or after
        // track_steps: the lane point nearest the peak is a better start than the cue's edge.
        if (!cue_track_ || amplitude > cue_track_->amplitude_mps2) {
          cue_track_ = BestReading{uv_S_, amplitude};
        }
        ++cue_track_steps_;
        const double falling_mps2 = params_.sweep.cue_fall_sigmas * params_.cue.noise_sigma_mps2;
        if (amplitude < cue_track_->amplitude_mps2 - falling_mps2 ||
            cue_track_steps_ >= params_.sweep.track_steps) {
          const BestReading start = *cue_track_;
          cue_track_.reset();
          cue_track_steps_ = 0;
          if (!NearDeclaredSource(start.uv_S, start.amplitude_mps2) && !OnDeclaredFlank(start.uv_S) &&
              !NearActiveNiche(start.uv_S) && !NearAbandonedPeak(start.uv_S)) {
            EnterPso(start, /*initiator=*/true, out);
            break;
          }
        }
        sweep_aim_S_ = sweeper_->Aim(uv_S_, peers_, replica);
        if (!sweep_aim_S_) EnterDirectedWalk(replica);
      } else if (CueDetected(amplitude)) {
        EnterPso(BestReading{uv_S_, amplitude}, /*initiator=*/true, out);
      } else if (mode_ == ControlState::kDirectedWalk && sweeping_) {
        sweep_aim_S_ = sweeper_->Aim(uv_S_, peers_, replica);
        if (!sweep_aim_S_) EnterDirectedWalk(replica);  // exhausted: the paper's DW from now on
      } else if (mode_ == ControlState::kDirectedWalk &&
                 (surface_.Distance(uv_S_, goal_uv_S_) <= params_.directed_walk.arrival_radius_m ||
                  goal_steps_left_ <= 0)) {
        EnterRandomWalk();
      }
      break;
    case ControlState::kNicheApproach: {
      // Only the cue of the niche's own peak counts: on its way a recruit may cross another
      // source's cue, which it must not start climbing.
      const double to_target_m = surface_.Distance(uv_S_, goal_uv_S_);
      // Under the sweep the exclusion radius (1.5 m) reaches a close neighbour's cue region: a
      // recruit that began its climb there made a niche of two peaks, each member on its own,
      // that never confirmed either. It begins within kRejoinDistanceM of the target instead.
      const double cue_radius_m = sweeper_ ? kRejoinDistanceM : params_.exclusion_radius_m;
      if ((CueDetected(amplitude) && to_target_m <= cue_radius_m) ||
          to_target_m <= params_.niche.approach_arrival_radius_m) {
        EnterPso(BestReading{uv_S_, amplitude}, /*initiator=*/false, out);
      } else if (goal_steps_left_ <= 0) {
        LeaveNiche(out);
        EnterRandomWalk();
      }
      break;
    }
    case ControlState::kPso: {
      TrackBest(pbest_, uv_S_, amplitude);
      if (initiator_) AddNicheReading(BestReading{uv_S_, amplitude});
      ++pso_steps_;
      if (NearDeclaredSource(pbest_.uv_S, pbest_.amplitude_mps2) ||
          (initiator_ && NearAbandonedPeak(pbest_.uv_S))) {
        // Climbing a peak that is already declared, or one whose niche it abandoned (from a start
        // beyond its radius): re-initialise as after a declaration.
        LeaveNiche(out);
        EnterDirectedWalk(replica);
        break;
      }
      if (pso_steps_ > params_.niche.max_pso_steps || (initiator_ && YieldsToOtherNiche())) {
        if (sweeper_ && pso_steps_ > params_.niche.max_pso_steps) {
          abandoned_S_.push_back(pbest_.uv_S);
        }
        LeaveNiche(out);
        EnterRandomWalk();
        break;
      }
      if (ConfirmationHolds()) {
        Declare(replica, out);
        break;
      }
      if (sweeper_ && !initiator_ && partner_best_ && pso_steps_ >= kRejoinSteps &&
          partner_best_->amplitude_mps2 > pbest_.amplitude_mps2 &&
          surface_.Distance(uv_S_, partner_best_->uv_S) > kRejoinDistanceM) {
        // A minute into its climb the recruit is still far from the niche's best: PSO's pull and
        // an obstacle's repulsion balance (a recruit stood 1.3 m from the initiator's peak behind
        // a box for 900 s, and the source was never confirmed). It walks there by the planner.
        EnterNicheApproach(partner_best_->uv_S);
        break;
      }
      if (initiator_ && !partner_) {
        ++recruit_wait_steps_;
        if (recruit_wait_steps_ >= params_.niche.recruit_retry_steps) {
          pending_recruit_.reset();
          Recruit(out);
        }
      }
      break;
    }
    default:
      break;
  }
}

Uv Controller::ModeVelocity(bool ca_active) {
  const double step_m = params_.motion.max_step_m;
  switch (mode_) {
    case ControlState::kRandomWalk: {
      // A new walk when the current one is used up, after a CA episode (the old heading led
      // into the wall, obstacle or robot), and when CA has cancelled the walk's last step (the
      // heading points into a corner or wall whose repulsion balances it: without a new
      // heading the robot stood still until the walk's budget ran out, up to 80 steps).
      const bool cancelled = last_ca_ && ca_active && last_uv_S_ &&
                             surface_.Distance(*last_uv_S_, uv_S_) < 0.1 * step_m;
      if (walk_steps_left_ <= 0 || (last_ca_ && !ca_active) || cancelled) StartWalkSegment();
      --walk_steps_left_;
      return step_m * HeadingVector(walk_heading_rad_);
    }
    case ControlState::kDirectedWalk:
    case ControlState::kNicheApproach: {
      if (mode_ == ControlState::kDirectedWalk && sweeping_ && sweep_aim_S_) {
        return LimitLength(surface_.Displacement(uv_S_, *sweep_aim_S_), step_m);
      }
      --goal_steps_left_;
      const Uv aim_S = planner_.NextWaypoint(uv_S_).value_or(goal_uv_S_);
      return LimitLength(surface_.Displacement(uv_S_, aim_S), step_m);
    }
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
        // Exploration step in a uniformly random direction (the body turns towards it by at most
        // max_turn_rad per step): keeping the current heading would explore only along one line.
        if (sweeper_) {
          // The sweep's PSO explores within the steering limit, so that every exploration step
          // moves the robot (a direction behind it costs up to four steps of turning in place).
          std::uniform_real_distribution<double> turn(-params_.motion.max_turn_rad,
                                                      params_.motion.max_turn_rad);
          velocity_S = params_.pso.min_step_m * HeadingVector(heading_rad_ + turn(rng_));
        } else {
          std::uniform_real_distribution<double> direction(-std::numbers::pi, std::numbers::pi);
          velocity_S = params_.pso.min_step_m * HeadingVector(direction(rng_));
        }
      }
      return velocity_S;
    }
    default:
      return Uv::Zero();
  }
}

void Controller::StartWalkSegment() {
  std::uniform_real_distribution<double> heading(0.0, 2.0 * std::numbers::pi);
  walk_heading_rad_ = heading(rng_);
  const double length_m = SampleLevyLength(params_.levy, rng_);
  const double turn_rad = std::abs(WrapAngle(walk_heading_rad_ - heading_rad_));
  walk_steps_left_ = StepsFor(length_m, params_.motion.max_step_m) +
                     StepsFor(turn_rad, params_.motion.max_turn_rad);
}

bool Controller::EnterSweep() {
  if (!sweeper_ || sweeper_->exhausted()) return false;
  mode_ = ControlState::kDirectedWalk;
  sweeping_ = true;
  sweep_aim_S_.reset();
  cue_track_.reset();  // a cue followed before a niche or PSO is stale
  cue_track_steps_ = 0;
  return true;
}

std::vector<NearbyRobot> Controller::NearbyForRightOfWay() const {
  const auto localising = [](ControlState state, bool in_niche) {
    return in_niche || state == ControlState::kPso || state == ControlState::kNicheApproach;
  };
  const bool own = localising(mode_, partner_.has_value());
  std::vector<NearbyRobot> robots;
  for (const auto& [peer_id, peer] : peers_) {
    if (surface_.Distance(uv_S_, peer.uv_S) >= params_.sweep.right_of_way.distance_m) continue;
    const bool theirs = localising(peer.control_state, peer.niche_partner.has_value());
    robots.push_back(NearbyRobot{peer.uv_S, (theirs && !own) || (theirs == own && peer_id < id_)});
  }
  return robots;
}

void Controller::EnterRandomWalk() {
  revisiting_ = false;
  if (EnterSweep()) return;
  sweeping_ = false;
  mode_ = ControlState::kRandomWalk;
  walk_steps_left_ = 0;
}

void Controller::EnterDirectedWalk(const CoverageMap& replica) {
  revisiting_ = false;
  if (EnterSweep()) return;
  sweeping_ = false;
  const std::optional<Uv> goal_S = ChooseDirectedWalkGoal(replica, params_.directed_walk, rng_);
  if (!goal_S) {
    EnterRandomWalk();
    return;
  }
  WalkTo(*goal_S);
}

bool Controller::StartRevisit() {
  if (!params_.sweep.revisit || revisited_S_.size() >= static_cast<std::size_t>(params_.sweep.max_revisits)) {
    return false;
  }
  const auto revisited = [&](const Uv& uv_S) {
    return std::any_of(revisited_S_.begin(), revisited_S_.end(), [&](const Uv& before_S) {
      return surface_.Distance(uv_S, before_S) <= params_.sweep.revisit_radius_m;
    });
  };
  std::optional<Uv> nearest_S;
  double nearest_m = std::numeric_limits<double>::infinity();
  for (const auto& [uv_S, unexplained_mps2] : policy_->UnexplainedCues(params_.cue.threshold_mps2())) {
    if (NearDeclaredSource(uv_S, unexplained_mps2) || NearActiveNiche(uv_S) || NearAbandonedPeak(uv_S) ||
        revisited(uv_S)) {
      continue;
    }
    const double distance_m = surface_.Distance(uv_S_, uv_S);
    if (distance_m < nearest_m) {
      nearest_m = distance_m;
      nearest_S = uv_S;
    }
  }
  if (!nearest_S) return false;
  revisited_S_.push_back(*nearest_S);
  sweeping_ = false;
  WalkTo(*nearest_S);
  revisiting_ = true;
  return true;
}

void Controller::WalkTo(const Uv& goal_uv_S) {
  mode_ = ControlState::kDirectedWalk;
  goal_uv_S_ = goal_uv_S;
  planner_.SetGoal(goal_uv_S_);
  const double length_m = planner_.PathLength(uv_S_).value_or(surface_.Distance(uv_S_, goal_uv_S_));
  goal_steps_left_ = static_cast<int>(std::ceil(params_.directed_walk.timeout_factor *
                                                StepsFor(length_m, params_.motion.max_step_m))) +
                     10;
}

void Controller::EnterNicheApproach(const Uv& target_uv_S) {
  revisiting_ = false;
  mode_ = ControlState::kNicheApproach;
  goal_uv_S_ = target_uv_S;
  goal_steps_left_ = params_.niche.approach_timeout_steps;
  planner_.SetGoal(goal_uv_S_);
}

void Controller::EnterPso(const BestReading& start, bool initiator, ControllerOutput& out) {
  if (initiator) revisit_niche_ = revisiting_;
  revisiting_ = false;
  mode_ = ControlState::kPso;
  sweeping_ = false;
  cue_track_.reset();
  cue_track_steps_ = 0;
  pbest_ = start;
  pso_steps_ = 0;
  if (!initiator) return;  // a recruit keeps its niche
  initiator_ = true;
  niche_bracket_.Reset();
  policy_->BeginNiche();
  niche_readings_.clear();
  AddNicheReading(start);
  niche_id_ = (static_cast<std::uint64_t>(id_.value()) << 32) | ++niche_counter_;
  partner_.reset();
  partner_best_.reset();
  partner_arrived_ = false;
  declined_.clear();
  pending_recruit_.reset();
  if (sweeper_ && params_.sweep.recruit_delay_steps > 0) {
    // Recruit once the climb has gone on for a while (the PSO step's counter reaches the retry
    // count after the delay): a start on a declared source's flank is abandoned before anyone
    // leaves its lane for it.
    recruit_wait_steps_ = params_.niche.recruit_retry_steps - params_.sweep.recruit_delay_steps;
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
  const Uv proposed_S = sweeper_ ? PeakCentroid() : *niche_bracket_.best_uv_S();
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
      niche_bracket_.best_mps2() - params_.sweep.peak_band_sigmas * params_.cue.noise_sigma_mps2;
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
