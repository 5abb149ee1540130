#pragma once
// Normalisation statistics of an episode dataset: per-dimension mean, std (population, ddof = 0),
// min and max of the state and of the actions, over every time step of every episode.
// Stored as safetensors (docs/data.md, "Normalisation statistics"): F32 tensors `state.mean`,
// `state.std`, `state.min`, `state.max`, `actions.mean`, ... each [D]; metadata
// {"format": "vtla-norm-stats", "version": "1", "count": "<time steps>"}.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla {

struct VTLA_API DimStats {
  std::vector<float> mean, std, min, max;  // each [D]
  size_t dims() const noexcept { return mean.size(); }
};

struct VTLA_API NormStats {
  DimStats state;
  DimStats actions;
  int64_t count = 0;  // time steps the statistics were computed over

  // Atomic write (via write_safetensors); load() checks the format tag, dtypes and that the four
  // vectors of each group have the same length, naming the file on error.
  void save(const std::string& path) const;
  static NormStats load(const std::string& path);
};

// Accumulates statistics row by row in double precision (Welford for mean/variance).
class VTLA_API StatsAccumulator {
 public:
  explicit StatsAccumulator(size_t dims);
  void add(const float* row);  // `dims` values
  int64_t count() const noexcept { return n_; }
  DimStats finish() const;     // an Error when nothing was added

 private:
  size_t dims_;
  int64_t n_ = 0;
  std::vector<double> mean_, m2_, min_, max_;
};

}  // namespace vtla
