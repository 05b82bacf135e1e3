#include "twin/model/ingest.hpp"

#include "services/common/error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace swarmtwin {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const MissionId kMission{7};

class IngestTest : public ::testing::Test {
 protected:
  IngestTest() : surface_(4.0, 4.0, 4.0), gate_(MakeGate()) {}

  IngestGate MakeGate(IngestParams params = {}) {
    return IngestGate(surface_, kMission, params);
  }

  SampleRecord Sample(std::uint64_t seq, Uv uv_S = Uv(1.0, 1.0), std::uint32_t robot = 1) const {
    SampleRecord s;
    s.robot_id = RobotId(robot);
    s.mission_id = kMission;
    s.seq = seq;
    s.mission_time_s = 10.0 + static_cast<double>(seq);
    s.uv_S = uv_S;
    s.p_W = surface_.PointAt(uv_S);
    s.amplitude_mps2 = 5e-4;
    return s;
  }

  RobotStateRecord State(std::uint64_t seq, double time_s) const {
    RobotStateRecord s;
    s.robot_id = RobotId(1);
    s.mission_id = kMission;
    s.seq = seq;
    s.mission_time_s = time_s;
    s.uv_S = Uv(2.5, 1.0);
    s.p_W = surface_.PointAt(s.uv_S);
    return s;
  }

  SourceReportRecord Report(std::uint64_t seq) const {
    SourceReportRecord r;
    r.robot_id = RobotId(1);
    r.mission_id = kMission;
    r.seq = seq;
    r.mission_time_s = 20.0;
    r.uv_S = Uv(3.0, 3.0);
    r.p_W = surface_.PointAt(r.uv_S);
    r.peak_mps2 = 6e-4;
    return r;
  }

  // Expects `sample` to be rejected for `reason` with a message containing `text`.
  void ExpectRejected(const SampleRecord& sample, RejectReason reason, const std::string& text) {
    const IngestResult result = gate_.AdmitSample(sample);
    ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
    ASSERT_TRUE(result.rejection.has_value());
    EXPECT_EQ(result.rejection->reason, reason) << result.rejection->message;
    EXPECT_THAT(result.rejection->message, HasSubstr(text));
    EXPECT_THAT(result.rejection->message, HasSubstr("sample robot 1 seq"));
    EXPECT_EQ(gate_.counters().rejected(reason), 1U);
    EXPECT_EQ(gate_.counters().samples_rejected, 1U);
    EXPECT_EQ(gate_.counters().samples_accepted, 0U);
  }

  CylinderSurface surface_;
  IngestGate gate_;
};

TEST_F(IngestTest, AcceptsAValidSample) {
  const IngestResult result = gate_.AdmitSample(Sample(0));
  EXPECT_EQ(result.outcome, IngestOutcome::kAccepted);
  EXPECT_FALSE(result.rejection.has_value());
  EXPECT_EQ(gate_.counters().samples_accepted, 1U);
  EXPECT_EQ(gate_.counters().rejected_total(), 0U);
}

TEST_F(IngestTest, RejectsUnknownMission) {
  SampleRecord s = Sample(0);
  s.mission_id = MissionId(8);
  ExpectRejected(s, RejectReason::kUnknownMission, "mission_id = 8 is not this twin's mission; expected 7");
}

TEST_F(IngestTest, RejectsNaNAmplitude) {
  SampleRecord s = Sample(0);
  s.amplitude_mps2 = kNaN;
  ExpectRejected(s, RejectReason::kNotFinite, "amplitude_mps2 = nan is not finite");
}

TEST_F(IngestTest, RejectsInfinitePosition) {
  SampleRecord s = Sample(0);
  s.p_W.y() = kInf;
  ExpectRejected(s, RejectReason::kNotFinite, "p_W = (");
}

TEST_F(IngestTest, RejectsNaNSurfaceCoordinates) {
  SampleRecord s = Sample(0);
  s.uv_S.x() = kNaN;
  ExpectRejected(s, RejectReason::kNotFinite, "uv_S = (nan, 1) is not finite");
}

TEST_F(IngestTest, RejectsNaNMissionTime) {
  SampleRecord s = Sample(0);
  s.mission_time_s = kNaN;
  ExpectRejected(s, RejectReason::kNotFinite, "mission_time_s = nan is not finite");
}

