// The twin service with DDS Security, as a real process over real Fast DDS with a real PKI made by
// scripts/make-pki for each test suite: outsiders (no certificate, another CA's, an expired one)
// discover nothing and change nothing; a monitor cannot command, an operator can; a robot's
// certificate cannot write as another robot; tampered governance or permissions stop a
// participant from starting, with an error that names the file; the recorder, as a monitor,
// records the secure mission and may write none of it.
#include "services/dds/raw_endpoint.hpp"
#include "services/dds/request_reply.hpp"
#include "services/history/recording_file.hpp"
#include "services/dds/security.hpp"
#include "services/sim/scenario.hpp"
#include "tests/security/pki.hpp"
#include "tests/support/twin_client.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <thread>

namespace sdds = swarmtwin::dds;
namespace msg = swarmtwin::msg;
namespace test = swarmtwin::test;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {
const std::string& kTwin = test::kTwinExecutable;
const std::string& kSim = test::kSimExecutable;
const std::string kScenario = test::ScenarioPath("scenario-1-short");
// Long enough for a participant to be announced twice (every 2 s) and to finish a handshake.
constexpr auto kDiscoveryWindow = 8s;

class SecureTwinTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_dir_ = new std::string(test::MakeTempDir("secure-twin"));
    pki_ = new std::string(*suite_dir_ + "/pki");
    other_pki_ = new std::string(*suite_dir_ + "/other-pki");
    test::MakePki(*pki_, {"--robots", "1-5", "--expired", "robot-4"});
    test::MakePki(*other_pki_, {"--robots", "1-2"});
  }
  static void TearDownTestSuite() {
    fs::remove_all(*suite_dir_);
    delete suite_dir_;
    delete pki_;
    delete other_pki_;
  }

  void SetUp() override {
    dir_ = test::MakeTempDir("secure-twin-case");
    scenario_ = swarmtwin::LoadScenarioFile(kScenario);
    surface_ = swarmtwin::BuildSurface(scenario_.site);
    twin_ = std::make_unique<test::ChildProcess>(
        std::vector<std::string>{kTwin, "--scenario", kScenario, "--security", *pki_, "--lease", "60"},
        dir_ + "/twin.log");
  }
  void TearDown() override {
    // A SIGTERM before the twin's main() installed its handler kills it outright: under ASan its
    // start-up took longer than a short test's body (31 ms). So wait until it is up.
    test::WaitUntil([&] { return twin_->Output().find("waiting for robots") != std::string::npos || !twin_->running(); },
                    20s);
    twin_->Signal(SIGTERM);
    EXPECT_EQ(twin_->WaitExit(20s), 0) << twin_->Output();
  }

  static sdds::ParticipantOptions As(const std::string& identity, const std::string& pki = *pki_) {
    return sdds::ParticipantOptions{.name = "test " + identity, .security_dir = pki, .identity = identity};
  }

  msg::VibrationSample Sample(std::uint64_t seq, double u, double v) const {
    msg::VibrationSample s;
    s.seq(seq);
    s.mission_time_s(static_cast<double>(seq));
    const Eigen::Vector3d p = surface_->PointAt({u, v});
    s.p_W().x(p.x());
    s.p_W().y(p.y());
    s.p_W().z(p.z());
    s.uv().u_m(u);
    s.uv().v_m(v);
    s.amplitude_mps2(1e-4);
    return s;
  }
  msg::VibrationSampleBatch Batch(std::uint32_t robot, std::uint64_t batch_seq, std::uint64_t first_seq,
                                  int n, double u) const {
    msg::VibrationSampleBatch b;
    b.robot_id(robot);
    b.mission_id(1);
    b.batch_seq(batch_seq);
    for (int i = 0; i < n; ++i) b.samples().push_back(Sample(first_seq + i, u, 0.5 + 0.1 * i));
    return b;
  }
  msg::RobotState State(std::uint32_t robot, std::uint64_t seq, double u, double v) const {
    msg::RobotState s;
    s.robot_id(robot);
    s.mission_id(1);
    s.seq(seq);
    s.mission_time_s(static_cast<double>(seq));
    const Eigen::Vector3d p = surface_->PointAt({u, v});
    s.p_W().x(p.x());
    s.p_W().y(p.y());
    s.p_W().z(p.z());
    s.uv().u_m(u);
    s.uv().v_m(v);
    s.heading_rad(0.5);
    s.state(msg::CONTROL_STATE_RANDOM_WALK);
    s.niche_partner(msg::NO_ROBOT);
    s.seconds_in_state({0, 0, 0, 0, 0, 0, 0});
    s.samples_sent(0);
    return s;
  }

  // The twin's status as an operator sees it.
  msg::MissionStatus OperatorStatus() {
    if (!operator_) {
      operator_ = std::make_unique<sdds::Participant>(As("operator-1"));
      operator_client_ = std::make_unique<sdds::QueryClient>(*operator_);
    }
    return test::QueryStatus(*operator_client_, 15s);
  }
  std::vector<msg::RobotState> OperatorRobots() {
    OperatorStatus();
    msg::QueryRequest request;
    request.kind(msg::QUERY_KIND_ROBOTS);
    std::vector<msg::RobotState> robots;
    for (const auto& reply : operator_client_->Request(request, 10s)) {
      robots.insert(robots.end(), reply.robots().begin(), reply.robots().end());
    }
    return robots;
  }
  static std::vector<msg::QueryReply> Command(sdds::QueryClient& client, msg::CommandKind kind) {
    msg::QueryRequest request;
    request.kind(msg::QUERY_KIND_COMMAND);
    request.command(kind);
    return client.Request(request, 15s);
  }

  // An outsider writes samples and watches the twin's status; both must stay unmatched, and the
  // twin's counters must not move.
  void ExpectOutsiderIsolated(sdds::Participant& outsider) {
    const msg::MissionStatus before = OperatorStatus();
    sdds::Writer<msg::VibrationSampleBatch> writer(outsider);
    sdds::Reader<msg::MissionStatus> status(outsider);
    EXPECT_FALSE(writer.WaitForMatch(1, kDiscoveryWindow)) << "the outsider's writer matched a reader";
    EXPECT_EQ(status.matched(), 0) << "the outsider's reader matched the twin's status writer";
    for (std::uint64_t i = 0; i < 5; ++i) writer.Write(Batch(1, i, 1 + 10 * i, 10, 1.0));
    EXPECT_TRUE(status.Take().empty());
    EXPECT_EQ(writer.matched(), 0);
    const msg::MissionStatus after = OperatorStatus();
    EXPECT_EQ(after.samples_accepted(), before.samples_accepted());
    EXPECT_EQ(after.samples_rejected(), before.samples_rejected());
    EXPECT_EQ(after.samples_duplicate(), before.samples_duplicate());
    EXPECT_EQ(after.covered_cells(), before.covered_cells());
    EXPECT_EQ(after.robots_alive(), before.robots_alive());
  }

  inline static std::string* suite_dir_ = nullptr;
  inline static std::string* pki_ = nullptr;
  inline static std::string* other_pki_ = nullptr;
  std::string dir_;
  swarmtwin::Scenario scenario_;
  std::unique_ptr<swarmtwin::Surface> surface_;
  std::unique_ptr<test::ChildProcess> twin_;
  std::unique_ptr<sdds::Participant> operator_;
  std::unique_ptr<sdds::QueryClient> operator_client_;
};
}  // namespace

