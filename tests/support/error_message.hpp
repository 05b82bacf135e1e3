#pragma once
/// Test helper: runs fn and returns the message of the swarmtwin::Error it throws, checking the
/// error's code; the test fails if fn does not throw one.

#include "services/common/error.hpp"

#include <gtest/gtest.h>

#include <string>

namespace swarmtwin::test {

template <typename Fn>
std::string ErrorMessage(Fn&& fn, ErrorCode expected = ErrorCode::kInvalidArgument) {
  try {
    fn();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), expected);
    return e.what();
  }
  ADD_FAILURE() << "expected a swarmtwin::Error";
  return "";
}

}  // namespace swarmtwin::test
