// Metrics on hand-made trajectories whose values are known in closed form (docs/tasks.md, "Metrics").
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vtla/eval/metrics.hpp"

namespace vtla::eval {
namespace {

constexpr double kDt = 1.0 / 30.0;

TEST(Metrics, ConstantAccelerationIsPerfectlySmooth) {
  // p(t) = 0.5 a t^2 along a diagonal: the second difference is exactly a every step.
  std::vector<std::array<double, 3>> p;
  for (int t = 0; t < 50; ++t) {
    const double s = 0.5 * 2.0 * (t * kDt) * (t * kDt);
    p.push_back({s, -s, 0.5 * s});
  }
  EXPECT_NEAR(eef_smoothness(p, kDt), 0.0, 1e-9);
}

TEST(Metrics, ZigZagHasKnownAccelerationVariability) {
  // x alternates 0, d, 0, d, ...: a_t = -2d/dt^2, +2d/dt^2, ... (mean 0 over an even count), so
  // the RMS deviation is 2d/dt^2 = 2 * 0.001 * 900 = 1.8 m/s^2.
  std::vector<std::array<double, 3>> p;
  for (int t = 0; t < 6; ++t) p.push_back({(t % 2) * 0.001, 0.0, 0.0});
  EXPECT_NEAR(eef_smoothness(p, kDt), 1.8, 1e-9);
  // One spike in an otherwise still trajectory: a = (d, -2d, d)/dt^2 on three of the T-2 steps.
  std::vector<std::array<double, 3>> q(7, {0.0, 0.0, 0.0});
  q[3] = {0.0, 0.0, 0.001};
  const double a = 0.001 / (kDt * kDt);
  const double mean = 0.0;  // d - 2d + d = 0
  const double rms = std::sqrt((a * a + 4 * a * a + a * a - 5 * mean * mean) / 5.0);
  EXPECT_NEAR(eef_smoothness(q, kDt), rms, 1e-9);
  EXPECT_EQ(eef_smoothness({{0, 0, 0}, {1, 1, 1}}, kDt), 0.0);  // fewer than 3 positions
}

TEST(Metrics, GripperSmoothnessIsMeanAbsoluteChange) {
  EXPECT_NEAR(gripper_smoothness({0.0, 0.01, 0.01, 0.03}), (0.01 + 0.0 + 0.02) / 3.0, 1e-15);
  EXPECT_NEAR(gripper_smoothness({0.085, 0.0, 0.085}), 0.085, 1e-15);
  EXPECT_EQ(gripper_smoothness({0.04}), 0.0);
}

TEST(Metrics, TrajectoryMetricsAndMaxWidth) {
  Trajectory t;
  t.eef_pos = {{0, 0, 0}, {0.001, 0, 0}, {0, 0, 0}, {0.001, 0, 0}};
  t.gripper_action = {0.085, 0.04, 0.04, 0.085};
  t.gripper_width = {0.08, 0.06, 0.083, 0.05};
  EpisodeMetrics m;
  fill_trajectory_metrics(t, m);
  EXPECT_NEAR(m.eef_smoothness, 1.8, 1e-9);
  EXPECT_NEAR(m.gripper_smoothness, 0.09 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(m.max_gripper_width, 0.083);
  EXPECT_NEAR(m.max_gripper_closure, 0.083 - 0.05, 1e-15);  // closing travel from the widest so far
}

TEST(Metrics, MaxClosureIsTheLargestClosingTravel) {
  EXPECT_NEAR(max_closure({0.085, 0.06, 0.055, 0.085, 0.07}), 0.03, 1e-15);  // grasp, release, light re-grasp
  EXPECT_NEAR(max_closure({0.02, 0.085, 0.07}), 0.015, 1e-15);  // opening first does not count as closing
  EXPECT_EQ(max_closure({0.01, 0.02, 0.085}), 0.0);              // never closes
  EXPECT_EQ(max_closure({}), 0.0);
}

TEST(Metrics, MeanAndConfidenceInterval) {
  const MeanCi c = mean_ci({1, 0, 1, 0});
  EXPECT_EQ(c.n, 4);
  EXPECT_DOUBLE_EQ(c.mean, 0.5);
  EXPECT_NEAR(c.half_width, 1.96 * std::sqrt(1.0 / 3.0) / 2.0, 1e-12);
  EXPECT_EQ(mean_ci({3.0}).half_width, 0.0);
  const MeanCi ones = mean_ci(std::vector<double>(9, 1.0));  // a constant sample has no spread
  EXPECT_EQ(ones.mean, 1.0);
  EXPECT_EQ(ones.half_width, 0.0);
  EXPECT_EQ(mean_ci({}).n, 0);
}

TEST(Metrics, CsvAndSummary) {
  std::vector<EpisodeMetrics> rows(3);
  rows[0] = {0, "can", true, 300, 0.5, 0.002, 0.085, ""};
  rows[1] = {1, "gum_tin", false, 1500, 0.7, 0.003, 0.085, "timeout after 1500 steps"};
  rows[2] = {2, "can", true, 340, 0.6, 0.001, 0.08, ""};
  const std::string csv = metrics_csv(rows);
  std::istringstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "episode,object,success,completion_steps,eef_smoothness,gripper_smoothness,max_gripper_width,failure,retries,max_gripper_closure");
  EXPECT_EQ(first, "0,can,1,300,0.5,0.002,0.085,,0,0");
  EXPECT_NE(csv.find("1,gum_tin,0,1500,0.7,0.003,0.085,timeout after 1500 steps,0,0"), std::string::npos);
  const std::string md = summary_markdown(rows, "t");
  EXPECT_NE(md.find("| can | 2 | 100 ± 0 | 320 ± 39.2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| gum_tin | 1 | 0 ± 0 | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **all** | 3 |"), std::string::npos) << md;
}

TEST(Metrics, AtomicWrite) {
  const auto dir = std::filesystem::temp_directory_path() / ("vtla_eval_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "x.csv").string();
  write_text_atomic(path, "a,b\n");
  write_text_atomic(path, "c,d\n");
  std::ifstream f(path);
  std::string s((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(s, "c,d\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);  // no temp file left
  EXPECT_ANY_THROW(write_text_atomic((dir / "no" / "such" / "x").string(), "x"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vtla::eval
