#pragma once
/// One check for every Fast DDS call: a failure throws swarmtwin::Error (kMiddleware) naming the
/// operation that failed and the vendor's return code.

#include "services/common/error.hpp"

#include <fastrtps/types/TypesBase.h>

#include <string>
#include <string_view>

namespace swarmtwin::dds {

std::string ReturnCodeName(const eprosima::fastrtps::types::ReturnCode_t& code);

/// Throws unless code is RETCODE_OK.
void CheckDds(const eprosima::fastrtps::types::ReturnCode_t& code, std::string_view operation);

/// Throws if entity is nullptr (Fast DDS's create_* report failure that way).
template <typename T>
T* CheckCreated(T* entity, std::string_view operation) {
  if (entity == nullptr) {
    throw Error(ErrorCode::kMiddleware, std::string(operation) + " failed (returned nullptr)");
  }
  return entity;
}

}  // namespace swarmtwin::dds
