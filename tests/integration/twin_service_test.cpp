// The twin service as a real process, fed and queried over real Fast DDS: bad input is rejected
// and counted and never reaches the map; queries answer with error codes; coverage tiles reach a
// late-joining dashboard; operator commands reach the robots.
#include "services/sim/scenario.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"
#include "tests/support/twin_client.hpp"
#include "tests/support/twin_fixture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <limits>
#include <map>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
using namespace std::chrono_literals;

namespace {
const std::string& kSim = test::kSimExecutable;
const std::string kScenario = test::ScenarioPath("scenario-1-short");

class TwinServiceTest : public test::TwinFixture {
 protected:
  TwinServiceTest() : TwinFixture("twin-service", kScenario) {}
  void SetUp() override {
    TwinFixture::SetUp();
    twin_ = StartTwin({"--mission-id", "1"}, "twin.log");
  }
  void TearDown() override { ExpectCleanStop(*twin_); }

  msg::VibrationSample Sample(std::uint64_t seq, double u, double v, double amplitude) const {
    msg::VibrationSample s;
    s.seq(seq);
    s.mission_time_s(static_cast<double>(seq));
    const Eigen::Vector3d p = surface_->PointAt({u, v});
    msg::Vec3 p_W;
    p_W.x(p.x());
    p_W.y(p.y());
    p_W.z(p.z());
    s.p_W(p_W);
    msg::SurfacePoint uv;
    uv.u_m(u);
    uv.v_m(v);
    s.uv(uv);
    s.amplitude_mps2(amplitude);
    return s;
  }

  msg::MissionStatus WaitForSamples(std::uint64_t accepted_plus_rejected) {
    sdds::QueryClient client(participant_);
    msg::MissionStatus status;
    EXPECT_TRUE(test::WaitUntil(
        [&] {
          status = test::QueryStatus(client);
          return status.samples_accepted() + status.samples_rejected() + status.samples_duplicate() >=
                 accepted_plus_rejected;
        },
        30s));
    return status;
  }

  std::unique_ptr<test::ChildProcess> twin_;
  sdds::Participant participant_;
};
}  // namespace

