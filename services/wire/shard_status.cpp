#include "services/wire/shard_status.hpp"

#include "services/common/error.hpp"
#include "services/common/format.hpp"
#include "services/dds/check.hpp"
#include "services/dds/endpoint.hpp"

#include <algorithm>
#include <set>

namespace swarmtwin::wire {
namespace {

int CountOf(const msg::MissionStatus& s) { return s.shard_count() == 0 ? 1 : s.shard_count(); }

template <typename Get>
auto Largest(const std::vector<msg::MissionStatus>& shards, Get get) {
  auto best = get(shards.front());
  for (const auto& s : shards) best = std::max(best, get(s));
  return best;
}

template <typename Get>
auto Sum(const std::vector<msg::MissionStatus>& shards, Get get) {
  decltype(get(shards.front())) total{};
  for (const auto& s : shards) total += get(s);
  return total;
}

// The coverage of several shards' disjoint cells, the one merge of statuses and of region
// answers: cells and areas add up, the covered fraction and the mean certainty weigh by area.
class CoverageSum {
 public:
  void Add(std::uint32_t cells, double area_m2, double covered_area_m2, double mean_certainty) {
    cells_ += cells;
    area_m2_ += area_m2;
    covered_area_m2_ += covered_area_m2;
    certainty_area_m2_ += mean_certainty * area_m2;
  }
  std::uint32_t cells() const { return cells_; }
  double area_m2() const { return area_m2_; }
  double covered_area_m2() const { return covered_area_m2_; }
  double covered_fraction() const { return area_m2_ > 0.0 ? std::min(1.0, covered_area_m2_ / area_m2_) : 0.0; }
  double mean_certainty() const { return area_m2_ > 0.0 ? std::min(1.0, certainty_area_m2_ / area_m2_) : 0.0; }

