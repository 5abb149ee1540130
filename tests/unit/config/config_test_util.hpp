#pragma once
// Helpers shared by the config tests: fixture paths and "this throws vtla::Error with exactly
// this message" assertions.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "vtla/core/error.hpp"

namespace vtla::test {

inline std::string fixture(const std::string& rel) { return std::string(VTLA_FIXTURES_DIR) + "/config/" + rel; }

// The message of the vtla::Error that `fn` throws; fails the test when it throws nothing.
inline std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a vtla::Error, nothing was thrown";
  return "";
}

}  // namespace vtla::test
