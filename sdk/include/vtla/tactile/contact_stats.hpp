#pragma once
// Where, how widely and how steadily a pad is pressed (docs/tactile.md, "Contact statistics"):
// the normal-force centroid and principal axis of one pad's taxel map, and the stability of those
// over the steps of a hold. `vtla tactile stability` reports them for recorded episodes; the
// simulator's tests check its pressure patterns with them.
#include <string>
#include <vector>

#include "vtla/export.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile {

// One pad's normal-force map at one instant. Positions are in taxels: row r, column c of the
// taxel t = r * cols + c (the layout's row-major order). Only compression (fz > 0) counts.
struct VTLA_API PadPressure {
  double fz_total = 0.0;  // N
  double row = 0.0, col = 0.0;  // the fz-weighted centroid (NaN when fz_total is 0)
  int active = 0;         // taxels with fz >= the threshold given
  // The fz-weighted second moments' principal axis: its angle [deg] from the column axis (+col)
  // toward +row, in (-90, 90], and the spread along and across it [taxels, std]. A line contact
  // has major >> minor; a disk major ~ minor.
  double axis_deg = 0.0;
  double major = 0.0, minor = 0.0;
};

// The statistics of one pad's taxel forces (size rows * cols; Error naming the sizes otherwise).
VTLA_API PadPressure pad_pressure(const std::vector<Force3>& taxels, int rows, int cols, double active_threshold = 0.1);

// The steadiness of a pad over a hold: the steps whose fz_total >= min_force.
struct VTLA_API HoldStability {
  int steps = 0;               // held steps
  double row_std = 0.0, col_std = 0.0;  // centroid standard deviation [taxels]
  double row_min = 0.0, row_max = 0.0;  // centroid range [taxels]
  double max_jump = 0.0;       // largest centroid move between consecutive held steps [taxels]
  int jumps_over_1 = 0;        // consecutive held steps whose centroid moved by > 1 taxel
  int row_jumps_over_2 = 0;    // ... whose centroid row moved by > 2 rows
  int active_min = 0, active_max = 0;
  double active_mean = 0.0;
  // (active_max - active_min) / active_mean: how much the pressed area varies (0 when steady).
  double active_variation = 0.0;
  std::string summary() const;  // one line: "held 178 steps: centroid std row 2.80 col 0.31 ..."
};

VTLA_API HoldStability hold_stability(const std::vector<PadPressure>& steps, double min_force = 1.0);

}  // namespace vtla::tactile
