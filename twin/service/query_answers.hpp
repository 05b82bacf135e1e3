#pragma once
/// The twin's answers to the read-only query kinds (everything but COMMAND), as wire replies.
/// Each answer locks `mutex` (the model's) only while it reads the model. Thread-safe as the model
/// lock makes it; the twin calls it from its query thread.

#include "services/common/error.hpp"
#include "services/dds/topic_traits.hpp"
#include "twin/model/twin_model.hpp"
#include "twin/service/status_wire.hpp"

#include <mutex>
#include <string>
#include <vector>

namespace swarmtwin::twin {

/// A reply to `request` with no payload yet (chunk 0 of 1, error_code 0).
msg::QueryReply BaseReply(const msg::QueryRequest& request);
/// A reply carrying only `code` and `message` (cut to the wire bound; the start names the problem).
msg::QueryReply ErrorReply(const msg::QueryRequest& request, ErrorCode code, const std::string& message);

/// The replies to a read-only query, in chunk order.
/// @throws swarmtwin::Error (kInvalidArgument) naming the query kind and the offending field for
/// a request that cannot be answered (point outside the surface, k out of range, unknown kind).
std::vector<msg::QueryReply> AnswerRead(const msg::QueryRequest& request, std::mutex& mutex,
                                        const TwinModel& model, const ServiceStatus& service);

/// The replies to EVENTS (the kept events after since_seq, MAX_EVENTS_PER_REPLY per chunk) and
/// ALARMS (the listed alarms) and COMMANDS (the latest commands' progress, newest first, or the one
/// of command_id: kNotFound if it is not kept), read from `monitor` under `mutex`.
/// @throws swarmtwin::Error (kInternal) for any other kind (a bug of the caller).
std::vector<msg::QueryReply> AnswerOperations(const msg::QueryRequest& request, std::mutex& mutex,
                                              const OperationsMonitor& monitor, MissionId mission, ShardId shard);

}  // namespace swarmtwin::twin
