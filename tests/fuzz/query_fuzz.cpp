// Fuzz harness: the twin's query handling from raw wire bytes. An input is the CDR bytes
// (encapsulation header + XCDR1 body) of one QueryRequest, deserialized by the generated type as
// the twin's request reader does, then answered as the twin's query thread does: read kinds by
// twin/service/query_answers (AnswerRead) against a model holding samples, robots and a confirmed
// source; COMMAND by TwinModel::Apply on a fresh model; a refusal becomes an error reply.
// Checked: every refusal is an error reply whose message names the problem; every reply (error
// or not) fits the IDL's bounds, i.e. the twin's reply writer could send it; the chunks are
// numbered 0..n-1 of n.
#include "services/dds/request_reply.hpp"
#include "services/wire/twin_wire.hpp"
#include "tests/fuzz/cdr.hpp"
#include "tests/fuzz/fixtures.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "twin/service/query_answers.hpp"

#include "idl/queryPubSubTypes.h"

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string_view>
#include <vector>

namespace {
constexpr std::string_view kHarness = "query";
using namespace swarmtwin;

// A model a little way into a mission: two robots, a few samples, one confirmed source.
const TwinModel& Model() {
  static const TwinModel model = [] {
    TwinModel m(fuzz::Surface(), fuzz::ModelParams());
    const Surface& surface = fuzz::Surface();
    for (std::uint32_t robot = 1; robot <= 2; ++robot) {
      RobotStateRecord state;
      state.robot_id = RobotId(robot);
      state.mission_id = fuzz::kMission;
      state.seq = 1;
      state.mission_time_s = 1.0;
      state.uv_S = Uv(0.3 * robot, 0.3);
      state.p_W = surface.PointAt(state.uv_S);
      m.IngestState(state, fuzz::Now());
      for (std::uint64_t seq = 0; seq < 5; ++seq) {
        SampleRecord sample;
        sample.robot_id = RobotId(robot);
        sample.mission_id = fuzz::kMission;
        sample.seq = seq;
        sample.mission_time_s = 1.0 + static_cast<double>(seq);
        sample.uv_S = Uv(0.3 * robot, 0.1 * static_cast<double>(seq + 1));
        sample.p_W = surface.PointAt(sample.uv_S);
        sample.amplitude_mps2 = 2e-4;
        m.IngestSample(sample, fuzz::Now());
      }
    }
    SourceReportRecord report;
    report.robot_id = RobotId(1);
    report.mission_id = fuzz::kMission;
    report.confirmed = true;
    report.mission_time_s = 6.0;
    report.uv_S = Uv(0.4, 0.3);
    report.p_W = surface.PointAt(report.uv_S);
    report.peak_mps2 = 5e-4;
    report.niche_members = {RobotId(1), RobotId(2)};
    m.IngestReport(report, fuzz::Now());
    return m;
  }();
  return model;
}

// Events, alarms and commands as a twin with a lost robot and an applied pause holds them.
const OperationsMonitor& Operations() {
  static const OperationsMonitor monitor = [] {
    OperationsMonitor m;
    const MissionStatus status = Model().status();
    std::vector<RobotView> robots = Model().robots();
    for (auto& r : robots) r.lost = true;
    m.Observe({status, robots, Model().sources(), 1, "disk full"}, fuzz::Now(), 1);
    MissionCommandRecord pause;
    pause.kind = MissionCommandKind::kPause;
    pause.seq = 5;
    m.CommandHandled(pause, "fuzz", std::nullopt, {.applied = true, .message = "RUNNING -> PAUSED"}, robots, fuzz::Now(),
                     6.0, 2);
    return m;
  }();
  return monitor;
}

std::vector<msg::QueryReply> Answer(const msg::QueryRequest& request) {
  if (request.kind() == msg::QUERY_KIND_EVENTS || request.kind() == msg::QUERY_KIND_ALARMS ||
      request.kind() == msg::QUERY_KIND_COMMANDS) {
    static std::mutex mutex;
    return twin::AnswerOperations(request, mutex, Operations(), fuzz::kMission, ShardId{});
  }
  if (request.kind() != msg::QUERY_KIND_COMMAND) {
    static std::mutex mutex;
    return AnswerRead(request, mutex, Model(), twin::ServiceStatus{});
  }
  // As TwinService::AnswerCommand, without the DDS writer: the command is applied to a model.
  TwinModel model(fuzz::Surface(), fuzz::ModelParams());
  msg::MissionCommand command;
  command.mission_id(fuzz::kMission.value());
  command.command_id(request.request_id());
  command.kind(request.command());
  const CommandResult result = model.Apply(wire::FromMsg(command));
  if (!result.applied) {
    throw Error(ErrorCode::kInvalidArgument, swarmtwin::dds::QueryKindName(request.kind()) + ": " + result.message);
  }
  msg::QueryReply reply = twin::BaseReply(request);
  reply.status(twin::StatusMsg(model.status(), twin::ServiceStatus{}));
  return {reply};
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::optional<msg::QueryRequest> request;
  try {
    request = fuzz::FromCdr<msg::QueryRequestPubSubType, msg::QueryRequest>(data, size);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    fuzz::DemandReason(kHarness, "fastcdr exception", e.what());
    return 0;
  }
  if (!request) return 0;
  std::vector<msg::QueryReply> replies;
  try {
    replies = Answer(*request);
    fuzz::Demand(kHarness, !replies.empty(), "a query answered with no reply");
  } catch (const Error& e) {
    fuzz::DemandReason(kHarness, e);
    replies = {twin::ErrorReply(*request, e.code(), e.what())};
    fuzz::DemandReason(kHarness, "error reply", replies.front().error_msg().c_str());
  }
  for (std::size_t i = 0; i < replies.size(); ++i) {
    const msg::QueryReply& reply = replies[i];
    fuzz::Demand(kHarness, reply.request_id() == request->request_id() && reply.client_id() == request->client_id(),
                 "a reply that does not carry the request's ids");
    fuzz::Demand(kHarness, reply.chunk_index() == i && reply.chunk_count() == replies.size(),
                 "reply chunks not numbered 0..n-1 of n");
    if (reply.error_code() != msg::ERROR_CODE_OK) {
      fuzz::DemandReason(kHarness, "error reply", reply.error_msg().c_str());
    }
    fuzz::Demand(kHarness, fuzz::ToCdr<msg::QueryReplyPubSubType>(reply).has_value(),
                 "a reply the twin's writer could not send (over an IDL bound)");
  }
  return 0;
}
