// The pad sensor model: range/resolution checks, quantisation with saturation, seeded noise.
#include <cmath>
#include <limits>
#include <sstream>

#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile {

namespace {

const char* axis_name(int axis) { return axis == 0 ? "fx" : axis == 1 ? "fy" : "fz"; }

// Units of a value that must be a whole number of units (range bounds): nearest integer, and
// whether it really was whole (to 1e-6 unit, so 12.7 / 0.1 = 126.99999999999999 counts).
bool whole_units(double newtons, double resolution, long long& units) {
  double u = newtons / resolution;
  units = std::llround(u);
  return std::fabs(u - static_cast<double>(units)) < 1e-6;
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

double SensorSpec::min(int axis) const { return axis == 0 ? fx_min : axis == 1 ? fy_min : fz_min; }
double SensorSpec::max(int axis) const { return axis == 0 ? fx_max : axis == 1 ? fy_max : fz_max; }

void SensorSpec::validate(const std::string& where) const {
  if (!(resolution > 0) || !std::isfinite(resolution))
    throw Error(where, "resolution must be a positive number of newtons per unit, got " + num(resolution));
  if (!(noise_std >= 0) || !std::isfinite(noise_std))
    throw Error(where, "noise_std must be >= 0 N, got " + num(noise_std));
  for (int a = 0; a < 3; ++a) {
    const std::string range = std::string(axis_name(a)) + "_range";
    if (!std::isfinite(min(a)) || !std::isfinite(max(a)) || !(min(a) < max(a)))
      throw Error(where, range + " [" + num(min(a)) + ", " + num(max(a)) + "] must be finite with min < max");
    long long u = 0;
    if (!whole_units(min(a), resolution, u) || !whole_units(max(a), resolution, u))
      throw Error(where, range + " [" + num(min(a)) + ", " + num(max(a)) + "] is not a whole number of " +
                             num(resolution) + " N units");
  }
}

int32_t quantise(const SensorSpec& spec, int axis, double newtons) {
  if (!std::isfinite(newtons))
    throw Error("sensor", std::string(axis_name(axis)) + " is not finite (" + num(newtons) + ")");
  long long lo = 0, hi = 0;
  whole_units(spec.min(axis), spec.resolution, lo);
  whole_units(spec.max(axis), spec.resolution, hi);
  double u = newtons / spec.resolution;
  // Saturate first (also keeps huge forces away from integer overflow), then round half away from
  // zero; the nudge of 1e-9 unit turns a tie that binary arithmetic put just below .5 back into a tie.
  if (u <= static_cast<double>(lo)) return static_cast<int32_t>(lo);
  if (u >= static_cast<double>(hi)) return static_cast<int32_t>(hi);
  long long q = std::llround(u + std::copysign(1e-9, u));
  if (q < lo) q = lo;
  if (q > hi) q = hi;
  return static_cast<int32_t>(q);
}

SensorModel::SensorModel(SensorSpec spec, uint64_t seed) : spec_(std::move(spec)), rng_(seed) { spec_.validate(); }

RawTaxel SensorModel::quantise(const Force3& f) const {
  return {tactile::quantise(spec_, 0, f.fx), tactile::quantise(spec_, 1, f.fy), tactile::quantise(spec_, 2, f.fz)};
}

Force3 SensorModel::dequantise(const RawTaxel& r) const {
  return {r.fx * spec_.resolution, r.fy * spec_.resolution, r.fz * spec_.resolution};
}

// Box-Muller on mt19937_64 output: the same numbers for a given seed with any standard library
// (std::normal_distribution's algorithm is implementation-defined).
double SensorModel::gaussian() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  constexpr double two_pi = 6.283185307179586476925286766559;
  // u1 in (0, 1], u2 in [0, 1): 53-bit uniforms from the top bits.
  double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
  double u2 = static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0);
  double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(two_pi * u2);
  have_spare_ = true;
  return r * std::cos(two_pi * u2);
}

RawTaxel SensorModel::read(const Force3& f) {
  if (spec_.noise_std <= 0) return quantise(f);
  // Finiteness is checked before noise so the error shows the caller's value.
  if (!std::isfinite(f.fx) || !std::isfinite(f.fy) || !std::isfinite(f.fz)) return quantise(f);
  Force3 noisy{f.fx + spec_.noise_std * gaussian(), f.fy + spec_.noise_std * gaussian(), f.fz + spec_.noise_std * gaussian()};
  return quantise(noisy);
}

TactileFrame SensorModel::measure(const TactileFrame& forces) {
  TactileFrame out;
  out.pads.resize(forces.pads.size());
  for (size_t p = 0; p < forces.pads.size(); ++p) {
    out.pads[p].reserve(forces.pads[p].size());
    for (size_t t = 0; t < forces.pads[p].size(); ++t) {
      try {
        out.pads[p].push_back(dequantise(read(forces.pads[p][t])));
      } catch (const Error& e) {
        throw Error("pad " + std::to_string(p) + " taxel " + std::to_string(t), e.message());
      }
    }
  }
  return out;
}

}  // namespace vtla::tactile
