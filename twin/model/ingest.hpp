#pragma once
/// Ingest validation: the gate every record passes before it may touch the coverage map or the
/// registries. It rejects (and counts, by reason) records that are not finite, not on the
/// surface, inside an obstacle, out of range, from another mission or going back in time, and it
/// tracks per-robot sequence numbers so that duplicates are ignored, gaps are counted, and late
/// (out-of-order) records that were never seen are still accepted: the coverage map is order-free.
/// Thread-compatible, not thread-safe.

#include "services/common/id.hpp"
#include "services/common/reject_reason.hpp"
#include "services/messages/records.hpp"
#include "services/geometry/surface.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmtwin {

/// A rejected record: the reason and a message that names the record, the offending value and
/// what would be valid, e.g. "sample robot 3 seq 17: amplitude_mps2 = 12.5 is outside [0, 10]".
struct Rejection {
  RejectReason reason{RejectReason::kInvalidValue};
  std::string message;
};

struct IngestParams {
  /// How far p_W may lie off the surface. The robot's feet are magnetically attached and the body
  /// is 7 mm tall, so a sensor position further than 2 cm from the skin is not on the surface.
  double surface_tolerance_m{0.02};
  /// How far uv_S and the surface point of p_W may disagree (along the surface). Half a 10 cm
  /// coverage cell: a larger disagreement would stamp the wrong cells.
  double uv_tolerance_m{0.05};
  /// Largest credible amplitude. The ISS acceleration environment tops out near 10 mg ≈ 0.1 m/s²
  /// and a failure source gives ≈ 5e-4 m/s²; 10 m/s² (100× the top of the spectrum) is physically
  /// absurd for a crawler on a spacecraft skin, so anything above is a sensor or encoding fault.
  double max_amplitude_mps2{10.0};
  /// The first sequence number of a robot's samples and reports. A first record with seq > first_seq
  /// means the records before it are missing (a late-joining twin gets them from history, late).
  std::uint64_t first_seq{0};
  /// Bound on the holes remembered per robot and stream (memory stays O(holes), not O(samples)).
  /// When exceeded, the oldest hole is forgotten: its seqs count as seen (a late arrival would be
  /// ignored as a duplicate) and are counted in IngestCounters::samples_forgotten. 4096 holes is
  /// far more than a reliable DDS stream leaves; it only bites a robot sending garbage seqs.
  std::size_t max_holes{4096};
  /// Largest credible mission time: 10^7 s ≈ 116 days, far beyond any inspection mission.
  double max_mission_time_s{1e7};
  /// How far a record may lie ahead of the mission clock, if set (the latest mission time accepted from
  /// any robot): robots share the mission clock, so honest records differ by a gait cycle or two
  /// (3 s each); 10 minutes also absorbs a paused or partitioned swarm. Without this bound one
  /// record at 1e12 s would become the mission's time for good. Known limits: the very first
  /// record a fresh twin accepts has no clock to be judged against (a twin may join mid-mission);
  /// and a fresh twin (no checkpoint) replaying the robots' history may reject a robot's latest
  /// state as ahead of the clock when older samples arrived first: the robot's next state passes.
  /// Off by default (nullopt): a simulator running at 300x real time legitimately moves the
  /// mission clock by more than 10 minutes while a twin restarts, and the twin would then refuse
  /// every new record (seen in the fault and restart tests). Set it for real-time missions.
  std::optional<double> max_time_lead_s;
  /// Largest credible sequence number, exclusive: 2^48 is 8900 years of records at 1 kHz. A seq
  /// near 2^64 would otherwise lock a robot out (every later state "stale", every gap enormous).
  std::uint64_t max_seq{std::uint64_t{1} << 48};
  /// Most robots the twin tracks; a record of one more is rejected (kTooManyRobots), so memory is
  /// bounded whatever ids arrive. Equal to the readers' DDS instance limit (services/dds/qos.cpp).
  std::size_t max_robots{16384};
  /// Incarnations remembered per robot as retired (see IngestGate); records of an older one are
  /// ignored and counted, however late they arrive.
  std::size_t max_retired_incarnations{8};
};

/// Which sequence numbers of one stream (one robot's samples, or reports) have been seen, in
/// O(holes) memory: a high-water mark plus the set of missing intervals below it.
class SequenceTracker {
 public:
  enum class Mark {
    kNew,        ///< above every seq seen so far
    kLate,       ///< below the high-water mark, never seen before: fills a hole
    kDuplicate,  ///< seen before
  };
  struct Result {
    Mark mark{Mark::kNew};
    std::uint64_t gap{0};        ///< seqs skipped by this record (kNew only)
    std::uint64_t forgotten{0};  ///< missing seqs forgotten because max_holes was exceeded
  };
  /// Plain state, for checkpoints: every seq >= next is unseen; holes are [begin, end) intervals.
  struct State {
    std::uint64_t next{0};
    std::vector<std::pair<std::uint64_t, std::uint64_t>> holes;
  };

