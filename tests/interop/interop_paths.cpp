#include "tests/interop/interop_paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace swarmtwin::interop {

nlohmann::json ParseLine(const std::string& line, const std::string& command_line) {
  try {
    return nlohmann::json::parse(line);
  } catch (const nlohmann::json::parse_error& e) {
    ADD_FAILURE() << command_line << " printed a line that is not JSON (" << e.what()
                  << "): " << line.substr(0, 200);
    return nlohmann::json::object();
  }
}

std::vector<nlohmann::json> SamplesOf(const std::vector<nlohmann::json>& lines) {
  std::vector<nlohmann::json> out;
  for (const auto& line : lines) {
    if (line.contains("sample")) out.push_back(line.at("sample"));
  }
  return out;
}

std::vector<nlohmann::json> SortedBy(std::vector<nlohmann::json> samples, const char* identity) {
  std::stable_sort(samples.begin(), samples.end(), [&](const auto& a, const auto& b) {
    return a.value(identity, nlohmann::json()) < b.value(identity, nlohmann::json());
  });
  return samples;
}

}  // namespace swarmtwin::interop
