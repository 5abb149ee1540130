// Pad pressure statistics (contact_stats.hpp) on hand-made maps: centroid, principal axis and
// spread of a line, a disk and an empty pad; hold steadiness (std, jumps, pressed-area variation).
#include <gtest/gtest.h>

#include <cmath>

#include "vtla/core/error.hpp"
#include "vtla/tactile/contact_stats.hpp"

namespace vtla::tactile {
namespace {

std::vector<Force3> empty_map(int rows, int cols) { return std::vector<Force3>(static_cast<size_t>(rows * cols)); }

TEST(ContactStats, LineAlongTheRows) {
  auto m = empty_map(9, 6);
  for (int r = 1; r <= 7; ++r) m[static_cast<size_t>(r * 6 + 2)].fz = 1.0;  // column 2, rows 1..7
  const PadPressure p = pad_pressure(m, 9, 6, 0.1);
  EXPECT_DOUBLE_EQ(p.fz_total, 7.0);
  EXPECT_DOUBLE_EQ(p.row, 4.0);
  EXPECT_DOUBLE_EQ(p.col, 2.0);
  EXPECT_EQ(p.active, 7);
  EXPECT_NEAR(std::abs(p.axis_deg), 90.0, 1e-9);  // along +row
  EXPECT_NEAR(p.major, 2.0, 1e-12);                // std of 1..7
  EXPECT_NEAR(p.minor, 0.0, 1e-12);
}

TEST(ContactStats, DiagonalAndDisk) {
  auto m = empty_map(5, 5);
  for (int i = 0; i < 5; ++i) m[static_cast<size_t>(i * 5 + i)].fz = 2.0;  // the main diagonal
  PadPressure p = pad_pressure(m, 5, 5);
  EXPECT_NEAR(p.axis_deg, 45.0, 1e-9);
  m = empty_map(5, 5);
  for (int t : {7, 11, 12, 13, 17}) m[static_cast<size_t>(t)].fz = 1.0;  // a plus: isotropic
  p = pad_pressure(m, 5, 5);
  EXPECT_DOUBLE_EQ(p.row, 2.0);
  EXPECT_DOUBLE_EQ(p.col, 2.0);
  EXPECT_NEAR(p.major, p.minor, 1e-12);
  // Tension (negative fz) is not pressure; below the threshold does not count as pressed.
  m[0].fz = -5.0;
  m[1].fz = 0.05;
  p = pad_pressure(m, 5, 5, 0.1);
  EXPECT_EQ(p.active, 5);
  EXPECT_NEAR(p.fz_total, 5.05, 1e-12);
}

TEST(ContactStats, EmptyPadAndBadInput) {
  const PadPressure p = pad_pressure(empty_map(3, 3), 3, 3);
  EXPECT_EQ(p.fz_total, 0.0);
  EXPECT_TRUE(std::isnan(p.row));
  EXPECT_THROW(pad_pressure(empty_map(3, 3), 3, 4), Error);
  auto m = empty_map(2, 2);
  m[3].fz = std::nan("");
  EXPECT_THROW(pad_pressure(m, 2, 2), Error);
}

TEST(ContactStats, HoldStability) {
  std::vector<PadPressure> steps;
  auto at = [](double row, double col, int active, double fz) {
    PadPressure p;
    p.row = row, p.col = col, p.active = active, p.fz_total = fz;
    return p;
  };
  steps.push_back(at(4, 2, 10, 0.2));  // not pressed yet: ignored
  steps.push_back(at(4, 2, 10, 3.0));
  steps.push_back(at(4.5, 2, 12, 3.0));
  steps.push_back(at(7.5, 2, 8, 3.0));  // a jump of 3 rows
  steps.push_back(at(7.5, 2, 10, 3.0));
  const HoldStability h = hold_stability(steps, 1.0);
  EXPECT_EQ(h.steps, 4);
  EXPECT_DOUBLE_EQ(h.row_min, 4.0);
  EXPECT_DOUBLE_EQ(h.row_max, 7.5);
  EXPECT_DOUBLE_EQ(h.max_jump, 3.0);
  EXPECT_EQ(h.jumps_over_1, 1);
  EXPECT_EQ(h.row_jumps_over_2, 1);
  EXPECT_EQ(h.active_min, 8);
  EXPECT_EQ(h.active_max, 12);
  EXPECT_DOUBLE_EQ(h.active_mean, 10.0);
  EXPECT_DOUBLE_EQ(h.active_variation, 0.4);
  const double mean = (4 + 4.5 + 7.5 + 7.5) / 4.0;
  const double var = ((4 - mean) * (4 - mean) + (4.5 - mean) * (4.5 - mean) + 2 * (7.5 - mean) * (7.5 - mean)) / 4.0;
  EXPECT_NEAR(h.row_std, std::sqrt(var), 1e-12);
  EXPECT_NEAR(h.col_std, 0.0, 1e-12);
  EXPECT_NE(h.summary().find("held 4 steps"), std::string::npos) << h.summary();
  EXPECT_EQ(hold_stability({}, 1.0).steps, 0);
}

}  // namespace
}  // namespace vtla::tactile
