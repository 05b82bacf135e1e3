#include "services/controller/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "services/common/error.hpp"

namespace swarmtwin {
namespace {

constexpr double kQuiet = 2e-5;  // background: no cue
constexpr double kCue = 3e-4;    // well above background + 20 σ = 1.2e-4

PeerState Peer(std::uint32_t id, const Uv& uv, ControlState state,
               std::optional<RobotId> partner = std::nullopt, std::uint64_t seq = 0) {
  PeerState peer;
  peer.robot_id = RobotId(id);
  peer.seq = seq;
  peer.uv_S = uv;
  peer.control_state = state;
  peer.niche_partner = partner;
  return peer;
}

RobotObservation At(double time_s, const Uv& uv, double amplitude) {
  return RobotObservation{time_s, uv, 0.0, amplitude};
}

std::vector<NicheMessage> Requests(const ControllerOutput& out) {
  std::vector<NicheMessage> result;
  for (const NicheMessage& m : out.outbox.niche_messages) {
    if (m.kind == NicheMessageKind::kRequest) result.push_back(m);
  }
  return result;
}

class ControllerTest : public ::testing::Test {
 protected:
  PlaneSurface surface_{4.0, 4.0};
  CoverageMap replica_{surface_, CoverageMapParams{}};
};

TEST_F(ControllerTest, StartsInRandomWalkAndPublishesStateAndSample) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  const ControllerOutput out = controller.Step(At(0.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kRandomWalk);
  ASSERT_TRUE(out.outbox.state.has_value());
  EXPECT_EQ(out.outbox.state->robot_id, RobotId(1));
  EXPECT_EQ(out.outbox.state->control_state, ControlState::kRandomWalk);
  ASSERT_EQ(out.outbox.samples.size(), 1u);
  EXPECT_EQ(out.outbox.samples[0].amplitude_mps2, kQuiet);
  EXPECT_EQ(out.outbox.samples[0].uv_S, Uv(2.0, 2.0));
}

TEST_F(ControllerTest, SequenceNumbersIncreasePerRobot) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  for (int i = 0; i < 3; ++i) {
    const ControllerOutput out = controller.Step(At(3.0 * i, Uv(2.0, 2.0), kQuiet), {}, replica_);
    EXPECT_EQ(out.outbox.samples.at(0).seq, static_cast<std::uint64_t>(i));
    EXPECT_EQ(out.outbox.state->seq, static_cast<std::uint64_t>(i));
  }
}

TEST_F(ControllerTest, CueRecruitsTheNearestFreeNeighbour) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  SwarmInbox inbox;
  inbox.states = {Peer(2, Uv(2.5, 2.0), ControlState::kRandomWalk),
                  Peer(3, Uv(2.2, 2.0), ControlState::kCollisionAvoidance),
                  Peer(4, Uv(2.3, 2.0), ControlState::kDone),
                  Peer(5, Uv(2.6, 2.0), ControlState::kDirectedWalk),
                  Peer(6, Uv(2.0, 2.4), ControlState::kPaused)};
  controller.Step(At(0.0, Uv(2.0, 2.0), kQuiet), inbox, replica_);
  const ControllerOutput out = controller.Step(At(3.0, Uv(2.0, 2.0), kCue), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPso);
  const std::vector<NicheMessage> requests = Requests(out);
  ASSERT_EQ(requests.size(), 1u);
  EXPECT_EQ(requests[0].to, RobotId(2));  // 3 (CA), 4 (done), 6 (paused) are nearer but busy
  EXPECT_EQ(requests[0].from, RobotId(1));
  EXPECT_EQ(requests[0].target_uv_S, Uv(2.0, 2.0));
}