TEST_F(IngestTest, RejectsSurfaceCoordinatesOutsideThePatch) {
  SampleRecord s = Sample(0, Uv(1.0, 1.0));
  s.uv_S = Uv(4.5, 1.0);
  ExpectRejected(s, RejectReason::kOffSurface, "uv_S = (4.5, 1) is outside the patch; expected u in [0, 4]");
}

TEST_F(IngestTest, RejectsPositionOffTheSurface) {
  SampleRecord s = Sample(0);
  s.p_W += 0.1 * surface_.FrameAt(s.uv_S).normal_W;  // 10 cm above the skin
  ExpectRejected(s, RejectReason::kOffSurface, "is not on the surface; expected within 0.02 m");
}

TEST_F(IngestTest, RejectsPositionAndSurfaceCoordinatesThatDisagree) {
  SampleRecord s = Sample(0);
  s.p_W = surface_.PointAt(Uv(1.2, 1.0));
  ExpectRejected(s, RejectReason::kOffSurface, "m from uv_S = (1, 1); expected <= 0.05 m");
}

TEST_F(IngestTest, AcceptsPositionsWithinTheTolerancesNearAndFarFromTheirSurfacePoint) {
  // Exactly on uv's point, 1.8 cm above the skin (within 2 cm), and 4 cm along it (within 5 cm):
  // the last two are beyond the gate's PointAt shortcut and take the full projection.
  SampleRecord on = Sample(0);
  SampleRecord above = Sample(1);
  above.p_W += 0.018 * surface_.FrameAt(above.uv_S).normal_W;
  SampleRecord along = Sample(2);
  along.p_W = surface_.PointAt(Uv(1.04, 1.0));
  for (const SampleRecord& s : {on, above, along}) {
    const IngestResult result = gate_.AdmitSample(s);
    EXPECT_EQ(result.outcome, IngestOutcome::kAccepted)
        << "seq " << s.seq << ": " << (result.rejection ? result.rejection->message : "");
  }
}

TEST_F(IngestTest, RejectsSampleInsideAnObstacle) {
  surface_.AddObstacle(RectUv{1.5, 2.0, 1.5, 2.0});
  ExpectRejected(Sample(0, Uv(1.75, 1.6)), RejectReason::kInsideObstacle,
                 "is inside obstacle [1.5, 2] x [1.5, 2]");
}

TEST_F(IngestTest, RejectsNegativeAmplitude) {
  SampleRecord s = Sample(0);
  s.amplitude_mps2 = -1e-6;
  ExpectRejected(s, RejectReason::kAmplitudeOutOfRange, "amplitude_mps2 = -1e-06 m/s^2 is outside [0, 10]");
}

TEST_F(IngestTest, RejectsAbsurdAmplitude) {
  SampleRecord s = Sample(0);
  s.amplitude_mps2 = 12.5;
  ExpectRejected(s, RejectReason::kAmplitudeOutOfRange, "amplitude_mps2 = 12.5 m/s^2 is outside [0, 10]");
}

TEST_F(IngestTest, RejectsNegativeMissionTime) {
  SampleRecord s = Sample(0);
  s.mission_time_s = -0.5;
  ExpectRejected(s, RejectReason::kNegativeTime, "mission_time_s = -0.5 is before the mission start");
}

TEST_F(IngestTest, RejectsSequenceNumberBelowFirst) {
  gate_ = MakeGate(IngestParams{.first_seq = 1});
  ExpectRejected(Sample(0), RejectReason::kInvalidValue, "seq = 0 is not valid; expected 1 <= seq");
}

TEST_F(IngestTest, RejectedSampleLeavesTheSequenceStateUntouched) {
  SampleRecord bad = Sample(5);
  bad.amplitude_mps2 = kNaN;
  EXPECT_EQ(gate_.AdmitSample(bad).outcome, IngestOutcome::kRejected);
  EXPECT_EQ(gate_.counters().sample_gaps, 0U);
  const IngestResult good = gate_.AdmitSample(Sample(5));
  EXPECT_EQ(good.outcome, IngestOutcome::kAccepted);
  EXPECT_FALSE(good.late);
  EXPECT_EQ(gate_.counters().samples_skipped, 5U);  // 0..4, counted once, by the valid sample
}

