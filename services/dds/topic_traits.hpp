#pragma once
/// Each generated type travels on exactly one topic: the traits map the type to its topic.

#include "services/dds/qos.hpp"

#include "query.h"
#include "queryPubSubTypes.h"
#include "robot.h"
#include "robotPubSubTypes.h"
#include "twin.h"
#include "twinPubSubTypes.h"

namespace swarmtwin::dds {

template <typename T>
struct TopicTraits;

#define SWARMTWIN_TOPIC_TRAITS(Type, Id)                 \
  template <>                                            \
  struct TopicTraits<::swarmtwin::msg::Type> {           \
    using PubSubType = ::swarmtwin::msg::Type##PubSubType; \
    static constexpr TopicId kTopic = TopicId::Id;       \
  }

SWARMTWIN_TOPIC_TRAITS(RobotState, kRobotState);
SWARMTWIN_TOPIC_TRAITS(VibrationSampleBatch, kSamples);
SWARMTWIN_TOPIC_TRAITS(SourceReport, kSourceReport);
SWARMTWIN_TOPIC_TRAITS(NicheMessage, kNiche);
SWARMTWIN_TOPIC_TRAITS(ConfirmedSource, kConfirmedSource);
SWARMTWIN_TOPIC_TRAITS(MissionStatus, kStatus);
SWARMTWIN_TOPIC_TRAITS(CoverageTile, kCoverageTile);
SWARMTWIN_TOPIC_TRAITS(MissionCommand, kCommand);
SWARMTWIN_TOPIC_TRAITS(QueryRequest, kQueryRequest);
SWARMTWIN_TOPIC_TRAITS(QueryReply, kQueryReply);
SWARMTWIN_TOPIC_TRAITS(MissionEvent, kEvent);
SWARMTWIN_TOPIC_TRAITS(AlarmList, kAlarms);
SWARMTWIN_TOPIC_TRAITS(CommandProgress, kCommandProgress);

#undef SWARMTWIN_TOPIC_TRAITS

}  // namespace swarmtwin::dds