TEST_F(ControllerTest, DeclineMakesItAskTheNextNearest) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  SwarmInbox inbox;
  inbox.states = {Peer(2, Uv(2.5, 2.0), ControlState::kRandomWalk),
                  Peer(5, Uv(2.8, 2.0), ControlState::kRandomWalk)};
  controller.Step(At(0.0, Uv(2.0, 2.0), kQuiet), inbox, replica_);
  const ControllerOutput first = controller.Step(At(3.0, Uv(2.0, 2.0), kCue), {}, replica_);
  const NicheMessage request = Requests(first).at(0);
  SwarmInbox reply;
  reply.niche_messages = {NicheMessage{NicheMessageKind::kDecline, RobotId(2), RobotId(1),
                                       request.niche_id, 0, Uv(2.5, 2.0), 3.0}};
  const ControllerOutput second = controller.Step(At(6.0, Uv(2.0, 2.0), kCue), reply, replica_);
  ASSERT_EQ(Requests(second).size(), 1u);
  EXPECT_EQ(Requests(second)[0].to, RobotId(5));
}

TEST_F(ControllerTest, AcceptFormsTheNiche) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  SwarmInbox inbox;
  inbox.states = {Peer(2, Uv(2.5, 2.0), ControlState::kRandomWalk)};
  controller.Step(At(0.0, Uv(2.0, 2.0), kQuiet), inbox, replica_);
  const NicheMessage request =
      Requests(controller.Step(At(3.0, Uv(2.0, 2.0), kCue), {}, replica_)).at(0);
  SwarmInbox reply;
  reply.niche_messages = {NicheMessage{NicheMessageKind::kAccept, RobotId(2), RobotId(1),
                                       request.niche_id, 0, Uv(2.0, 2.0), 3.0}};
  const ControllerOutput out = controller.Step(At(6.0, Uv(2.0, 2.0), kCue), reply, replica_);
  EXPECT_EQ(controller.niche_partner(), RobotId(2));
  EXPECT_TRUE(controller.is_niche_initiator());
  EXPECT_EQ(out.outbox.state->niche_partner, RobotId(2));
}

TEST_F(ControllerTest, FreeRobotAcceptsTheNearestRequesterAndDeclinesTheOthers) {
  Controller controller(RobotId(7), surface_, ControllerParams{}, 1);
  SwarmInbox inbox;
  inbox.states = {Peer(1, Uv(3.5, 3.5), ControlState::kPso),
                  Peer(2, Uv(1.0, 1.0), ControlState::kPso)};
  controller.Step(At(0.0, Uv(0.8, 0.8), kQuiet), inbox, replica_);
  SwarmInbox requests;
  requests.niche_messages = {
      NicheMessage{NicheMessageKind::kRequest, RobotId(1), RobotId(7), 11, 0, Uv(3.5, 3.5), 0.0},
      NicheMessage{NicheMessageKind::kRequest, RobotId(2), RobotId(7), 22, 0, Uv(1.0, 1.0), 0.0}};
  const ControllerOutput out = controller.Step(At(3.0, Uv(0.8, 0.8), kQuiet), requests, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kNicheApproach);
  EXPECT_EQ(controller.niche_partner(), RobotId(2));
  int accepts = 0, declines = 0;
  for (const NicheMessage& m : out.outbox.niche_messages) {
    if (m.kind == NicheMessageKind::kAccept) {
      ++accepts;
      EXPECT_EQ(m.to, RobotId(2));
    }
    if (m.kind == NicheMessageKind::kDecline) {
      ++declines;
      EXPECT_EQ(m.to, RobotId(1));
    }
  }
  EXPECT_EQ(accepts, 1);
  EXPECT_EQ(declines, 1);
}

TEST_F(ControllerTest, CueNearADeclaredSourceIsIgnored) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  SwarmInbox inbox;
  inbox.declarations = {
      SourceDeclaration{RobotId(5), 0, 0.0, Uv(2.0, 2.0), 5e-4, {RobotId(5), RobotId(6)}}};
  controller.Step(At(0.0, Uv(2.5, 2.0), kCue), inbox, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kRandomWalk);
  ASSERT_EQ(controller.known_sources().size(), 1u);
  // Beyond the exclusion radius (1 m) the same reading is a new cue.
  controller.Step(At(3.0, Uv(3.3, 2.0), kCue), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPso);
}