 private:
  std::uint32_t cells_{0};
  double area_m2_{0.0};
  double covered_area_m2_{0.0};
  double certainty_area_m2_{0.0};
};

msg::MissionPhase MergedPhase(const std::vector<msg::MissionStatus>& shards, bool reached) {
  const auto any = [&](msg::MissionPhase phase) {
    return std::any_of(shards.begin(), shards.end(), [&](const auto& s) { return s.phase() == phase; });
  };
  if (any(msg::MissionPhase::MISSION_PHASE_ABORTED)) return msg::MissionPhase::MISSION_PHASE_ABORTED;
  const bool started = std::any_of(shards.begin(), shards.end(), [](const auto& s) {
    return s.phase() != msg::MissionPhase::MISSION_PHASE_PENDING;
  });
  if (reached && started) return msg::MissionPhase::MISSION_PHASE_COMPLETE;
  if (any(msg::MissionPhase::MISSION_PHASE_PAUSED)) return msg::MissionPhase::MISSION_PHASE_PAUSED;
  return started ? msg::MissionPhase::MISSION_PHASE_RUNNING : msg::MissionPhase::MISSION_PHASE_PENDING;
}

}  // namespace

MergedStatus MergeShardStatuses(const std::vector<msg::MissionStatus>& shards) {
  if (shards.empty()) ThrowInvalidArgument("MergeShardStatuses: no status to merge; expected one per shard");
  const msg::MissionStatus& first = shards.front();
  const int count = CountOf(first);
  std::set<int> seen;
  for (const auto& s : shards) {
    if (s.mission_id() != first.mission_id() || CountOf(s) != count) {
      ThrowInvalidArgument("MergeShardStatuses: a status of mission " + std::to_string(s.mission_id()) + ", shard " +
                           std::to_string(s.shard_index()) + " of " + std::to_string(CountOf(s)) +
                           " among those of mission " + std::to_string(first.mission_id()) + " with " +
                           std::to_string(count) + " shards; expected the shards of one sharded twin");
    }
    if (s.shard_index() >= count) {
      ThrowInvalidArgument("MergeShardStatuses: shard_index " + std::to_string(s.shard_index()) +
                           " is not valid; expected 0.." + std::to_string(count - 1));
    }
    seen.insert(s.shard_index());
  }

  MergedStatus merged;
  for (int k = 0; k < count; ++k) {
    if (!seen.contains(k)) merged.missing_shards.push_back(k);
  }
  msg::MissionStatus& out = merged.status;
  out.mission_id(first.mission_id());
  out.shard_index(0);
  out.shard_count(static_cast<std::uint16_t>(count));

  // Coverage: disjoint cells.
  CoverageSum coverage;
  for (const auto& s : shards) {
    coverage.Add(s.total_cells(), s.total_area_m2(), s.covered_area_m2(), s.mean_certainty());
  }
  out.covered_cells(Sum(shards, [](const auto& s) { return s.covered_cells(); }));
  out.total_cells(coverage.cells());
  out.covered_area_m2(coverage.covered_area_m2());
  out.total_area_m2(coverage.area_m2());
  out.coverage_fraction(coverage.covered_fraction());
  out.mean_certainty(coverage.mean_certainty());
  out.coverage_threshold(first.coverage_threshold());

  // The same records in every shard: the most advanced one.
  out.sources_confirmed(Largest(shards, [](const auto& s) { return s.sources_confirmed(); }));
  const auto freshest = std::max_element(shards.begin(), shards.end(), [](const auto& a, const auto& b) {
    return a.states_accepted() < b.states_accepted();
  });
  out.robots_alive(freshest->robots_alive());
  out.robots_lost(freshest->robots_lost());
  out.robots_by_state(freshest->robots_by_state());
  out.elapsed_s(Largest(shards, [](const auto& s) { return s.elapsed_s(); }));
  out.samples_accepted(Largest(shards, [](const auto& s) { return s.samples_accepted(); }));
  out.samples_duplicate(Largest(shards, [](const auto& s) { return s.samples_duplicate(); }));
  out.samples_rejected(Largest(shards, [](const auto& s) { return s.samples_rejected(); }));
  out.sample_gaps(Largest(shards, [](const auto& s) { return s.sample_gaps(); }));
  out.states_accepted(freshest->states_accepted());
  out.states_rejected(Largest(shards, [](const auto& s) { return s.states_rejected(); }));
  out.reports_accepted(Largest(shards, [](const auto& s) { return s.reports_accepted(); }));
  out.reports_rejected(Largest(shards, [](const auto& s) { return s.reports_rejected(); }));
  for (std::size_t i = 0; i < out.rejected_by_reason().size(); ++i) {
    out.rejected_by_reason()[i] = Largest(shards, [i](const auto& s) { return s.rejected_by_reason()[i]; });
  }
  out.robot_restarts(Largest(shards, [](const auto& s) { return s.robot_restarts(); }));
  out.records_old_incarnation(Largest(shards, [](const auto& s) { return s.records_old_incarnation(); }));

  // Each shard's own.
  out.checkpoint_failures(Sum(shards, [](const auto& s) { return s.checkpoint_failures(); }));
  out.dds_samples_lost(Sum(shards, [](const auto& s) { return s.dds_samples_lost(); }));
  out.dds_samples_rejected(Sum(shards, [](const auto& s) { return s.dds_samples_rejected(); }));
  out.dds_incompatible_writers(Sum(shards, [](const auto& s) { return s.dds_incompatible_writers(); }));
  for (const auto& s : shards) {
    if (s.persistence_error().size() == 0) continue;
    const std::string error = "shard " + std::to_string(s.shard_index()) + ": " + s.persistence_error().to_string();
    out.persistence_error(error.substr(0, msg::MAX_PERSISTENCE_ERROR));
    break;
  }

  const bool reached = merged.missing_shards.empty() && out.coverage_fraction() >= out.coverage_threshold();
  out.phase(MergedPhase(shards, reached));
  const bool all_complete = std::all_of(shards.begin(), shards.end(), [](const auto& s) {
    return s.phase() == msg::MissionPhase::MISSION_PHASE_COMPLETE;
  });
  out.time_complete_s(!reached ? -1.0
                      : all_complete ? Largest(shards, [](const auto& s) { return s.time_complete_s(); })
                                     : out.elapsed_s());
  return merged;
}

MergedStatus ShardStatusBoard::Update(const msg::MissionStatus& status, Clock::time_point now) {
  MergeShardStatuses({status});  // validates it
  if (!shards_.empty() && (shards_.front().status.mission_id() != status.mission_id() ||
                           CountOf(shards_.front().status) != CountOf(status))) {
    shards_.clear();
  }
  const auto same = std::find_if(shards_.begin(), shards_.end(),
                                 [&](const Held& h) { return h.status.shard_index() == status.shard_index(); });
  if (same != shards_.end()) {
    *same = Held{status, now};
  } else {
    shards_.push_back(Held{status, now});
  }
  return *Current(now);
}

std::optional<MergedStatus> ShardStatusBoard::Current(Clock::time_point now) const {
  if (shards_.empty()) return std::nullopt;
  // A shard whose writer is gone leaves the merge, unless none is alive (see the header).
  const bool any_alive = std::any_of(shards_.begin(), shards_.end(), [](const Held& h) { return h.alive; });
  std::vector<msg::MissionStatus> statuses;
  for (const Held& h : shards_) {
    if (h.alive || !any_alive) statuses.push_back(h.status);
  }
  MergedStatus merged = MergeShardStatuses(statuses);
  for (const Held& h : shards_) {
    if ((h.alive || !any_alive) && now - h.heard > silent_after_) merged.silent_shards.push_back(h.status.shard_index());
  }
  std::sort(merged.silent_shards.begin(), merged.silent_shards.end());
  return merged;
}

bool ShardStatusBoard::SetAlive(const msg::MissionStatus& status, bool alive) {
  if (shards_.empty() || shards_.front().status.mission_id() != status.mission_id() ||
      CountOf(shards_.front().status) != CountOf(status)) {
    return false;
  }
  for (Held& h : shards_) {
    if (h.status.shard_index() != status.shard_index()) continue;
    if (h.alive == alive) return false;
    h.alive = alive;
    return true;
  }
  return false;
}

namespace {
// The status topic's reader QoS, requesting the writers' own liveliness: Fast DDS 2.9.1 tells a
// reader that a writer lost its liveliness only if the reader requested exactly the writer's kind
// and lease (WLP::sub_liveliness_changed compares both); with the default (infinite) request the
// instance turned NOT_ALIVE only once the participant lease (10 s in the loopback profile)
// unmatched the writer. Only these readers ask for it: a writer offering no lease (another
// vendor's) still matches every other status reader (idl/README.md).
eprosima::fastdds::dds::DataReaderQos LivelinessFollowingQos() {
  auto qos = dds::ReaderQos(dds::TopicId::kStatus);
  qos.liveliness().kind = dds::WriterQos(dds::TopicId::kStatus).liveliness().kind;
  qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(dds::QosOf(dds::TopicId::kStatus).liveliness_lease_s, 0);
  return qos;
}
}  // namespace

struct StatusTopicReader::Impl {
  explicit Impl(dds::Participant& participant) : reader(participant, LivelinessFollowingQos(), signal) {}
  dds::DataSignal signal;  // before the reader, whose listener wakes it
  dds::Reader<msg::MissionStatus> reader;
};

StatusTopicReader::StatusTopicReader(dds::Participant& participant) : impl_(std::make_unique<Impl>(participant)) {}

StatusTopicReader::~StatusTopicReader() = default;

std::vector<StatusTopicReader::Instance> StatusTopicReader::Read(std::chrono::milliseconds wait) {
  namespace fdds = eprosima::fastdds::dds;
  if (wait.count() > 0) impl_->signal.Wait(wait);
  fdds::LoanableSequence<msg::MissionStatus> samples;
  fdds::SampleInfoSeq infos;
  const auto code = impl_->reader.get()->read(samples, infos, fdds::LENGTH_UNLIMITED, fdds::ANY_SAMPLE_STATE,
                                              fdds::ANY_VIEW_STATE, fdds::ANY_INSTANCE_STATE);
  std::vector<Instance> out;
  if (code == eprosima::fastrtps::types::ReturnCode_t::RETCODE_NO_DATA) return out;
  dds::CheckDds(code, "read(swarmtwin/twin/status)");
  for (fdds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
    const fdds::SampleInfo& info = infos[i];
    if (!info.valid_data) continue;
    const auto& t = info.source_timestamp;
    out.push_back({.status = samples[i],
                   .alive = info.instance_state == fdds::ALIVE_INSTANCE_STATE,
                   .fresh = info.sample_state == fdds::NOT_READ_SAMPLE_STATE,
                   .source_ns = t.seconds() > 0 ? static_cast<std::uint64_t>(t.seconds()) * 1'000'000'000ULL + t.nanosec()
                                                : 0});
  }
  impl_->reader.get()->return_loan(samples, infos);
  return out;
}

int StatusTopicReader::matched() const { return impl_->reader.matched(); }

std::optional<msg::CoverageTile> ShardTileBoard::Update(const msg::CoverageTile& tile) {
  auto& shards = tiles_[{tile.mission_id(), tile.tile_id()}];
  const auto held = shards.find(tile.shard_index());
  if (held != shards.end() && held->second.version() > tile.version()) return std::nullopt;
  shards[tile.shard_index()] = tile;
  if (shards.size() == 1) return tile;
  msg::CoverageTile merged = tile;
  std::uint64_t version = 0;
  std::vector<std::uint8_t> levels(tile.certainty().size(), msg::TILE_NO_CELL);
  for (const auto& [index, part] : shards) {
    version += part.version();
    for (std::size_t i = 0; i < std::min(part.certainty().size(), levels.size()); ++i) {
      const std::uint8_t level = part.certainty()[i];
      if (level == msg::TILE_NO_CELL) continue;
      levels[i] = levels[i] == msg::TILE_NO_CELL ? level : std::max(levels[i], level);
    }
  }
  merged.version(version);
  merged.certainty(levels);
  return merged;
}

msg::RegionCoverage MergeRegionCoverage(const std::vector<msg::RegionCoverage>& parts) {
  if (parts.empty()) ThrowInvalidArgument("MergeRegionCoverage: no part to merge; expected one per shard");
  CoverageSum coverage;
  for (const auto& part : parts) {
    coverage.Add(part.cells(), part.area_m2(), part.covered_fraction() * part.area_m2(), part.mean_certainty());
  }
  msg::RegionCoverage out = parts.front();
  out.cells(coverage.cells());
  out.area_m2(coverage.area_m2());
  out.covered_fraction(coverage.covered_fraction());
  out.mean_certainty(coverage.mean_certainty());
  return out;
}

std::string DescribeMissing(const MergedStatus& merged) {
  if (merged.missing_shards.empty()) return "";
  std::string list;
  for (const int k : merged.missing_shards) list += (list.empty() ? "" : ", ") + std::to_string(k);
  const bool one = merged.missing_shards.size() == 1;
  return std::string(one ? "shard " : "shards ") + list + " of " + std::to_string(merged.status.shard_count()) +
         (one ? " is missing: its" : " are missing: their") + " cells are not counted";
}

std::string DescribeSilent(const MergedStatus& merged, std::chrono::milliseconds silent_after) {
  const auto& silent = merged.silent_shards;
  if (silent.empty()) return "";
  const std::string since =
      " (no status for more than " + FormatNumber(static_cast<double>(silent_after.count()) / 1000.0) + " s)";
  if (merged.status.shard_count() <= 1) return "the twin is silent" + since + ": its figures are as last reported";
  std::string list;
  for (const int k : silent) list += (list.empty() ? "" : ", ") + std::to_string(k);
  return std::string(silent.size() == 1 ? "shard " : "shards ") + list + " of " +
         std::to_string(merged.status.shard_count()) + (silent.size() == 1 ? " is" : " are") + " silent" + since +
         ": " + (silent.size() == 1 ? "its" : "their") + " cells are counted as last reported";
}

}  // namespace swarmtwin::wire
