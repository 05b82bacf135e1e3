#ifndef SWARMTWIN_CLIENTS_CYCLONE_TOPICS_H
#define SWARMTWIN_CLIENTS_CYCLONE_TOPICS_H
/// swarmtwin's topics as Cyclone DDS sees them: name, idlc type descriptor and the QoS of
/// idl/README.md's table, plus creation of the participant and of readers and writers with that QoS.
/// Every creation is checked (check.h): on failure the program exits naming the call.

#include "clients/cyclone/json.h"
#include "clients/cyclone/wire_fill.h"

#include <dds/dds.h>

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/// One row of idl/README.md's QoS table. Every topic is RELIABLE.
typedef struct TopicQos {
  bool transient_local;        ///< else VOLATILE
  bool keep_all;               ///< else KEEP_LAST depth
  int32_t depth;               ///< KEEP_LAST depth, or the KEEP_ALL bound, per instance
  int32_t max_instances;       ///< keyed topics 4096, keyless 1
  int32_t liveliness_lease_s;  ///< writer's AUTOMATIC liveliness lease; 0 = infinite
} TopicQos;

typedef void (*ToJsonFunction)(Json* json, const char* key, const void* sample);

typedef struct TopicSpec {
  const char* name;  ///< on the wire, e.g. "swarmtwin/robot/state"
  const dds_topic_descriptor_t* descriptor;
  size_t sample_size;
  TopicQos qos;
  ToJsonFunction to_json;
  FillFunction fill;
} TopicSpec;

enum { kTopicCount = 10 };
extern const TopicSpec kTopics[kTopicCount];

/// The topic called name ("swarmtwin/robot/state"), also accepted without the "swarmtwin/" prefix
/// ("robot/state"); NULL if there is none.
const TopicSpec* FindTopic(const char* name);

/// Points CYCLONEDDS_URI at profile_file if it is not NULL, else at the default profile
/// (config/dds/cyclonedds-loopback.xml) if CYCLONEDDS_URI is not set. Fails with kExitNotFound
/// if the file does not exist. Call before any other dds_* call.
void SelectProfile(const char* profile_file);

/// SWARMTWIN_DOMAIN_ID, default 0; fails with kExitInvalidArgument unless an integer in [0, 232].
dds_domainid_t DomainId(void);

/// A participant on DomainId().
dds_entity_t CreateParticipant(void);

/// The QoS of spec's writers (reader == false) or readers, with data representation XCDR1 (the
/// writers': see SetWriterDataRepresentation). Caller deletes it with dds_delete_qos.
dds_qos_t* CreateTopicQos(const TopicSpec* spec, bool reader);

/// The data representation the writers created from now on offer; default XCDR1, the wire
/// contract. Only to reproduce an integrator's mistake (robot --xcdr2): Fast DDS 2.9 reads XCDR1
/// only, so such a writer never matches the twin, which counts it (dds_incompatible_writers).
void SetWriterDataRepresentation(dds_data_representation_id_t representation);

dds_entity_t CreateTopic(dds_entity_t participant, const TopicSpec* spec);
dds_entity_t CreateWriter(dds_entity_t participant, const TopicSpec* spec);
/// The same, the writer in `publisher` (a publisher of `participant`, e.g. one with a partition).
dds_entity_t CreateWriterIn(dds_entity_t participant, dds_entity_t publisher, const TopicSpec* spec);
dds_entity_t CreateReader(dds_entity_t participant, const TopicSpec* spec);

/// Seconds to a DDS duration; fails with kExitInvalidArgument if seconds is negative or too large.
dds_duration_t SecondsToDuration(double seconds, const char* what);

/// Waits until writer (or reader) has matched at least n remote endpoints, or until deadline.
/// Returns whether it did.
bool WaitForWriterMatch(dds_entity_t writer, uint32_t n, dds_time_t deadline);
bool WaitForReaderMatch(dds_entity_t reader, uint32_t n, dds_time_t deadline);

/// Called for every valid sample taken; sample is only valid during the call.
typedef void (*SampleFunction)(const TopicSpec* spec, const void* sample, void* context);

/// Takes every sample available on reader now and calls on_sample for each one with valid data.
/// Returns how many valid samples it passed on.
uint32_t TakeEach(dds_entity_t reader, const TopicSpec* spec, SampleFunction on_sample,
                  void* context);

#endif
