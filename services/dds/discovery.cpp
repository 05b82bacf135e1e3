#include "services/dds/discovery.hpp"

#include "services/common/error.hpp"

#include <cstdlib>

namespace swarmtwin::dds {

std::optional<std::string> DiscoveryProfileName() {
  const char* env = std::getenv("SWARMTWIN_DISCOVERY");
  if (env == nullptr) return std::nullopt;
  const std::string value(env);
  if (value.empty() || value == "simple") return std::nullopt;
  if (value == "ds") return std::string("swarmtwin_ds_client");
  return value;
}

std::string ResolveParticipantProfile(const std::string& requested, bool secure) {
  const auto discovery = DiscoveryProfileName();
  if (!discovery || requested != "swarmtwin_participant") return requested;
  if (secure) {
    throw Error(ErrorCode::kInvalidArgument,
                "SWARMTWIN_DISCOVERY=" + std::string(std::getenv("SWARMTWIN_DISCOVERY")) +
                    ": Fast DDS 2.9.1 has no secure Discovery Server (it came in 2.10); with DDS "
                    "Security use simple discovery (SWARMTWIN_DISCOVERY unset or \"simple\")");
  }
  return *discovery;
}

}  // namespace swarmtwin::dds
