// Control-loop timing statistics and their Markdown summary (vtla/serve/control_stats.hpp).
#include "vtla/serve/control_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vtla {

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.n = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least q of the sample at or below it.
  auto rank = [&](double q) {
    const size_t r = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, r > 0 ? r - 1 : 0)];
  };
  p.p50 = rank(0.50);
  p.p99 = rank(0.99);
  p.max = v.back();
  return p;
}

Percentiles ControlStats::jitter() const {
  std::vector<double> a(jitter_ms.size());
  std::transform(jitter_ms.begin(), jitter_ms.end(), a.begin(), [](double x) { return std::abs(x); });
  return percentiles(std::move(a));
}

Percentiles ControlStats::inference() const { return percentiles(inference_ms); }

void ControlStats::merge(const ControlStats& o) {
  if (rate_hz == 0) rate_hz = o.rate_hz;
  ticks += o.ticks;
  chunks_predicted += o.chunks_predicted;
  late_chunks += o.late_chunks;
  held_ticks += o.held_ticks;
  dropped_steps += o.dropped_steps;
  overruns += o.overruns;
  jitter_ms.insert(jitter_ms.end(), o.jitter_ms.begin(), o.jitter_ms.end());
  inference_ms.insert(inference_ms.end(), o.inference_ms.begin(), o.inference_ms.end());
}

std::string ControlStats::summary() const {
  const Percentiles j = jitter(), inf = inference();
  char b[1024];
  std::snprintf(b, sizeof b,
                "| control loop | value |\n|---|---|\n"
                "| ticks | %lld (%.1f s at %g Hz) |\n"
                "| chunks predicted | %lld |\n"
                "| late chunks | %lld |\n"
                "| held ticks | %lld |\n"
                "| dropped stale steps | %lld |\n"
                "| overruns | %lld |\n"
                "| abs(jitter) p50 / p99 / max | %.3f / %.3f / %.3f ms |\n"
                "| inference p50 / p99 / max | %.1f / %.1f / %.1f ms |\n",
                static_cast<long long>(ticks), seconds(), rate_hz, static_cast<long long>(chunks_predicted),
                static_cast<long long>(late_chunks), static_cast<long long>(held_ticks), static_cast<long long>(dropped_steps),
                static_cast<long long>(overruns), j.p50, j.p99, j.max, inf.p50, inf.p99, inf.max);
  return b;
}

}  // namespace vtla