  explicit SequenceTracker(std::uint64_t first_seq = 0, std::size_t max_holes = 4096);
  /// Marks seq as seen. seq must be >= first_seq and < UINT64_MAX (IngestGate checks).
  Result Observe(std::uint64_t seq);
  bool Seen(std::uint64_t seq) const;
  std::uint64_t next() const { return next_; }
  std::uint64_t missing() const { return missing_; }  ///< seqs below next() never seen
  std::size_t hole_count() const { return holes_.size(); }

  State state() const;
  /// @throws swarmtwin::Error (kInvalidArgument) if the holes are not sorted, disjoint,
  /// non-empty and below next.
  static SequenceTracker FromState(const State& state, std::size_t max_holes);

 private:
  std::uint64_t next_;
  std::size_t max_holes_;
  std::map<std::uint64_t, std::uint64_t> holes_;  // begin -> end (exclusive)
  std::uint64_t missing_{0};
};

/// Counts of everything the gate saw. Accepted records are those that reached the model.
struct IngestCounters {
  std::uint64_t samples_accepted{0};   ///< including late ones
  std::uint64_t samples_late{0};       ///< accepted out of order (filled a hole)
  std::uint64_t samples_duplicate{0};  ///< ignored: seq seen before
  std::uint64_t sample_gaps{0};        ///< gap events: a sample that skipped seqs
  std::uint64_t samples_skipped{0};    ///< seqs skipped by gap events, in total
  std::uint64_t samples_missing{0};    ///< seqs skipped and still not received (a gauge)
  std::uint64_t samples_forgotten{0};  ///< holes dropped because of IngestParams::max_holes
  std::uint64_t samples_rejected{0};
  std::uint64_t states_accepted{0};
  std::uint64_t states_stale{0};       ///< ignored: seq not above the last accepted state's
  std::uint64_t states_rejected{0};
  std::uint64_t reports_accepted{0};
  std::uint64_t reports_duplicate{0};
  std::uint64_t reports_rejected{0};
  std::uint64_t robot_restarts{0};            ///< a robot heard under a new incarnation
  std::uint64_t records_old_incarnation{0};   ///< ignored: from a robot's retired incarnation
  std::array<std::uint64_t, kRejectReasonCount> rejected_by_reason{};  ///< all record kinds
  std::uint64_t rejected(RejectReason reason) const {
    return rejected_by_reason[static_cast<std::size_t>(reason)];
  }
  std::uint64_t rejected_total() const;
};

/// What happened to one record.
enum class IngestOutcome {
  kAccepted,   ///< valid and new: apply it
  kDuplicate,  ///< valid, seen before (sample, report) or stale (state): ignore it
  kRejected,   ///< invalid: never apply it; log rejection->message (rate-limited)
};

struct IngestResult {
  IngestOutcome outcome{IngestOutcome::kAccepted};
  bool late{false};                   ///< accepted out of order
  std::optional<Rejection> rejection;  ///< set iff outcome == kRejected
  bool accepted() const { return outcome == IngestOutcome::kAccepted; }
};

/// Validates records and keeps per-robot sequence state and counters. A record is first checked
/// for content (stateless: mission, finiteness, surface, obstacles, ranges); a rejected record
/// leaves the sequence state untouched (so a garbage seq cannot poison it). Then:
/// - samples and reports: seq already seen -> kDuplicate; otherwise kAccepted (late if below the
///   high-water mark); gaps are counted when a seq skips ahead;
/// - states (keep-last on the wire, gaps are normal): seq <= last accepted seq -> kDuplicate
///   (stale); a newer seq with mission_time_s below the last accepted state's -> kTimeBackwards;
///   cumulative seconds_in_state or samples_sent below the previous state's -> kCounterBackwards.
/// Every record is also judged against the mission clock (IngestParams::max_time_lead_s) and the
/// robot bound (max_robots). A robot restart is recognised by its incarnation (records.hpp): a
/// record under a new non-zero incarnation starts the robot's sequence state afresh (counted in
/// robot_restarts) and retires the old incarnation, whose late records are then ignored and
/// counted (records_old_incarnation). A record with incarnation 0 belongs to the current one.
/// Holds a reference to the surface, which must outlive it.
class IngestGate {
 public:
  /// Per-robot state, for checkpoints.
  struct RobotSequenceState {
    RobotId robot_id;
    SequenceTracker::State samples;
    SequenceTracker::State reports;
    std::optional<std::uint64_t> last_state_seq;
    double last_state_time_s{0.0};
    std::uint64_t incarnation{0};
    std::vector<std::uint64_t> retired_incarnations;  ///< oldest first
  };
  struct State {
    IngestCounters counters;
    std::vector<RobotSequenceState> robots;  ///< sorted by robot id
    std::optional<double> clock_s;           ///< the mission clock; none before the first record
  };