TEST_F(SecureTwinTest, AParticipantWithoutACertificateDiscoversNothingAndChangesNothing) {
  sdds::Participant outsider(sdds::ParticipantOptions{.name = "no certificate"});
  ASSERT_FALSE(outsider.secure());
  ExpectOutsiderIsolated(outsider);
}

TEST_F(SecureTwinTest, AParticipantOfAnotherCaDiscoversNothingAndChangesNothing) {
  sdds::Participant outsider(As("robot-1", *other_pki_));
  ASSERT_TRUE(outsider.secure());
  ExpectOutsiderIsolated(outsider);
  EXPECT_TRUE(twin_->running());
}

TEST_F(SecureTwinTest, AnExpiredCertificateCannotJoin) {
  try {
    sdds::Participant expired(As("robot-4"));
    FAIL() << "a participant with an expired certificate was created";
  } catch (const swarmtwin::Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot-4/cert.pem"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("certificate has expired"), std::string::npos) << e.what();
  }
  // Fast DDS itself, given the same files without swarmtwin's own check, refuses it too.
  namespace fdds = eprosima::fastdds::dds;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(test::kSourceDir + "/config/dds/fastdds-secure.xml"),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("swarmtwin_secure_participant", qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  sdds::ApplySecurity(sdds::SecurityFiles::InPki(*pki_, "robot-4"), qos);
  fdds::DomainParticipant* raw = factory->create_participant(sdds::DefaultDomainId(), qos);
  if (raw != nullptr) {
    factory->delete_participant(raw);
    ADD_FAILURE() << "Fast DDS created a participant with an expired certificate";
  }
  const msg::MissionStatus status = OperatorStatus();
  EXPECT_EQ(status.samples_accepted(), 0u);
}

TEST_F(SecureTwinTest, AMonitorCannotCommandAndTheRobotsKeepRunningButAnOperatorCanPause) {
  test::ChildProcess sim({kSim, "--scenario", kScenario, "--security", *pki_, "--robots", "3",
                          "--real-time-factor", "20", "--wait-for-twin", "60", "--linger", "60"},
                         dir_ + "/sim.log");
  msg::MissionStatus status;
  ASSERT_TRUE(test::WaitUntil([&] { return (status = OperatorStatus()).samples_accepted() > 0; }, 90s))
      << sim.Output();
  ASSERT_EQ(status.phase(), msg::MISSION_PHASE_RUNNING);

  sdds::Participant monitor(As("monitor-1"));
  // Its permissions do not let a monitor publish mission commands at all...
  try {
    sdds::Writer<msg::MissionCommand> writer(monitor);
    ADD_FAILURE() << "a monitor created a mission command writer";
  } catch (const swarmtwin::Error& e) {
    EXPECT_NE(std::string(e.what()).find("create_datawriter(swarmtwin/mission/command)"), std::string::npos)
        << e.what();
  }
  // ...and a command query of a monitor is refused by the twin, which names why.
  sdds::QueryClient monitor_client(monitor);
  const auto refused = Command(monitor_client, msg::COMMAND_KIND_PAUSE);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_NE(refused.front().error_code(), 0);
  EXPECT_NE(std::string(refused.front().error_msg()).find("only operators (partition operator) may command"),
            std::string::npos)
      << refused.front().error_msg().c_str();
  EXPECT_NE(twin_->Output().find("refused (not_operator"), std::string::npos) << twin_->Output();
  // A monitor may still query what it may read.
  EXPECT_EQ(test::QueryStatus(monitor_client).phase(), msg::MISSION_PHASE_RUNNING);
  const std::uint64_t accepted = OperatorStatus().samples_accepted();
  ASSERT_TRUE(test::WaitUntil([&] { return (status = OperatorStatus()).samples_accepted() > accepted; }, 30s))
      << "the robots stopped after the monitor's command";
  EXPECT_EQ(status.phase(), msg::MISSION_PHASE_RUNNING);

  const auto paused = Command(*operator_client_, msg::COMMAND_KIND_PAUSE);
  ASSERT_EQ(paused.size(), 1u);
  EXPECT_EQ(paused.front().error_code(), 0) << paused.front().error_msg().c_str();
  EXPECT_EQ(OperatorStatus().phase(), msg::MISSION_PHASE_PAUSED);
  sim.Signal(SIGTERM);
  EXPECT_TRUE(sim.WaitExit(30s).has_value());
}

TEST_F(SecureTwinTest, TheRecorderAsAMonitorRecordsTheSecureMissionAndCannotWriteIt) {
  const std::string file = dir_ + "/mission.mcap";
  test::ChildProcess recorder({test::kBinaryDir + "/clients/recorder/swarmtwin-recorder", "--out", file, "--security",
                               *pki_, "--identity", "monitor-1", "--flush-interval", "0.2"},
                              dir_ + "/recorder.log");
  ASSERT_TRUE(test::WaitUntil([&] { return recorder.Output().find("secure)") != std::string::npos; }, 20s))
      << recorder.Output();
  // Robot 1 writes as itself; the twin takes it, and so does the recorder.
  sdds::Participant robot1(As("robot-1"));
  sdds::Writer<msg::VibrationSampleBatch> samples(robot1);
  sdds::Writer<msg::RobotState> state(robot1);
  ASSERT_TRUE(samples.WaitForMatch(2, 30s)) << "the twin's and the recorder's readers";
  state.Write(State(1, 1, 1.0, 0.5));
  samples.Write(Batch(1, 1, 1, 10, 1.0));
  ASSERT_TRUE(test::WaitUntil([&] { return OperatorStatus().samples_accepted() == 10; }, 30s));
  std::this_thread::sleep_for(1s);
  recorder.Signal(SIGTERM);
  ASSERT_EQ(recorder.WaitExit(20s), 0) << recorder.Output();
  const swarmtwin::history::RecordingFile recording(file);
  std::map<sdds::TopicId, int> messages;
  recording.ForEach([&](const swarmtwin::history::Recorded& r) { return ++messages[r.channel->topic], true; });
  EXPECT_EQ(messages[sdds::TopicId::kSamples], 1);
  EXPECT_GE(messages[sdds::TopicId::kRobotState], 1);
  EXPECT_GE(messages[sdds::TopicId::kStatus], 1) << "the twin's status, which only monitors and operators read";

  // A monitor may write none of what it records: replaying as monitor-1 is refused at the writer.
  sdds::Participant monitor(As("monitor-1"));
  EXPECT_THROW(sdds::RawWriter(monitor, sdds::TopicId::kSamples), swarmtwin::Error);
  EXPECT_THROW(sdds::RawWriter(monitor, sdds::TopicId::kRobotState), swarmtwin::Error);
}

TEST_F(SecureTwinTest, RobotThreesCertificateWritingAsRobotFiveIsRefusedAndCounted) {
  sdds::Participant robot5(As("robot-5"));
  sdds::Writer<msg::RobotState> state5(robot5);
  sdds::Writer<msg::VibrationSampleBatch> samples5(robot5);
  ASSERT_TRUE(samples5.WaitForMatch(1, 30s));
  ASSERT_TRUE(state5.WaitForMatch(1, 30s));
  state5.Write(State(5, 1, 1.0, 1.0));
  samples5.Write(Batch(5, 0, 1, 3, 1.0));
  msg::MissionStatus status;
  ASSERT_TRUE(test::WaitUntil([&] { return (status = OperatorStatus()).samples_accepted() == 3; }, 20s));
  std::vector<msg::RobotState> robots;
  ASSERT_TRUE(test::WaitUntil([&] { return (robots = OperatorRobots()).size() == 1; }, 20s));
  const msg::RobotState robot5_before = robots.front();
  const std::uint32_t covered_before = status.covered_cells();

  sdds::Participant robot3(As("robot-3"));
  ASSERT_EQ(robot3.identity_partition(), "robot/3");
  sdds::Writer<msg::RobotState> state3(robot3);
  sdds::Writer<msg::VibrationSampleBatch> samples3(robot3);
  ASSERT_TRUE(samples3.WaitForMatch(1, 30s));
  ASSERT_TRUE(state3.WaitForMatch(1, 30s));
  state3.Write(State(5, 2, 1.5, 1.5));
  samples3.Write(Batch(5, 1, 4, 4, 1.5));
  ASSERT_TRUE(test::WaitUntil([&] { return (status = OperatorStatus()).samples_rejected() == 4; }, 20s))
      << "rejected " << status.samples_rejected() << "\n" << twin_->Output();
  EXPECT_EQ(status.samples_accepted(), 3u);
  EXPECT_EQ(status.covered_cells(), covered_before);
  robots = OperatorRobots();
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_EQ(robots.front().seq(), robot5_before.seq());
  EXPECT_EQ(robots.front().uv().u_m(), robot5_before.uv().u_m());
  EXPECT_EQ(robots.front().uv().v_m(), robot5_before.uv().v_m());
  const std::string log = twin_->Output();
  EXPECT_NE(log.find("refused (other_robot, 1 so far): state of robot 5: its writer is in partition robot/3"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("refused (other_robot, 2 so far): samples batch of robot 5 (4 samples): its writer is "
                     "in partition robot/3"),
            std::string::npos)
      << log;

  // Robot 3 as itself is welcome.
  samples3.Write(Batch(3, 0, 1, 2, 0.5));
  ASSERT_TRUE(test::WaitUntil([&] { return (status = OperatorStatus()).samples_accepted() == 5; }, 20s));
}

TEST_F(SecureTwinTest, TheCliTakesThePkiAndIdentityAndOnlyAnOperatorCommands) {
  const std::string cli = test::kBinaryDir + "/clients/cli/swarmtwin";
  const auto [status_code, status_output] =
      test::RunCommand({cli, "status", "--security", *pki_, "--identity", "monitor-1", "--timeout", "20"}, 60s);
  EXPECT_EQ(status_code, 0) << status_output;
  const auto [monitor_code, monitor_output] = test::RunCommand(
      {cli, "command", "pause", "--security", *pki_, "--identity", "monitor-1", "--timeout", "20"}, 60s);
  EXPECT_EQ(monitor_code, 1) << monitor_output;
  EXPECT_NE(monitor_output.find("only operators (partition operator) may command"), std::string::npos)
      << monitor_output;
  const auto [plain_code, plain_output] = test::RunCommand({cli, "status", "--timeout", "5"}, 60s);
  EXPECT_EQ(plain_code, 3) << "a CLI without a certificate reached the secure twin\n" << plain_output;
}

namespace {
// Copies the PKI, breaks the signature of one file by changing its signed text, and runs the twin.
std::pair<int, std::string> TwinWithTampered(const std::string& pki, const std::string& dir,
                                             const std::string& file, const std::string& from,
                                             const std::string& to) {
  const std::string copy = dir + "/tampered";
  fs::copy(pki, copy, fs::copy_options::recursive);
  std::string text = test::ReadFile(copy + "/" + file);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from << " not in " << file;
  text.replace(at, from.size(), to);
  test::WriteFile(copy + "/" + file, text);
  return test::RunCommand({kTwin, "--scenario", kScenario, "--security", copy}, 30s);
}
}  // namespace

TEST_F(SecureTwinTest, ATamperedGovernanceStopsTheParticipantWithAnErrorNamingTheFile) {
  const auto [code, output] = TwinWithTampered(
      *pki_, dir_, "governance.p7s", "<allow_unauthenticated_participants>false",
      "<allow_unauthenticated_participants>true");
  // A bad file of the PKI named on the command line (--security DIR): exit 2 (README, Exit codes).
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("tampered/governance.p7s: its signature does not verify against the permissions CA"),
            std::string::npos)
      << output;
}

TEST_F(SecureTwinTest, ATamperedPermissionsFileStopsTheParticipantWithAnErrorNamingTheFile) {
  const auto [code, output] = TwinWithTampered(*pki_, dir_, "twin/permissions.p7s",
                                               "<partition>robot/*</partition>", "<partition>*</partition>");
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("tampered/twin/permissions.p7s: its signature does not verify"), std::string::npos)
      << output;
}

