// Taxel grids, the pressure models' names, and the Gaussian kernel that spreads a contact's point
// force over the taxels (the ContactPoints model, and Geometry's fallback). Weights are
// normalised, so the grid's total is the contact force exactly.
#include <cmath>
#include <limits>

#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::sim {

const char* pressure_model_name(PressureModel model) {
  return model == PressureModel::Geometry ? "geometry" : "contact_points";
}

PressureModel parse_pressure_model(const std::string& text) {
  if (text == "geometry") return PressureModel::Geometry;
  if (text == "contact_points") return PressureModel::ContactPoints;
  throw Error("pressure model", "'" + text + "' is not one of geometry, contact_points");
}

TaxelGrid TaxelGrid::from_pad(const tactile::PadGeometry& pad, double sigma_in_pitch, PressureModel model) {
  TaxelGrid g;
  g.rows = pad.rows;
  g.cols = pad.cols;
  g.pitch = pad.pitch_mm * 1e-3;
  g.sigma = sigma_in_pitch * g.pitch;
  g.layer = pad.layer_mm * 1e-3;
  g.model = model;
  g.validate("pad '" + pad.name + "'");
  return g;
}

void TaxelGrid::validate(const std::string& where) const {
  if (rows <= 0 || cols <= 0)
    throw Error(where, "taxel grid must have rows, cols > 0 (got " + std::to_string(rows) + "x" + std::to_string(cols) + ")");
  if (!(pitch > 0.0) || !std::isfinite(pitch)) throw Error(where, "taxel pitch must be a positive number of metres");
  if (!(sigma >= 0.0) || !std::isfinite(sigma)) throw Error(where, "taxel kernel sigma must be >= 0 (0 = one pitch)");
  if (!(layer > 0.0) || !std::isfinite(layer)) throw Error(where, "taxel skin layer must be a positive number of metres");
  if (samples < 1 || samples > 16) throw Error(where, "taxel ray samples per side must be 1..16 (got " + std::to_string(samples) + ")");
}

std::array<double, 2> TaxelGrid::position(int taxel) const {
  int r = taxel / cols, c = taxel % cols;
  return {(c - 0.5 * (cols - 1)) * pitch, (r - 0.5 * (rows - 1)) * pitch};
}

void spread_force(const TaxelGrid& grid, double x, double y, const tactile::Force3& force,
                  std::vector<tactile::Force3>& taxels) {
  const int n = grid.taxels();
  if (static_cast<int>(taxels.size()) != n)
    throw Error("spread_force", "taxel vector has " + std::to_string(taxels.size()) + " entries, grid has " + std::to_string(n));
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(force.fx) || !std::isfinite(force.fy) || !std::isfinite(force.fz))
    throw Error("spread_force", "non-finite contact position or force");
  const double sigma = grid.sigma > 0.0 ? grid.sigma : grid.pitch;
  const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
  // Squared distances; subtracting the smallest before exp() keeps the nearest taxel's weight at 1,
  // so a point far off the grid cannot underflow every weight to zero.
  std::vector<double> w(n);
  double dmin = std::numeric_limits<double>::infinity();
  for (int t = 0; t < n; ++t) {
    auto p = grid.position(t);
    w[t] = (p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y);
    dmin = std::min(dmin, w[t]);
  }
  double sum = 0.0;
  for (int t = 0; t < n; ++t) sum += (w[t] = std::exp(-(w[t] - dmin) * inv2s2));
  for (int t = 0; t < n; ++t) {
    double k = w[t] / sum;
    taxels[t].fx += k * force.fx;
    taxels[t].fy += k * force.fy;
    taxels[t].fz += k * force.fz;
  }
}

}  // namespace vtla::sim
