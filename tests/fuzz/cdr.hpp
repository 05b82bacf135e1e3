#pragma once
// Raw CDR bytes <-> generated IDL types, exactly as Fast DDS's readers and writers do it: through
// the type's PubSubType (encapsulation header, then the XCDR1 body).
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

namespace swarmtwin::fuzz {

/// Deserializes bytes (encapsulation + body) into a T. nullopt: the type refused them (what a
/// DDS reader drops). @throws eprosima::fastcdr::exception::Exception as the generated code does.
template <typename PubSubType, typename T>
std::optional<T> FromCdr(const std::uint8_t* data, std::size_t size) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  T value;
  if (!type.deserialize(&payload, &value)) return std::nullopt;
  return value;
}

/// Serializes value as a DDS writer would. nullopt: the type refused (e.g. a sequence over its
/// bound: fastcdr throws BadParamException, which Fast DDS reports as a failed write).
template <typename PubSubType, typename T>
std::optional<std::vector<std::uint8_t>> ToCdr(const T& value) {
  PubSubType type;
  const std::uint32_t size = type.getSerializedSizeProvider(const_cast<T*>(&value))();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  try {
    if (!type.serialize(const_cast<T*>(&value), &payload)) return std::nullopt;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return std::nullopt;
  }
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace swarmtwin::fuzz