TEST_F(ControllerTest, CueClearlyAboveADeclaredPeakIsFollowedDespiteTheExclusionRadius) {
  // A declared weaker peak (a shell's side lobe, 1.2e-4 m/s^2) must not hide a stronger one
  // 0.5 m away: more than 3 noise sigmas (3 x 5e-6) above the declared peak is a new cue.
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  SwarmInbox inbox;
  inbox.declarations = {
      SourceDeclaration{RobotId(5), 0, 0.0, Uv(2.0, 2.0), 1.3e-4, {RobotId(5), RobotId(6)}}};
  controller.Step(At(0.0, Uv(2.5, 2.0), 1.4e-4), inbox, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kRandomWalk) << "within 3 sigmas of the peak";
  controller.Step(At(3.0, Uv(2.5, 2.0), kCue), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPso);
}

TEST_F(ControllerTest, ClimbingPastAWeakerDeclarationKeepsThePso) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  controller.Step(At(0.0, Uv(2.0, 2.0), kCue), {}, replica_);
  ASSERT_EQ(controller.mode(), ControlState::kPso);
  SwarmInbox inbox;
  inbox.declarations = {
      SourceDeclaration{RobotId(5), 0, 0.0, Uv(2.4, 2.0), 1.3e-4, {RobotId(5), RobotId(6)}}};
  controller.Step(At(3.0, Uv(2.0, 2.0), kCue), inbox, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPso);
}

TEST_F(ControllerTest, CueNearAnActiveNicheIsIgnored) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  SwarmInbox inbox;
  inbox.states = {Peer(3, Uv(2.4, 2.0), ControlState::kPso, RobotId(4))};
  controller.Step(At(0.0, Uv(2.0, 2.0), kCue), inbox, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kRandomWalk);
}

TEST_F(ControllerTest, DeclarationOfTheClimbedPeakEndsThePsoWithADirectedWalk) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  controller.Step(At(0.0, Uv(2.0, 2.0), kCue), {}, replica_);
  ASSERT_EQ(controller.mode(), ControlState::kPso);
  SwarmInbox inbox;
  inbox.declarations = {
      SourceDeclaration{RobotId(5), 0, 0.0, Uv(2.2, 2.1), 5e-4, {RobotId(5), RobotId(6)}}};
  controller.Step(At(3.0, Uv(2.0, 2.0), kCue), inbox, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kDirectedWalk);
}

TEST_F(ControllerTest, PsoStepsRespectTheGaitLimits) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 4);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> amplitude(2e-4, 5e-4);
  double heading = 0.0;
  Uv uv(2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const ControllerOutput out =
        controller.Step(RobotObservation{3.0 * i, uv, heading, amplitude(rng)}, {}, replica_);
    EXPECT_LE(std::abs(out.command.turn_rad), 0.8 + 1e-12);
    EXPECT_GE(out.command.step_m, 0.0);
    EXPECT_LE(out.command.step_m, 0.05 + 1e-12);
    heading += out.command.turn_rad;
    uv += out.command.step_m * HeadingVector(heading);
    uv = uv.cwiseMax(Uv(0.5, 0.5)).cwiseMin(Uv(3.5, 3.5));
  }
  EXPECT_EQ(controller.mode(), ControlState::kPso);
}

TEST_F(ControllerTest, CollisionAvoidanceOverridesNearAWall) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  const ControllerOutput out = controller.Step(At(0.0, Uv(2.0, 0.04), kQuiet), {}, replica_);
  EXPECT_EQ(out.outbox.state->control_state, ControlState::kCollisionAvoidance);
  EXPECT_EQ(controller.mode(), ControlState::kRandomWalk);
  EXPECT_EQ(controller.state(), ControlState::kCollisionAvoidance);
}

