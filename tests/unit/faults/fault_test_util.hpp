#pragma once
// Shared pieces of the fault-injection tests: a fresh folder per test, the number of kills per
// writer (50, or $VTLA_FAULTS_KILLS for a longer campaign), whole-file reads and the check that a
// campaign found nothing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "kill_campaign.hpp"

namespace vtla::test {

inline int kills_per_writer() {
  const char* n = std::getenv("VTLA_FAULTS_KILLS");
  return n && std::atoi(n) > 0 ? std::atoi(n) : 50;
}

inline std::optional<std::string> read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class FaultDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("vtla_faults_") + info->test_suite_name() + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// Runs the campaign, records it for the report and fails on any corrupted or lost target, on too
// few kills inside a write (a campaign whose kills all miss tests nothing) and on a failed next write.
inline CampaignResult expect_atomic(const WriterUnderTest& w, uint64_t seed) {
  const int kills = kills_per_writer();
  const CampaignResult r = run_kill_campaign(w, kills, seed);
  record(r);
  EXPECT_EQ(r.kills, kills) << w.name;
  EXPECT_EQ(r.corrupted, 0) << w.name;
  EXPECT_EQ(r.lost, 0) << w.name;
  EXPECT_EQ(r.old_intact + r.new_complete, r.kills) << w.name;
  EXPECT_GE(r.in_flight, kills / 3) << w.name << ": too few kills landed inside a write (one write takes " << r.write_ms << " ms)";
  EXPECT_TRUE(r.final_write_ok) << w.name << ": the write after the kills did not succeed";
  return r;
}

}  // namespace vtla::test