TEST_F(IngestTest, DuplicateSampleIsIgnored) {
  EXPECT_EQ(gate_.AdmitSample(Sample(0)).outcome, IngestOutcome::kAccepted);
  EXPECT_EQ(gate_.AdmitSample(Sample(0)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(gate_.counters().samples_accepted, 1U);
  EXPECT_EQ(gate_.counters().samples_duplicate, 1U);
  EXPECT_EQ(gate_.counters().rejected_total(), 0U);
}

TEST_F(IngestTest, GapIsCounted) {
  for (const std::uint64_t seq : {0, 1, 4}) gate_.AdmitSample(Sample(seq));
  EXPECT_EQ(gate_.counters().sample_gaps, 1U);
  EXPECT_EQ(gate_.counters().samples_skipped, 2U);
  EXPECT_EQ(gate_.counters().samples_missing, 2U);
  EXPECT_EQ(gate_.counters().samples_accepted, 3U);
}

TEST_F(IngestTest, OutOfOrderSampleNeverSeenIsAcceptedLate) {
  for (const std::uint64_t seq : {0, 1, 4}) gate_.AdmitSample(Sample(seq));
  const IngestResult late = gate_.AdmitSample(Sample(2));
  EXPECT_EQ(late.outcome, IngestOutcome::kAccepted);
  EXPECT_TRUE(late.late);
  EXPECT_EQ(gate_.counters().samples_late, 1U);
  EXPECT_EQ(gate_.counters().samples_missing, 1U);
  EXPECT_EQ(gate_.AdmitSample(Sample(2)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(gate_.AdmitSample(Sample(3)).outcome, IngestOutcome::kAccepted);
  EXPECT_EQ(gate_.counters().samples_missing, 0U);
  EXPECT_EQ(gate_.counters().sample_gaps, 1U);  // gap events are history, not a gauge
}

TEST_F(IngestTest, SequencesArePerRobot) {
  EXPECT_EQ(gate_.AdmitSample(Sample(0, Uv(1, 1), 1)).outcome, IngestOutcome::kAccepted);
  EXPECT_EQ(gate_.AdmitSample(Sample(0, Uv(1, 1), 2)).outcome, IngestOutcome::kAccepted);
  EXPECT_EQ(gate_.counters().samples_duplicate, 0U);
}

TEST_F(IngestTest, StateGoingBackInTimeIsRejected) {
  EXPECT_EQ(gate_.AdmitState(State(1, 30.0)).outcome, IngestOutcome::kAccepted);
  const IngestResult result = gate_.AdmitState(State(2, 29.0));
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kTimeBackwards);
  EXPECT_THAT(result.rejection->message,
              HasSubstr("state robot 1 seq 2: mission_time_s = 29 is before the last accepted "
                        "state's (seq 1) 30; expected >= 30"));
  EXPECT_EQ(gate_.counters().rejected(RejectReason::kTimeBackwards), 1U);
  EXPECT_EQ(gate_.counters().states_rejected, 1U);
  // The rejected state did not move the robot's clock: a state at 30 s is still fine.
  EXPECT_EQ(gate_.AdmitState(State(3, 30.0)).outcome, IngestOutcome::kAccepted);
}

TEST_F(IngestTest, StaleStateIsIgnored) {
  EXPECT_EQ(gate_.AdmitState(State(5, 30.0)).outcome, IngestOutcome::kAccepted);
  EXPECT_EQ(gate_.AdmitState(State(4, 29.0)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(gate_.AdmitState(State(5, 30.0)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(gate_.counters().states_stale, 2U);
  EXPECT_EQ(gate_.counters().states_accepted, 1U);
}

TEST_F(IngestTest, RejectsStateWithUnknownControlState) {
  RobotStateRecord s = State(1, 1.0);
  s.control_state = static_cast<ControlState>(9);
  const IngestResult result = gate_.AdmitState(s);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kInvalidValue);
  EXPECT_THAT(result.rejection->message, HasSubstr("control_state = 9 is not a control state; expected 0..6"));
}

TEST_F(IngestTest, RejectsStateWithNegativeSecondsInState) {
  RobotStateRecord s = State(1, 1.0);
  s.seconds_in_state[static_cast<std::size_t>(ControlState::kPso)] = -2.0;
  const IngestResult result = gate_.AdmitState(s);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kInvalidValue);
  EXPECT_THAT(result.rejection->message, HasSubstr("seconds_in_state[PSO] = -2 is negative"));
}

TEST_F(IngestTest, RejectsStateWithNaNHeading) {
  RobotStateRecord s = State(1, 1.0);
  s.heading_rad = kNaN;
  const IngestResult result = gate_.AdmitState(s);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kNotFinite);
  EXPECT_THAT(result.rejection->message, HasSubstr("state robot 1 seq 1: heading_rad = nan"));
}

TEST_F(IngestTest, DuplicateReportIsIgnored) {
  EXPECT_EQ(gate_.AdmitReport(Report(0)).outcome, IngestOutcome::kAccepted);
  EXPECT_EQ(gate_.AdmitReport(Report(0)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(gate_.counters().reports_accepted, 1U);
  EXPECT_EQ(gate_.counters().reports_duplicate, 1U);
}

TEST_F(IngestTest, RejectsReportWithAbsurdPeak) {
  SourceReportRecord r = Report(0);
  r.peak_mps2 = 50.0;
  const IngestResult result = gate_.AdmitReport(r);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kAmplitudeOutOfRange);
  EXPECT_THAT(result.rejection->message, HasSubstr("report robot 1 seq 0: peak_mps2 = 50 m/s^2"));
  EXPECT_EQ(gate_.counters().reports_rejected, 1U);
}

TEST_F(IngestTest, RejectsARefinementOfAReportNotEarlierThanItself) {
  SourceReportRecord r = Report(3);
  r.refines_seq = 3;
  const IngestResult result = gate_.AdmitReport(r);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kInvalidValue);
  EXPECT_THAT(result.rejection->message,
              HasSubstr("report robot 1 seq 3: refines_seq = 3 is not valid; a refinement corrects an earlier "
                        "report of its robot, expected 0 <= refines_seq < seq = 3"));
  EXPECT_EQ(gate_.counters().reports_rejected, 1U);
  r.refines_seq = 2;
  EXPECT_EQ(gate_.AdmitReport(r).outcome, IngestOutcome::kAccepted);
}

TEST_F(IngestTest, AcceptsSurfaceCoordinatesAcrossTheSeamOfAClosedCylinder) {
  const CylinderSurface closed(1.0, 2.0 * 3.14159265358979323846, 2.0);
  IngestGate gate(closed, kMission);
  SampleRecord s = Sample(0);
  s.uv_S = Uv(-0.01, 1.0);  // just before the seam: the same point as u = 2π - 0.01
  s.p_W = closed.PointAt(s.uv_S);
  EXPECT_EQ(gate.AdmitSample(s).outcome, IngestOutcome::kAccepted);
}

TEST_F(IngestTest, InvalidParamsThrowNamingTheField) {
  try {
    MakeGate(IngestParams{.surface_tolerance_m = 0.0});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_THAT(e.what(), HasSubstr("IngestParams.surface_tolerance_m = 0 is not valid"));
  }
}

TEST_F(IngestTest, GateStateRoundTripsThroughRestore) {
  for (const std::uint64_t seq : {0, 3, 7}) gate_.AdmitSample(Sample(seq));
  gate_.AdmitState(State(4, 12.0));
  gate_.AdmitReport(Report(2));
  IngestGate restored = MakeGate();
  restored.Restore(gate_.state());
  EXPECT_EQ(restored.counters().samples_accepted, 3U);
  EXPECT_EQ(restored.AdmitSample(Sample(3)).outcome, IngestOutcome::kDuplicate);
  EXPECT_TRUE(restored.AdmitSample(Sample(5)).late);
  EXPECT_EQ(restored.AdmitState(State(4, 12.0)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(restored.AdmitState(State(5, 11.0)).outcome, IngestOutcome::kRejected);
  EXPECT_EQ(restored.AdmitReport(Report(2)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(restored.AdmitReport(Report(1)).outcome, IngestOutcome::kAccepted);
}

// --- One record must never poison later ones (far-future times, huge seqs, restarts) -----------

TEST_F(IngestTest, RejectsAFarFutureMissionTimeNamingTheBound) {
  SampleRecord s = Sample(0);
  s.mission_time_s = 1e300;
  ExpectRejected(s, RejectReason::kTimeOutOfRange,
                 "mission_time_s = 1e+300 is not a credible mission time; expected <= 10000000 s");
}

TEST_F(IngestTest, RejectsARecordFarAheadOfTheMissionClockAndKeepsTheClock) {
  gate_ = MakeGate(IngestParams{.max_time_lead_s = 600.0});
  ASSERT_TRUE(gate_.AdmitSample(Sample(0)).accepted());  // the clock is now 10 s
  SampleRecord ahead = Sample(1);
  ahead.mission_time_s = 1e6;
  const IngestResult result = gate_.AdmitSample(ahead);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kTimeOutOfRange);
  EXPECT_THAT(result.rejection->message,
              HasSubstr("mission_time_s = 1000000 is 999990 s ahead of the mission clock 10 s; "
                        "expected at most 600 s ahead"));
  EXPECT_EQ(gate_.clock_s(), 10.0);
  EXPECT_TRUE(gate_.AdmitSample(Sample(2)).accepted());  // the robot's next sane sample passes
}

TEST_F(IngestTest, AFarFutureStateDoesNotFreezeTheRobot) {
  ASSERT_TRUE(gate_.AdmitState(State(0, 10.0)).accepted());
  EXPECT_EQ(gate_.AdmitState(State(1, 1e12)).outcome, IngestOutcome::kRejected);
  EXPECT_TRUE(gate_.AdmitState(State(2, 13.0)).accepted());
  EXPECT_TRUE(gate_.AdmitState(State(3, 16.0)).accepted());
  EXPECT_EQ(gate_.counters().rejected(RejectReason::kTimeOutOfRange), 1U);
}

TEST_F(IngestTest, AHugeStateSeqIsRejectedAndDoesNotLockTheRobotOut) {
  ASSERT_TRUE(gate_.AdmitState(State(0, 10.0)).accepted());
  const IngestResult result = gate_.AdmitState(State(std::numeric_limits<std::uint64_t>::max() - 1, 11.0));
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kInvalidValue);
  EXPECT_THAT(result.rejection->message,
              HasSubstr("seq = 18446744073709551614 is not valid; expected 0 <= seq < 281474976710656"));
  EXPECT_TRUE(gate_.AdmitState(State(1, 12.0)).accepted());
}

TEST_F(IngestTest, ANewIncarnationRestartsTheRobotsSequences) {
  SampleRecord first = Sample(5);
  first.incarnation = 11;
  ASSERT_TRUE(gate_.AdmitSample(first).accepted());
  RobotStateRecord state = State(40, 12.0);
  state.incarnation = 11;
  ASSERT_TRUE(gate_.AdmitState(state).accepted());
  // The robot's process restarts: its seqs start at 0 again, under a new incarnation.
  SampleRecord restarted = Sample(0);
  restarted.incarnation = 12;
  EXPECT_TRUE(gate_.AdmitSample(restarted).accepted());
  RobotStateRecord restarted_state = State(0, 13.0);
  restarted_state.incarnation = 12;
  EXPECT_TRUE(gate_.AdmitState(restarted_state).accepted());
  EXPECT_EQ(gate_.counters().robot_restarts, 1U);
  // A late record of the old process is ignored and counted, not applied.
  SampleRecord late = Sample(6);
  late.incarnation = 11;
  EXPECT_EQ(gate_.AdmitSample(late).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(gate_.counters().records_old_incarnation, 1U);
  EXPECT_EQ(gate_.counters().samples_accepted, 2U);
}

TEST_F(IngestTest, RecordsOfUnknownIncarnationBelongToTheCurrentOne) {
  SampleRecord s = Sample(0);
  s.incarnation = 11;
  ASSERT_TRUE(gate_.AdmitSample(s).accepted());
  EXPECT_EQ(gate_.AdmitSample(Sample(0)).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(gate_.counters().robot_restarts, 0U);
}

TEST_F(IngestTest, RejectsANegativeNichePartnerOtherThanNoRobot) {
  RobotStateRecord state = State(0, 10.0);
  state.niche_partner = RobotId(static_cast<std::uint32_t>(-5));
  const IngestResult result = gate_.AdmitState(state);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kInvalidValue);
  EXPECT_THAT(result.rejection->message,
              HasSubstr("niche_partner = -5 is not a robot id; expected -1 (NO_ROBOT) or 0..2147483647"));
}

TEST_F(IngestTest, RejectsCumulativeCountersGoingBackwards) {
  RobotStateRecord previous = State(0, 10.0);
  previous.seconds_in_state[static_cast<std::size_t>(ControlState::kPso)] = 8.0;
  previous.samples_sent = 40;
  ASSERT_TRUE(gate_.AdmitState(previous, nullptr).accepted());
  RobotStateRecord fewer_seconds = State(1, 11.0);
  fewer_seconds.seconds_in_state[static_cast<std::size_t>(ControlState::kPso)] = 7.5;
  fewer_seconds.samples_sent = 41;
  IngestResult result = gate_.AdmitState(fewer_seconds, &previous);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kCounterBackwards);
  EXPECT_THAT(result.rejection->message,
              HasSubstr("seconds_in_state[PSO] = 7.5 is below the previous state's 8 (seq 0); "
                        "expected a cumulative value >= 8"));
  RobotStateRecord fewer_samples = State(2, 12.0);
  fewer_samples.seconds_in_state = previous.seconds_in_state;
  fewer_samples.samples_sent = 39;
  result = gate_.AdmitState(fewer_samples, &previous);
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_THAT(result.rejection->message, HasSubstr("samples_sent = 39 is below the previous state's 40"));
  EXPECT_EQ(gate_.counters().states_rejected, 2U);
}

TEST_F(IngestTest, RejectsOneRobotMoreThanTheBound) {
  IngestGate gate = MakeGate(IngestParams{.max_robots = 2});
  EXPECT_TRUE(gate.AdmitSample(Sample(0, Uv(1.0, 1.0), 1)).accepted());
  EXPECT_TRUE(gate.AdmitSample(Sample(0, Uv(1.0, 1.0), 2)).accepted());
  const IngestResult result = gate.AdmitSample(Sample(0, Uv(1.0, 1.0), 3));
  ASSERT_EQ(result.outcome, IngestOutcome::kRejected);
  EXPECT_EQ(result.rejection->reason, RejectReason::kTooManyRobots);
  EXPECT_THAT(result.rejection->message,
              HasSubstr("robot 3 is one more than the 2 robots this twin tracks; expected at most "
                        "max_robots = 2 distinct robot ids"));
  EXPECT_TRUE(gate.AdmitSample(Sample(1, Uv(1.0, 1.0), 2)).accepted());  // known robots go on
}

TEST_F(IngestTest, IncarnationsAndTheClockRoundTripThroughRestore) {
  SampleRecord s = Sample(0);
  s.incarnation = 11;
  gate_.AdmitSample(s);
  s.incarnation = 12;
  gate_.AdmitSample(s);
  IngestGate restored = MakeGate();
  restored.Restore(gate_.state());
  EXPECT_EQ(restored.clock_s(), gate_.clock_s());
  s.incarnation = 11;
  EXPECT_EQ(restored.AdmitSample(s).outcome, IngestOutcome::kDuplicate);
  EXPECT_EQ(restored.counters().records_old_incarnation, 1U);
}

// --- SequenceTracker ---------------------------------------------------------------------------

TEST(SequenceTrackerTest, HugeJumpCostsOneHole) {
  SequenceTracker tracker;
  tracker.Observe(0);
  const SequenceTracker::Result r = tracker.Observe(1'000'000'000'000ULL);
  EXPECT_EQ(r.mark, SequenceTracker::Mark::kNew);
  EXPECT_EQ(r.gap, 999'999'999'999ULL);
  EXPECT_EQ(tracker.hole_count(), 1U);
  EXPECT_EQ(tracker.missing(), 999'999'999'999ULL);
  EXPECT_EQ(tracker.Observe(500).mark, SequenceTracker::Mark::kLate);
  EXPECT_EQ(tracker.hole_count(), 2U);
  EXPECT_TRUE(tracker.Seen(500));
  EXPECT_FALSE(tracker.Seen(501));
}

TEST(SequenceTrackerTest, ForgetsTheOldestHoleBeyondTheBound) {
  SequenceTracker tracker(0, 2);
  for (const std::uint64_t seq : {0, 2, 4}) EXPECT_EQ(tracker.Observe(seq).forgotten, 0U);
  EXPECT_EQ(tracker.Observe(6).forgotten, 1U);  // holes {1}, {3}, {5}: {1} goes
  EXPECT_EQ(tracker.hole_count(), 2U);
  EXPECT_EQ(tracker.missing(), 2U);
  EXPECT_EQ(tracker.Observe(1).mark, SequenceTracker::Mark::kDuplicate);
  EXPECT_EQ(tracker.Observe(3).mark, SequenceTracker::Mark::kLate);
}

TEST(SequenceTrackerTest, FromStateRejectsOverlappingHoles) {
  SequenceTracker::State state;
  state.next = 10;
  state.holes = {{1, 4}, {3, 5}};
  try {
    SequenceTracker::FromState(state, 16);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("hole 1 = [3, 5) is not valid"));
  }
}

TEST(RejectReasonTest, EveryReasonHasADistinctName) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    names.insert(ToString(static_cast<RejectReason>(i)));
  }
  EXPECT_EQ(names.size(), kRejectReasonCount);
  EXPECT_EQ(names.count("unknown_reason"), 0U);
}

}  // namespace
}  // namespace swarmtwin