TEST_F(SecureTwinTest, FastDdsItselfRefusesATamperedGovernance) {
  const std::string copy = dir_ + "/tampered-raw";
  fs::copy(*pki_, copy, fs::copy_options::recursive);
  std::string text = test::ReadFile(copy + "/governance.p7s");
  const auto at = text.find("<enable_join_access_control>true");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 32, "<enable_join_access_control>fals");
  test::WriteFile(copy + "/governance.p7s", text);
  EXPECT_THROW(sdds::VerifySecurityFiles(sdds::SecurityFiles::InPki(copy, "robot-1")), swarmtwin::Error);
  namespace fdds = eprosima::fastdds::dds;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(test::kSourceDir + "/config/dds/fastdds-secure.xml"),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("swarmtwin_secure_participant", qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  sdds::ApplySecurity(sdds::SecurityFiles::InPki(copy, "robot-1"), qos);
  fdds::DomainParticipant* raw = factory->create_participant(sdds::DefaultDomainId(), qos);
  EXPECT_EQ(raw, nullptr) << "Fast DDS accepted a governance whose signature is broken";
  if (raw != nullptr) factory->delete_participant(raw);
}

TEST(UnsecuredTwin, AcceptsWritersInNoPartitionButRefusesOneInAnotherRobotsPartition) {
  const std::string dir = test::MakeTempDir("unsecured-partitions");
  const swarmtwin::Scenario scenario = swarmtwin::LoadScenarioFile(kScenario);
  const auto surface = swarmtwin::BuildSurface(scenario.site);
  test::ChildProcess twin({kTwin, "--scenario", kScenario}, dir + "/twin.log");
  const auto batch = [&](std::uint32_t robot, std::uint64_t first_seq) {
    msg::VibrationSampleBatch b;
    b.robot_id(robot);
    b.mission_id(1);
    b.batch_seq(first_seq);
    for (std::uint64_t i = 0; i < 3; ++i) {
      msg::VibrationSample s;
      s.seq(first_seq + i);
      s.mission_time_s(static_cast<double>(first_seq + i));
      const Eigen::Vector3d p = surface->PointAt({1.0, 0.5 + 0.1 * static_cast<double>(i)});
      s.p_W().x(p.x());
      s.p_W().y(p.y());
      s.p_W().z(p.z());
      s.uv().u_m(1.0);
      s.uv().v_m(0.5 + 0.1 * static_cast<double>(i));
      s.amplitude_mps2(1e-4);
      b.samples().push_back(s);
    }
    return b;
  };
  sdds::Participant plain(sdds::ParticipantOptions{.name = "no partition"});
  ASSERT_EQ(plain.identity_partition(), "");
  sdds::Participant robot3(sdds::ParticipantOptions{.name = "robot 3", .identity = "robot-3"});
  ASSERT_FALSE(robot3.secure());
  ASSERT_EQ(robot3.identity_partition(), "robot/3");
  sdds::Writer<msg::VibrationSampleBatch> anyone(plain);
  sdds::Writer<msg::VibrationSampleBatch> as_robot3(robot3);
  ASSERT_TRUE(anyone.WaitForMatch(1, 30s));
  ASSERT_TRUE(as_robot3.WaitForMatch(1, 30s));
  anyone.Write(batch(5, 1));     // no partition: accepted, as before security existed
  as_robot3.Write(batch(3, 1));  // its own partition: accepted
  as_robot3.Write(batch(5, 4));  // another robot's records from robot/3: refused
  sdds::QueryClient client(plain);
  msg::MissionStatus status;
  EXPECT_TRUE(test::WaitUntil(
      [&] {
        status = test::QueryStatus(client);
        return status.samples_accepted() + status.samples_rejected() >= 9;
      },
      20s));
  EXPECT_EQ(status.samples_accepted(), 6u);
  EXPECT_EQ(status.samples_rejected(), 3u);
  EXPECT_NE(twin.Output().find("refused (other_robot, 1 so far): samples batch of robot 5 (3 samples): its "
                               "writer is in partition robot/3"),
            std::string::npos)
      << twin.Output();
  twin.Signal(SIGTERM);
  EXPECT_EQ(twin.WaitExit(20s), 0) << twin.Output();
}
