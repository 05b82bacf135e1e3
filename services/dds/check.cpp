#include "services/dds/check.hpp"

namespace swarmtwin::dds {

using eprosima::fastrtps::types::ReturnCode_t;

std::string ReturnCodeName(const ReturnCode_t& code) {
  switch (code()) {
    case ReturnCode_t::RETCODE_OK: return "RETCODE_OK";
    case ReturnCode_t::RETCODE_ERROR: return "RETCODE_ERROR";
    case ReturnCode_t::RETCODE_UNSUPPORTED: return "RETCODE_UNSUPPORTED";
    case ReturnCode_t::RETCODE_BAD_PARAMETER: return "RETCODE_BAD_PARAMETER";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET: return "RETCODE_PRECONDITION_NOT_MET";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES: return "RETCODE_OUT_OF_RESOURCES";
    case ReturnCode_t::RETCODE_NOT_ENABLED: return "RETCODE_NOT_ENABLED";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY: return "RETCODE_IMMUTABLE_POLICY";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY: return "RETCODE_INCONSISTENT_POLICY";
    case ReturnCode_t::RETCODE_ALREADY_DELETED: return "RETCODE_ALREADY_DELETED";
    case ReturnCode_t::RETCODE_TIMEOUT: return "RETCODE_TIMEOUT";
    case ReturnCode_t::RETCODE_NO_DATA: return "RETCODE_NO_DATA";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION: return "RETCODE_ILLEGAL_OPERATION";
    default: return "RETCODE_" + std::to_string(code());
  }
}

void CheckDds(const ReturnCode_t& code, std::string_view operation) {
  if (code != ReturnCode_t::RETCODE_OK) {
    throw Error(ErrorCode::kMiddleware, std::string(operation) + " failed: " + ReturnCodeName(code));
  }
}

}  // namespace swarmtwin::dds
