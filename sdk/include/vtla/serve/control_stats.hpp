#pragma once
// Timing statistics of a vtla::ControlLoop run (vtla/serve/control_loop.hpp): control jitter, inference
// latency and the latency watchdog's counters, as a struct and as a short Markdown summary.
// Sim-free, no LibTorch.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla {

// Nearest-rank percentiles of a sample (all 0 for an empty one).
struct VTLA_API Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  size_t n = 0;
};
VTLA_API Percentiles percentiles(std::vector<double> values);

struct VTLA_API ControlStats {
  double rate_hz = 0;             // nominal control rate
  int64_t ticks = 0;              // control ticks executed: commands handed to the robot, held ones included
  int64_t chunks_predicted = 0;   // chunks that came back from inference (the first, predicted before tick 0, included)
  int64_t late_chunks = 0;        // chunks the queue ran dry waiting for (at least one held tick while in flight)
  int64_t held_ticks = 0;         // ticks that re-sent the last executed command because the queue was dry
  int64_t dropped_steps = 0;      // stale steps dropped: a chunk arriving d ticks after its observation loses d
  int64_t overruns = 0;           // ticks that began more than half a period after their deadline (grid re-anchored)
  std::vector<double> jitter_ms;     // per tick after the first: actual tick period - nominal period [ms]
  std::vector<double> inference_ms;  // per chunk: request (observation handed over) to chunk ready [ms]

  Percentiles jitter() const;     // of |jitter_ms|
  Percentiles inference() const;
  double seconds() const { return rate_hz > 0 ? static_cast<double>(ticks) / rate_hz : 0.0; }
  // Adds another run's counters and samples (episodes of one rollout).
  void merge(const ControlStats& other);
  // A Markdown table: ticks (and seconds), chunks, late chunks, held ticks, dropped steps, overruns,
  // |jitter| p50/p99/max, inference p50/p99/max.
  std::string summary() const;
};

}  // namespace vtla
