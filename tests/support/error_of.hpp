#pragma once
// error_of(f): runs f, expects it to throw vtla::Error, and returns the message so a test can
// assert on its content; a test fails when nothing (or something else) is thrown.
#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "vtla/core/error.hpp"

namespace vtla::test {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const vtla::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected vtla::Error, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected vtla::Error, nothing was thrown";
  return {};
}

}  // namespace vtla::test
