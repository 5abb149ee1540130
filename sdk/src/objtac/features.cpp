// Pooled tactile features of one touch (a contiguous run of loaded samples), for the linear probe.
// Every feature is a ratio or a logarithm, so the press force a trial happened to use matters less
// than how the object answered it.
#include <cmath>

#include "vtla/core/error.hpp"
#include "vtla/objtac/probe.hpp"

namespace vtla {

const std::vector<std::string>& touch_feature_names() {
  static const std::vector<std::string> kNames = {
      "log_mean_fz",       // force level
      "cv_fz",             // std / mean of the total normal force
      "max_over_mean_fz",
      "shear_ratio",       // mean |total shear| / mean total fz (friction while sliding)
      "max_shear_ratio",
      "contact_area",      // fraction of taxels loaded above 0.05 N
      "spatial_cv",        // std / mean of loaded taxels' fz, averaged over samples
      "peak_share",        // largest taxel's share of the total fz
      "taxel_change",      // sum over taxels of |delta fz| between samples / total fz
      "shear_change",      // |delta total shear| / mean fz
      "fz_roughness",      // |second difference of total fz| / mean fz
      "loading_rate",      // max rise of total fz per sample / max fz
      "log_rise_samples",  // log(1 + samples from touch onset to 80 % of max fz)
  };
  return kNames;
}

std::vector<std::vector<double>> touch_features(const TactileStream& s, double threshold_n, int min_samples) {
  const FloatArray& f = s.forces;
  if (f.shape.size() != 3 || f.shape[2] != 3) throw Error("touch_features", "forces must be [N, n_taxels, 3], got " + shape_string(f.shape));
  const int64_t N = f.shape[0], T = f.shape[1];
  std::vector<double> fz(static_cast<size_t>(N), 0.0), sh(static_cast<size_t>(N), 0.0);
  for (int64_t i = 0; i < N; ++i) {
    double sx = 0, sy = 0, sz = 0;
    for (int64_t t = 0; t < T; ++t) {
      const float* p = f.row(i) + 3 * t;
      sx += p[0], sy += p[1], sz += p[2];
    }
    fz[static_cast<size_t>(i)] = sz;
    sh[static_cast<size_t>(i)] = std::hypot(sx, sy);
  }
  std::vector<std::vector<double>> out;
  int64_t i = 0;
  while (i < N) {
    if (fz[static_cast<size_t>(i)] <= threshold_n) {
      ++i;
      continue;
    }
    int64_t j = i;
    while (j < N && fz[static_cast<size_t>(j)] > threshold_n) ++j;
    if (j - i >= min_samples) {
      const double n = static_cast<double>(j - i);
      double mean = 0, mx = 0, msh = 0, mxsh = 0, area = 0, scv = 0, peak = 0, dtax = 0, dsh = 0, d2 = 0, rate = 0;
      for (int64_t k = i; k < j; ++k) mean += fz[static_cast<size_t>(k)] / n, mx = std::max(mx, fz[static_cast<size_t>(k)]);
      double var = 0;
      for (int64_t k = i; k < j; ++k) {
        const double z = fz[static_cast<size_t>(k)], sk = sh[static_cast<size_t>(k)];
        var += (z - mean) * (z - mean) / n;
        msh += sk / n;
        mxsh = std::max(mxsh, sk);
        int loaded = 0;
        double lm = 0, lv = 0, tmax = 0;
        for (int64_t t = 0; t < T; ++t) {
          const double v = f.row(k)[3 * t + 2];
          tmax = std::max(tmax, v);
          if (v > 0.05) ++loaded, lm += v;
        }
        if (loaded > 0) {
          lm /= loaded;
          for (int64_t t = 0; t < T; ++t) {
            const double v = f.row(k)[3 * t + 2];
            if (v > 0.05) lv += (v - lm) * (v - lm) / loaded;
          }
          scv += std::sqrt(lv) / lm / n;
        }
        area += static_cast<double>(loaded) / static_cast<double>(T) / n;
        peak += (z > 0 ? tmax / z : 0.0) / n;
        if (k > i) {
          double d = 0;
          for (int64_t t = 0; t < T; ++t) d += std::abs(f.row(k)[3 * t + 2] - f.row(k - 1)[3 * t + 2]);
          dtax += d / std::max(z, 1e-6) / (n - 1);
          dsh += std::abs(sk - sh[static_cast<size_t>(k - 1)]) / (n - 1);
          rate = std::max(rate, z - fz[static_cast<size_t>(k - 1)]);
        }
        if (k > i + 1) d2 += std::abs(z - 2 * fz[static_cast<size_t>(k - 1)] + fz[static_cast<size_t>(k - 2)]) / (n - 2);
      }
      int64_t rise = 0;
      while (i + rise < j && fz[static_cast<size_t>(i + rise)] < 0.8 * mx) ++rise;
      out.push_back({std::log(mean), std::sqrt(var) / mean, mx / mean, msh / mean, mxsh / mean, area, scv, peak, dtax,
                     dsh / mean, d2 / mean, rate / mx, std::log1p(static_cast<double>(rise))});
    }
    i = j;
  }
  return out;
}

}  // namespace vtla
