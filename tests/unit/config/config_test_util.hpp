#pragma once
// Helpers shared by the config tests: fixture paths and "this throws vtla::Error with exactly
// this message" assertions.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "error_of.hpp"
#include "vtla/core/error.hpp"

namespace vtla::test {

inline std::string fixture(const std::string& rel) { return std::string(VTLA_FIXTURES_DIR) + "/config/" + rel; }

}  // namespace vtla::test