  /// @throws swarmtwin::Error (kInvalidArgument) for non-finite or non-positive tolerances or
  /// bounds, first_seq >= max_seq, or max_holes, max_robots or max_retired_incarnations == 0.
  IngestGate(const Surface& surface, MissionId mission_id, IngestParams params = {});

  /// Content checks only; no state is read or changed.
  std::optional<Rejection> Check(const SampleRecord& sample) const;
  std::optional<Rejection> Check(const RobotStateRecord& state) const;
  std::optional<Rejection> Check(const SourceReportRecord& report) const;

  /// Checks, dedupes and counts. On kAccepted the caller must apply the record. `previous` is
  /// the robot's latest accepted state (nullptr if none), whose cumulative counters a new state
  /// may not undercut.
  IngestResult AdmitSample(const SampleRecord& sample);
  IngestResult AdmitState(const RobotStateRecord& state, const RobotStateRecord* previous = nullptr);
  IngestResult AdmitReport(const SourceReportRecord& report);

  /// The latest mission time accepted from any robot; none before the first record.
  std::optional<double> clock_s() const { return clock_s_; }

  const IngestCounters& counters() const { return counters_; }
  const IngestParams& params() const { return params_; }
  MissionId mission_id() const { return mission_id_; }

  State state() const;
  /// Replaces the sequence state and counters. @throws swarmtwin::Error (kInvalidArgument) if the
  /// state is inconsistent (see SequenceTracker::FromState); nothing changes then.
  void Restore(const State& state);

 private:
  /// Names a record in messages ("sample robot 3 seq 17"); formatted only on rejection.
  struct RecordName {
    const char* kind;
    RobotId robot_id;
    std::uint64_t seq;
    std::string str() const;
  };
  struct RobotSequences {
    SequenceTracker samples;
    SequenceTracker reports;
    std::optional<std::uint64_t> last_state_seq;
    double last_state_time_s{0.0};
    std::uint64_t incarnation{0};
    std::vector<std::uint64_t> retired_incarnations;
  };
  /// The robot's sequence state, created for a new robot; nullptr when the robot would exceed
  /// max_robots. A record under a new incarnation restarts it; kOldIncarnation: a retired one.
  enum class Lookup { kFound, kTooMany, kOldIncarnation };
  std::pair<Lookup, RobotSequences*> SequencesOf(RobotId robot_id, std::uint64_t incarnation);
  /// The stateful checks and bookkeeping common to every kind; returns the robot's sequences, or
  /// the result to return instead.
  struct Admission {
    RobotSequences* sequences{nullptr};
    std::optional<IngestResult> done;
  };
  Admission Admit(const RecordName& name, std::uint64_t incarnation, double mission_time_s,
                  std::uint64_t& kind_counter);
  IngestResult Reject(Rejection rejection, std::uint64_t& kind_counter);
  std::optional<Rejection> CheckMission(const RecordName& name, MissionId mission_id) const;
  std::optional<Rejection> CheckFiniteNumber(const RecordName& name, const char* field,
                                             double value) const;
  std::optional<Rejection> CheckFinitePlace(const RecordName& name, const Eigen::Vector3d& p_W,
                                            const Uv& uv_S) const;
  std::optional<Rejection> CheckTime(const RecordName& name, double mission_time_s) const;
  std::optional<Rejection> CheckClock(const RecordName& name, double mission_time_s) const;
  std::optional<Rejection> CheckCounters(const RecordName& name, const RobotStateRecord& state,
                                         const RobotStateRecord& previous) const;
  std::optional<Rejection> CheckPlace(const RecordName& name, const Eigen::Vector3d& p_W,
                                      const Uv& uv_S) const;
  /// uv_S (normalized: uv) is not inside an obstacle.
  std::optional<Rejection> CheckInspectable(const RecordName& name, const Uv& uv_S,
                                            const Uv& uv) const;
  /// first_seq <= seq < max_seq, for every kind.
  std::optional<Rejection> CheckSeq(const RecordName& name) const;
  /// Moves the mission clock to an accepted record's time.
  void Advance(double mission_time_s);
  std::optional<Rejection> CheckAmplitude(const RecordName& name, const char* field,
                                          double value_mps2) const;

  const Surface* surface_;  // not owned; a pointer so that the object is assignable
  MissionId mission_id_;
  IngestParams params_;
  IngestCounters counters_;
  std::map<RobotId, RobotSequences> robots_;
  std::optional<double> clock_s_;
};

}  // namespace swarmtwin