TEST_F(TwinServiceTest, BadSamplesAreRejectedAndCountedAndNeverTouchTheMap) {
  sdds::Writer<msg::VibrationSampleBatch> writer(participant_);
  ASSERT_TRUE(writer.WaitForMatch(1, 30s));
  msg::VibrationSampleBatch batch;
  batch.robot_id(9);
  batch.mission_id(1);
  batch.batch_seq(0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  batch.samples().push_back(Sample(0, nan, 1.0, 1e-4));              // not finite
  batch.samples().push_back(Sample(1, 1.0, 1.0, -1.0));              // negative amplitude
  batch.samples().push_back(Sample(2, 1.0, 1.0, 1e6));               // absurd amplitude
  auto off = Sample(3, 1.0, 1.0, 1e-4);
  off.p_W().x(off.p_W().x() + 1.0);                                   // 1 m off the skin
  batch.samples().push_back(off);
  auto outside = Sample(4, 1.0, 1.0, 1e-4);
  outside.uv().u_m(9.0);                                              // outside the patch
  batch.samples().push_back(outside);
  writer.Write(batch);
  msg::VibrationSampleBatch other_mission = batch;
  other_mission.mission_id(2);
  other_mission.samples().clear();
  other_mission.samples().push_back(Sample(5, 1.0, 1.0, 1e-4));
  writer.Write(other_mission);

  const auto status = WaitForSamples(6);
  EXPECT_EQ(status.samples_rejected(), 6u);
  EXPECT_EQ(status.samples_accepted(), 0u);
  EXPECT_EQ(status.covered_cells(), 0u);
  EXPECT_NE(twin_->Output().find("not_finite"), std::string::npos) << twin_->Output();
  EXPECT_NE(twin_->Output().find("unknown_mission"), std::string::npos) << twin_->Output();

  // A good sample after the bad ones is taken; a duplicate of it is ignored.
  msg::VibrationSampleBatch good = batch;
  good.batch_seq(1);
  good.samples().clear();
  good.samples().push_back(Sample(10, 1.0, 1.0, 1e-4));
  writer.Write(good);
  writer.Write(good);
  const auto after = WaitForSamples(8);
  EXPECT_EQ(after.samples_accepted(), 1u);
  EXPECT_EQ(after.samples_duplicate(), 1u);
  EXPECT_EQ(after.sample_gaps(), 1u);  // seqs 0..9 never arrived valid
  EXPECT_GT(after.covered_cells(), 0u);
  EXPECT_TRUE(twin_->running());
}

TEST_F(TwinServiceTest, ARefinedReportMovesThePublishedSourceAndOneOfALaterReportIsRejected) {
  sdds::Writer<msg::SourceReport> writer(participant_);
  ASSERT_TRUE(writer.WaitForMatch(1, 30s));
  const auto report = [&](std::uint64_t seq, msg::SourceReportKind kind, std::uint64_t refines, double u, double v) {
    const msg::VibrationSample at = Sample(0, u, v, 0.0);
    msg::SourceReport r;
    r.robot_id(3);
    r.mission_id(1);
    r.seq(seq);
    r.kind(kind);
    r.mission_time_s(40.0 + static_cast<double>(seq));
    r.p_W(at.p_W());
    r.uv(at.uv());
    r.peak_mps2(5e-4);
    r.niche_members({3, 4});
    r.refines_seq(refines);
    return r;
  };
  writer.Write(report(0, msg::SOURCE_REPORT_KIND_CONFIRMED, 0, 1.0, 1.0));
  writer.Write(report(1, msg::SOURCE_REPORT_KIND_REFINED, 0, 1.2, 1.1));
  writer.Write(report(2, msg::SOURCE_REPORT_KIND_REFINED, 2, 0.5, 0.5));  // refines itself
  sdds::QueryClient client(participant_);
  msg::MissionStatus status;
  ASSERT_TRUE(test::WaitUntil(
      [&] {
        status = test::QueryStatus(client);
        return status.reports_accepted() + status.reports_rejected() >= 3;
      },
      30s))
      << twin_->Output();
  EXPECT_EQ(status.reports_accepted(), 2u);
  EXPECT_EQ(status.reports_rejected(), 1u);
  EXPECT_EQ(status.sources_confirmed(), 1u);
  EXPECT_NE(twin_->Output().find("refines_seq = 2 is not valid"), std::string::npos) << twin_->Output();
  // The source on the twin's topic is where the refinement put it, under its first id.
  sdds::Reader<msg::ConfirmedSource> sources(participant_);
  std::map<std::uint32_t, msg::ConfirmedSource> latest;
  EXPECT_TRUE(test::WaitUntil(
      [&] {
        for (auto& source : sources.Take()) latest[source.source_id()] = source;
        return latest.size() == 1 && std::abs(latest.begin()->second.uv().u_m() - 1.2) < 1e-9;
      },
      10s))
      << latest.size() << " sources";
  ASSERT_EQ(latest.count(0), 1u);
  EXPECT_NEAR(latest[0].uv().v_m(), 1.1, 1e-9);
  EXPECT_EQ(latest[0].confirmed_by(), (std::vector<std::uint32_t>{3, 4}));
  EXPECT_TRUE(twin_->running());
}

TEST_F(TwinServiceTest, QueriesAnswerWithErrorCodesThatNameTheProblem) {
  sdds::QueryClient client(participant_);
  msg::QueryRequest request;
  request.kind(msg::QUERY_KIND_CERTAINTY_AT);
  msg::SurfacePoint off;
  off.u_m(50.0);
  off.v_m(1.0);
  request.point(off);
  auto reply = client.Request(request, 10s).front();
  EXPECT_EQ(reply.error_code(), static_cast<int>(swarmtwin::ErrorCode::kInvalidArgument));
  EXPECT_NE(reply.error_msg().to_string().find("outside the surface"), std::string::npos)
      << reply.error_msg().to_string();

  request.kind(static_cast<msg::QueryKind>(42));
  reply = client.Request(request, 10s).front();
  EXPECT_EQ(reply.error_code(), static_cast<int>(swarmtwin::ErrorCode::kInvalidArgument));
  EXPECT_NE(reply.error_msg().to_string().find("valid kinds"), std::string::npos);

  request.kind(msg::QUERY_KIND_COMMAND);
  request.command(msg::COMMAND_KIND_RESUME);  // nothing to resume: the mission is not paused
  reply = client.Request(request, 10s).front();
  EXPECT_NE(reply.error_code(), 0);
  EXPECT_FALSE(reply.error_msg().to_string().empty());
}

TEST_F(TwinServiceTest, LateDashboardReceivesEveryTileAndCommandsReachTheRobots) {
  sdds::QueryClient client(participant_);
  test::ChildProcess sim({kSim, "--scenario", kScenario, "--wait-for-twin", "30", "--real-time-factor", "200",
                          "--linger", "5"},
                         dir_ + "/sim.log");
  ASSERT_TRUE(test::WaitUntil([&] { return test::QueryStatus(client).robots_alive() == 4; }, 60s));

  msg::QueryRequest pause;
  pause.kind(msg::QUERY_KIND_COMMAND);
  pause.command(msg::COMMAND_KIND_PAUSE);
  ASSERT_EQ(client.Request(pause, 10s).front().error_code(), 0);
  // The robots received the command: every one of them reports PAUSED.
  ASSERT_TRUE(test::WaitUntil(
      [&] { return test::QueryStatus(client).robots_by_state()[msg::CONTROL_STATE_PAUSED] == 4; }, 30s))
      << sim.Output();
  const double paused_coverage = test::QueryStatus(client).coverage_fraction();

  // A dashboard joining now gets every tile of the map from the transient-local history, and the
  // tiles show what the twin's map holds: the covered share of the raster's pixels is the map's
  // covered fraction (pixels of the unrolled raster and voxels of the curved surface differ in
  // number, so the two agree to a few percent, not exactly). Tiles are published at a bounded
  // rate, so the dashboard's picture may lag by one publication period: wait for it.
  sdds::Reader<msg::CoverageTile> tiles(participant_);
  std::map<std::uint32_t, msg::CoverageTile> latest;
  const std::size_t expected_tiles = 4;  // a 2 m x 2 m patch in 1.6 m tiles: 2 x 2
  std::size_t covered_pixels = 0;
  std::size_t surface_pixels = 0;
  EXPECT_TRUE(test::WaitUntil(
      [&] {
        for (auto& t : tiles.Take()) latest[t.tile_id()] = t;
        covered_pixels = surface_pixels = 0;
        for (const auto& [id, tile] : latest) {
          for (auto level : tile.certainty()) {
            surface_pixels += level != 255;
            covered_pixels += level != 255 && level >= 125;
          }
        }
        return latest.size() == expected_tiles &&
               std::abs(static_cast<double>(covered_pixels) / surface_pixels - paused_coverage) <= 0.02;
      },
      10s))
      << latest.size() << " tiles, " << covered_pixels << " of " << surface_pixels
      << " pixels covered, map coverage " << paused_coverage;
  EXPECT_EQ(surface_pixels, 400u);  // 2 m x 2 m in 0.1 m pixels
  EXPECT_EQ(test::QueryStatus(client).coverage_fraction(), paused_coverage);  // paused robots sense nothing new

  msg::QueryRequest resume = pause;
  resume.command(msg::COMMAND_KIND_RESUME);
  ASSERT_EQ(client.Request(resume, 10s).front().error_code(), 0);
  EXPECT_EQ(sim.WaitExit(120s), 0) << sim.Output();
  EXPECT_EQ(test::QueryStatus(client).phase(), msg::MISSION_PHASE_COMPLETE);
}