TEST_F(ControllerTest, PauseResumeAndAbort) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  controller.Step(At(0.0, Uv(2.0, 2.0), kCue), {}, replica_);
  ASSERT_EQ(controller.mode(), ControlState::kPso);
  SwarmInbox pause;
  pause.commands = {MissionCommand{MissionCommandKind::kPause, 1, 3.0}};
  const ControllerOutput paused = controller.Step(At(3.0, Uv(2.0, 2.0), kCue), pause, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPaused);
  EXPECT_EQ(paused.command.step_m, 0.0);
  EXPECT_TRUE(paused.outbox.samples.empty());
  EXPECT_EQ(paused.outbox.state->control_state, ControlState::kPaused);
  SwarmInbox resume;
  resume.commands = {MissionCommand{MissionCommandKind::kResume, 2, 6.0}};
  controller.Step(At(6.0, Uv(2.0, 2.0), kCue), resume, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPso);
  SwarmInbox abort;
  abort.commands = {MissionCommand{MissionCommandKind::kAbort, 3, 9.0}};
  const ControllerOutput done = controller.Step(At(9.0, Uv(2.0, 2.0), kCue), abort, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kDone);
  EXPECT_EQ(done.command.step_m, 0.0);
}

TEST_F(ControllerTest, WaitsForStartWhenConfigured) {
  ControllerParams params;
  params.wait_for_start = true;
  Controller controller(RobotId(1), surface_, params, 1);
  controller.Step(At(0.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPaused);
  SwarmInbox resume;
  resume.commands = {MissionCommand{MissionCommandKind::kResume, 1, 3.0}};
  controller.Step(At(3.0, Uv(2.0, 2.0), kQuiet), resume, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kPaused);  // resume does not start
  SwarmInbox start;
  start.commands = {MissionCommand{MissionCommandKind::kStart, 2, 6.0}};
  controller.Step(At(6.0, Uv(2.0, 2.0), kQuiet), start, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kRandomWalk);
}

TEST_F(ControllerTest, StopsAtTheCoverageThreshold) {
  ControllerParams params;
  params.coverage_threshold = 0.01;
  Controller controller(RobotId(1), surface_, params, 1);
  controller.Step(At(0.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kRandomWalk);
  for (double u = 0.5; u < 2.5; u += 0.05) replica_.Observe(Uv(u, 1.0));
  ASSERT_GE(replica_.covered_fraction(), 0.01);
  const ControllerOutput out = controller.Step(At(3.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kDone);
  EXPECT_EQ(out.command.step_m, 0.0);
}

TEST_F(ControllerTest, CountsSecondsPerState) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  controller.Step(At(0.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  controller.Step(At(3.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  SwarmInbox pause;
  pause.commands = {MissionCommand{MissionCommandKind::kPause, 1, 6.0}};
  controller.Step(At(6.0, Uv(2.0, 2.0), kQuiet), pause, replica_);
  const ControllerOutput out = controller.Step(At(12.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  const auto index = [](ControlState s) { return static_cast<std::size_t>(s); };
  EXPECT_DOUBLE_EQ(controller.seconds_in_state()[index(ControlState::kRandomWalk)], 6.0);
  EXPECT_DOUBLE_EQ(controller.seconds_in_state()[index(ControlState::kPaused)], 6.0);
  EXPECT_EQ(out.outbox.state->seconds_in_state, controller.seconds_in_state());
}

TEST_F(ControllerTest, RejectsNonFiniteObservationAndDecreasingTime) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  try {
    controller.Step(At(0.0, Uv(std::nan(""), 2.0), kQuiet), {}, replica_);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
  }
  controller.Step(At(6.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
  try {
    controller.Step(At(3.0, Uv(2.0, 2.0), kQuiet), {}, replica_);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("time must not decrease"), std::string::npos) << e.what();
  }
}

TEST_F(ControllerTest, ParamsValidateNamesTheField) {
  ControllerParams params;
  params.coverage_threshold = 1.5;
  try {
    Controller controller(RobotId(1), surface_, params, 1);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("coverage_threshold"), std::string::npos) << e.what();
  }
}

ControllerParams SweepParamsForTest() {
  ControllerParams params;
  params.strategy = Strategy::kSweep;
  return params;
}

TEST_F(ControllerTest, SweepStartsSweepingItsShareReportedAsDirectedWalk) {
  Controller controller(RobotId(1), surface_, SweepParamsForTest(), 1);
  EXPECT_EQ(controller.mode(), ControlState::kDirectedWalk);
  const ControllerOutput out = controller.Step(At(0.0, Uv(0.2, 0.3), kQuiet), {}, replica_);
  EXPECT_EQ(out.outbox.state->control_state, ControlState::kDirectedWalk);
  EXPECT_GT(out.command.step_m + std::abs(out.command.turn_rad), 0.0);
}

TEST_F(ControllerTest, SweepYieldsToALowerIdAheadInsteadOfBeingRepelled) {
  Controller controller(RobotId(2), surface_, SweepParamsForTest(), 1);
  // Robot 1 is first seen far away: robot 2 gets the first half of the snake and heads down the
  // first lane towards its start (0.12, 0.15).
  SwarmInbox inbox;
  inbox.states = {Peer(1, Uv(3.8, 3.8), ControlState::kDirectedWalk, std::nullopt, 0)};
  controller.Step(RobotObservation{0.0, Uv(0.12, 1.0), -1.5707963267948966, kQuiet}, inbox, replica_);
  // Then robot 1 stands 5 cm ahead on that lane.
  inbox.states = {Peer(1, Uv(0.12, 0.92), ControlState::kDirectedWalk, std::nullopt, 1)};
  const ControllerOutput out = controller.Step(
      RobotObservation{3.0, Uv(0.12, 0.97), -1.5707963267948966, kQuiet}, inbox, replica_);
  EXPECT_EQ(out.outbox.state->control_state, ControlState::kCollisionAvoidance);
  EXPECT_EQ(out.command.step_m, 0.0);  // waits: no repulsion pushes it backwards or sideways
}

TEST_F(ControllerTest, SweepFollowsTheCueAlongItsLaneBeforePso) {
  Controller controller(RobotId(1), surface_, SweepParamsForTest(), 1);
  controller.Step(At(0.0, Uv(0.12, 0.5), kQuiet), {}, replica_);
  controller.Step(At(3.0, Uv(0.12, 0.55), kCue), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kDirectedWalk);  // rising: keep to the lane
  controller.Step(At(6.0, Uv(0.12, 0.6), 2.0 * kCue), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kDirectedWalk);
  controller.Step(At(9.0, Uv(0.12, 0.65), kCue), {}, replica_);  // clearly below the lane's best
  EXPECT_EQ(controller.mode(), ControlState::kPso);
  EXPECT_EQ(controller.pbest().uv_S, Uv(0.12, 0.6));  // PSO starts from the lane's best reading
}

// A niche of robot 1 (initiator, climbing from pbest_uv) and robot 2 (accepted), formed by
// `steps` at times 0, 3, 6, ... and then one step with the given samples of robot 2.
double NicheBestAfterPartnerSamples(Controller& controller, CoverageMap& replica,
                                    const std::vector<RobotObservation>& steps, const std::vector<Sample>& samples) {
  SwarmInbox inbox;
  inbox.states = {Peer(2, steps.front().uv_S + Uv(0.4, 0.0), ControlState::kDirectedWalk)};
  std::optional<NicheMessage> request;
  for (const RobotObservation& step : steps) {
    const ControllerOutput out = controller.Step(step, inbox, replica);
    inbox = {};
    if (!Requests(out).empty()) request = Requests(out).front();
  }
  EXPECT_EQ(controller.mode(), ControlState::kPso);
  if (!request) {
    ADD_FAILURE() << "no niche request";
    return 0.0;
  }
  const double t = steps.back().time_s;
  inbox.niche_messages = {NicheMessage{NicheMessageKind::kAccept, RobotId(2), RobotId(1), request->niche_id, 0,
                                       request->target_uv_S, t}};
  controller.Step(At(t + 3.0, controller.pbest().uv_S, kCue), inbox, replica);
  EXPECT_EQ(controller.niche_partner(), RobotId(2));
  SwarmInbox with_samples;
  with_samples.samples = samples;
  controller.Step(At(t + 6.0, controller.pbest().uv_S, kCue), with_samples, replica);
  return controller.niche_bracket().best_mps2();
}

TEST_F(ControllerTest, PaperInitiatorTakesItsRecruitsReadingsWithinTheNicheRadius) {
  Controller controller(RobotId(1), surface_, ControllerParams{}, 1);
  // 0.8 m from the niche's best, within the paper's 1 m niche radius.
  const double best = NicheBestAfterPartnerSamples(controller, replica_, {At(0.0, Uv(2.0, 2.0), kQuiet), At(3.0, Uv(2.0, 2.0), kCue)},
                                                   {Sample{RobotId(2), 0, 6.0, Uv(2.0, 2.8), 5.0 * kCue}});
  EXPECT_EQ(best, 5.0 * kCue);
}

TEST_F(ControllerTest, SweepInitiatorTakesItsRecruitsReadingsOnlyOnceItRejoinsTheNiche) {
  const std::vector<RobotObservation> lane{At(0.0, Uv(0.12, 0.5), kQuiet), At(3.0, Uv(0.12, 0.55), kCue),
                                           At(6.0, Uv(0.12, 0.6), 2.0 * kCue), At(9.0, Uv(0.12, 0.65), kCue)};
  {
    Controller controller(RobotId(1), surface_, SweepParamsForTest(), 1);
    // 0.8 m from the niche's best: within the sweep's niche radius (1.5 m), beyond its rejoin
    // distance (0.5 m): a reading of the recruit's walk here, perhaps on a neighbour's flank.
    const double best = NicheBestAfterPartnerSamples(controller, replica_, lane,
                                                     {Sample{RobotId(2), 0, 12.0, Uv(0.12, 1.4), 5.0 * kCue}});
    EXPECT_EQ(best, 2.0 * kCue);
  }
  {
    Controller controller(RobotId(1), surface_, SweepParamsForTest(), 1);
    // Within 0.5 m: the recruit has rejoined, and its readings are the niche's from now on.
    const double best = NicheBestAfterPartnerSamples(controller, replica_, lane,
                                                     {Sample{RobotId(2), 0, 12.0, Uv(0.12, 0.9), 3.0 * kCue},
                                                      Sample{RobotId(2), 1, 12.0, Uv(0.12, 1.4), 5.0 * kCue}});
    EXPECT_EQ(best, 5.0 * kCue);
  }
}

TEST_F(ControllerTest, SweepClimbsNoPeakAgainWhoseNicheItAbandoned) {
  ControllerParams params = SweepParamsForTest();
  params.niche.max_pso_steps = 5;
  Controller controller(RobotId(1), surface_, params, 1);
  double time_s = 0.0;
  // A cue that rises along the lane and falls again: PSO starts from the lane's best (u, v).
  const auto cross_cue = [&](double u, double v) {
    controller.Step(At(time_s += 3.0, Uv(u, v - 0.05), kCue), {}, replica_);
    controller.Step(At(time_s += 3.0, Uv(u, v), 2.0 * kCue), {}, replica_);
    controller.Step(At(time_s += 3.0, Uv(u, v + 0.05), kCue), {}, replica_);
  };
  controller.Step(At(time_s, Uv(0.12, 0.5), kQuiet), {}, replica_);
  cross_cue(0.12, 0.6);
  ASSERT_EQ(controller.mode(), ControlState::kPso);
  for (int step = 0; step <= params.niche.max_pso_steps; ++step) {
    controller.Step(At(time_s += 3.0, Uv(0.12, 0.62), kCue), {}, replica_);
  }
  ASSERT_EQ(controller.mode(), ControlState::kDirectedWalk) << "the niche is abandoned";
  cross_cue(0.3, 0.7);  // within declared_exclusion_m (0.5 m) of the abandoned niche's best
  EXPECT_EQ(controller.mode(), ControlState::kDirectedWalk);
  cross_cue(1.2, 0.6);  // 1.08 m from it: a new peak
  ASSERT_EQ(controller.mode(), ControlState::kPso);
  // The climb leads back to the abandoned peak: it ends there.
  controller.Step(At(time_s += 3.0, Uv(0.5, 0.6), 3.0 * kCue), {}, replica_);
  EXPECT_EQ(controller.mode(), ControlState::kDirectedWalk);
}

}  // namespace
}  // namespace swarmtwin
