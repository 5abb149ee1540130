// Pad pressure statistics (contact_stats.hpp): weighted moments of the normal-force map, and their
// steadiness over held steps.
#include "vtla/tactile/contact_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vtla/core/error.hpp"

namespace vtla::tactile {

PadPressure pad_pressure(const std::vector<Force3>& taxels, int rows, int cols, double active_threshold) {
  if (rows <= 0 || cols <= 0 || taxels.size() != static_cast<size_t>(rows) * static_cast<size_t>(cols))
    throw Error("pad_pressure", "taxel map has " + std::to_string(taxels.size()) + " taxels, the grid " +
                                    std::to_string(rows) + "x" + std::to_string(cols) + " needs " +
                                    std::to_string(static_cast<long long>(rows) * cols));
  PadPressure p;
  double sr = 0, sc = 0;
  for (int t = 0; t < rows * cols; ++t) {
    const double f = taxels[static_cast<size_t>(t)].fz;
    if (!std::isfinite(f)) throw Error("pad_pressure", "taxel " + std::to_string(t) + " has a non-finite fz");
    if (f >= active_threshold && f > 0) ++p.active;
    if (f <= 0) continue;
    p.fz_total += f;
    sr += f * (t / cols);
    sc += f * (t % cols);
  }
  if (!(p.fz_total > 0)) {
    p.row = p.col = std::nan("");
    return p;
  }
  p.row = sr / p.fz_total;
  p.col = sc / p.fz_total;
  double crr = 0, ccc = 0, crc = 0;
  for (int t = 0; t < rows * cols; ++t) {
    const double f = taxels[static_cast<size_t>(t)].fz;
    if (f <= 0) continue;
    const double dr = t / cols - p.row, dc = t % cols - p.col;
    crr += f * dr * dr;
    ccc += f * dc * dc;
    crc += f * dr * dc;
  }
  crr /= p.fz_total, ccc /= p.fz_total, crc /= p.fz_total;
  // Eigen-decomposition of [[ccc, crc], [crc, crr]] in (col, row) coordinates.
  const double mean = 0.5 * (ccc + crr), diff = 0.5 * (ccc - crr), rad = std::sqrt(diff * diff + crc * crc);
  p.major = std::sqrt(std::max(0.0, mean + rad));
  p.minor = std::sqrt(std::max(0.0, mean - rad));
  double deg = 0.5 * std::atan2(2 * crc, ccc - crr) * 180.0 / M_PI;
  if (deg <= -90.0) deg += 180.0;
  p.axis_deg = deg;
  return p;
}

HoldStability hold_stability(const std::vector<PadPressure>& steps, double min_force) {
  HoldStability h;
  double sr = 0, sr2 = 0, sc = 0, sc2 = 0, sa = 0;
  const PadPressure* prev = nullptr;
  for (const PadPressure& p : steps) {
    const bool held = p.fz_total >= min_force && std::isfinite(p.row);
    if (!held) {
      prev = nullptr;
      continue;
    }
    if (h.steps == 0) h.row_min = h.row_max = p.row, h.active_min = h.active_max = p.active;
    ++h.steps;
    sr += p.row, sr2 += p.row * p.row, sc += p.col, sc2 += p.col * p.col, sa += p.active;
    h.row_min = std::min(h.row_min, p.row), h.row_max = std::max(h.row_max, p.row);
    h.active_min = std::min(h.active_min, p.active), h.active_max = std::max(h.active_max, p.active);
    if (prev) {
      const double jump = std::hypot(p.row - prev->row, p.col - prev->col);
      h.max_jump = std::max(h.max_jump, jump);
      if (jump > 1.0) ++h.jumps_over_1;
      if (std::abs(p.row - prev->row) > 2.0) ++h.row_jumps_over_2;
    }
    prev = &p;
  }
  if (h.steps == 0) return h;
  const double n = h.steps;
  h.row_std = std::sqrt(std::max(0.0, sr2 / n - (sr / n) * (sr / n)));
  h.col_std = std::sqrt(std::max(0.0, sc2 / n - (sc / n) * (sc / n)));
  h.active_mean = sa / n;
  h.active_variation = h.active_mean > 0 ? (h.active_max - h.active_min) / h.active_mean : 0.0;
  return h;
}

std::string HoldStability::summary() const {
  char buf[320];
  std::snprintf(buf, sizeof(buf),
                "held %d steps: centroid std row %.2f col %.2f taxels (rows %.1f..%.1f), max step %.2f taxels, "
                "%d steps > 1 taxel, %d steps > 2 rows, active taxels %d..%d (mean %.1f, variation %.0f%%)",
                steps, row_std, col_std, row_min, row_max, max_jump, jumps_over_1, row_jumps_over_2, active_min,
                active_max, active_mean, 100 * active_variation);
  return buf;
}

}  // namespace vtla::tactile
