#pragma once
// Checks shared by the fuzz harnesses. A harness feeds one input to one component; everything the
// component may do with bad input is to reject it with a reason (a swarmtwin::Error, a rejection
// record, an error reply). Anything else — a crash, a sanitizer report, an exception of another
// type, a rejection without a reason, a broken invariant — aborts here, so that libFuzzer (or the
// corpus replay) reports it with the input that caused it.

#include "services/common/error.hpp"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

namespace swarmtwin::fuzz {

/// Prints what broke and aborts (libFuzzer then saves the input as a crash artifact).
[[noreturn]] inline void Broken(std::string_view harness, std::string_view what) {
  std::fprintf(stderr, "fuzz %.*s: %.*s\n", static_cast<int>(harness.size()), harness.data(),
               static_cast<int>(what.size()), what.data());
  std::abort();
}

/// True if text holds at least one letter: a reason, not an empty or blank message.
inline bool NamesSomething(std::string_view text) {
  for (const char c : text) {
    if (std::isalpha(static_cast<unsigned char>(c))) return true;
  }
  return false;
}

/// A rejection's message must say what was wrong.
inline void DemandReason(std::string_view harness, std::string_view kind, std::string_view message) {
  if (!NamesSomething(message)) {
    Broken(harness, std::string(kind) + " without a reason: \"" + std::string(message) + "\"");
  }
}

/// A swarmtwin::Error from rejecting bad input: a reason, and a code that is not kOk.
inline void DemandReason(std::string_view harness, const Error& error) {
  if (error.code() == ErrorCode::kOk) Broken(harness, std::string("Error with code kOk: ") + error.what());
  DemandReason(harness, "swarmtwin::Error", error.what());
}

/// For the invariants a harness checks after the component accepted an input.
inline void Demand(std::string_view harness, bool condition, std::string_view what) {
  if (!condition) Broken(harness, what);
}

}  // namespace swarmtwin::fuzz
