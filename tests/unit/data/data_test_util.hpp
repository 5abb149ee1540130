#pragma once
// Shared helpers for the data tests: a fresh temp folder per test and random arrays.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>

#include "vtla/data/arrays.hpp"

namespace vtla::test {

// A fresh folder under the system temp dir, removed when the fixture ends.
class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("vtla_data_") + info->test_suite_name() + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

inline FloatArray random_floats(std::vector<int64_t> shape, std::mt19937& rng) {
  FloatArray a(std::move(shape));
  std::normal_distribution<float> d(0.f, 1.f);
  for (float& x : a.data) x = d(rng);
  return a;
}

inline ByteArray random_bytes(std::vector<int64_t> shape, std::mt19937& rng) {
  ByteArray a(std::move(shape));
  for (uint8_t& x : a.data) x = static_cast<uint8_t>(rng() & 0xff);
  return a;
}

}  // namespace vtla::test
