#pragma once
/// Pass-through endpoints for recording and replay: samples of any swarmtwin topic as the CDR
/// bytes on the wire (encapsulation header included), never decoded and re-encoded. RawType<T>
/// registers under T's own type name, key kind and size bound, so that it matches every writer
/// and reader of T of any vendor; only the instance key is computed by decoding (for a keyed
/// topic, when Fast DDS asks for it), with T's generated code.

#include "services/common/error.hpp"
#include "services/dds/check.hpp"
#include "services/dds/participant.hpp"
#include "services/dds/qos.hpp"
#include "services/dds/topic_traits.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <string>
#include <vector>

namespace swarmtwin::dds {

/// One sample's serialized form: the 4-byte encapsulation header, then the CDR body.
struct RawSample {
  std::vector<std::uint8_t> bytes;
};

/// The bytes of a sample decoded as T (e.g. a recorded message); nullopt if they do not decode.
template <typename T>
std::optional<T> DecodeRaw(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 4) return std::nullopt;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  static thread_local typename TopicTraits<T>::PubSubType type;
  T sample;
  if (!type.deserialize(&payload, &sample)) return std::nullopt;
  return sample;
}

/// The type support of RawSample under T's name (see the file comment). Thread-safe as Fast DDS
/// requires: getKey decodes into a local T.
template <typename T>
class RawType final : public TopicTraits<T>::PubSubType {
  using Base = typename TopicTraits<T>::PubSubType;
  using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

 public:
  bool serialize(void* data, Payload* payload) override {
    const auto& bytes = static_cast<RawSample*>(data)->bytes;
    if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    payload->encapsulation = bytes[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(Payload* payload, void* data) override {
    auto& bytes = static_cast<RawSample*>(data)->bytes;
    bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [size = static_cast<RawSample*>(data)->bytes.size()] {
      return static_cast<std::uint32_t>(size);
    };
  }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    auto sample = DecodeRaw<T>(static_cast<RawSample*>(data)->bytes);
    return sample && Base::getKey(&*sample, handle, force_md5);
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  // RawSample is neither T's layout nor bounded: no zero-copy loans, no data sharing of it.
  bool is_bounded() const override { return false; }
  bool is_plain() const override { return false; }
};

/// What a raw reader hands out: the bytes and the DDS metadata replay needs.
struct RawReceived {
  TopicId topic{};
  const RawSample* sample{nullptr};
  const eprosima::fastdds::dds::SampleInfo* info{nullptr};
};

/// Reads one topic's samples as bytes; `callback` runs on a middleware thread per valid sample
/// (exceptions are caught and counted). Readers in the topic's usual partitions with its usual
/// QoS (ReaderQos), so a recorder sees what the twin sees.
class RawReader final : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const RawReceived&)>;
  /// @throws swarmtwin::Error (kMiddleware) if Fast DDS refuses the topic or the reader.
  RawReader(Participant& participant, TopicId topic, Callback callback);
  ~RawReader() override;
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  TopicId topic() const { return topic_; }
  std::uint64_t callback_failures() const { return callback_failures_; }
  /// Samples the middleware reported lost (SampleLostStatus).
  std::uint64_t samples_lost() const { return samples_lost_; }
  int matched() const { return matched_; }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override;

  Participant& participant_;
  TopicId topic_;
  Callback callback_;
  eprosima::fastdds::dds::DataReader* reader_{nullptr};
  std::atomic<std::uint64_t> callback_failures_{0};
  std::atomic<std::uint64_t> samples_lost_{0};
  std::atomic<int> matched_{0};
};

/// Writes one topic's samples from bytes, in the default partition, with the topic's QoS.
/// Thread-safe (Fast DDS writers are).
class RawWriter {
 public:
  /// @throws swarmtwin::Error (kMiddleware) if Fast DDS refuses the topic or the writer.
  RawWriter(Participant& participant, TopicId topic);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  /// @throws swarmtwin::Error (kMiddleware) if Fast DDS refuses the sample (e.g. bytes that do
  /// not decode as the topic's type, for a keyed topic).
  void Write(const RawSample& sample);
  /// True when every matched reliable reader acknowledged everything written so far.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  int matched() const;
  TopicId topic() const { return topic_; }

 private:
  Participant& participant_;
  TopicId topic_;
  eprosima::fastdds::dds::DataWriter* writer_{nullptr};
};

/// The topic of that wire name ("swarmtwin/robot/state"); nullopt for a name swarmtwin does not use.
std::optional<TopicId> TopicOfName(std::string_view name);

/// RawType<T> for the type that travels on `topic`.
eprosima::fastdds::dds::TypeSupport RawTypeOf(TopicId topic);
/// The IDL name of the type on `topic`, e.g. "swarmtwin::msg::RobotState".
std::string TypeNameOf(TopicId topic);

}  // namespace swarmtwin::dds
