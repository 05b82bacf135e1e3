#pragma once
/// Where the tests find the project's executables and configuration (compile definitions set by
/// swarmtwin_add_isolated_test in tests/CMakeLists.txt).

#include <string>

namespace swarmtwin::test {

inline const std::string kBinaryDir = SWARMTWIN_BINARY_DIR;
inline const std::string kSourceDir = SWARMTWIN_SOURCE_DIR;
inline const std::string kTwinExecutable = kBinaryDir + "/twin/service/swarmtwin-twin";
inline const std::string kSimExecutable = kBinaryDir + "/services/sim/swarmtwin-sim";

/// config/scenarios/<name>.json
inline std::string ScenarioPath(const std::string& name) {
  return kSourceDir + "/config/scenarios/" + name + ".json";
}

}  // namespace swarmtwin::test
