#pragma once
// Test helpers for DDS Security: a fresh mission PKI per test, made by scripts/make-pki.

#include "tests/support/paths.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace swarmtwin::test {

/// Runs scripts/make-pki into dir (which must not exist yet) with extra arguments.
inline void MakePki(const std::string& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{kSourceDir + "/scripts/make-pki", dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto [code, output] = RunCommand(argv, std::chrono::seconds(120));
  ASSERT_EQ(code, 0) << output;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace swarmtwin::test
