#pragma once
// Learning-rate schedules (docs/training.md, "Schedule"). `cosine` is openpi's CosineDecaySchedule
// (optax.warmup_cosine_decay_schedule): a linear warmup from peak / (warmup + 1) to the peak over
// `warmup_steps`, then a half cosine down to `final_lr` at `decay_steps` (counted from step 0, so
// the cosine part lasts decay_steps - warmup_steps), constant after. `constant` holds the peak
// after the same warmup.
#include <cstdint>
#include <string>

#include "vtla/export.hpp"

namespace vtla::train {

struct VTLA_API LrSchedule {
  std::string type = "cosine";  // cosine | constant
  double peak_lr = 1e-4;
  int64_t warmup_steps = 0;
  int64_t decay_steps = 0;      // cosine: the step the decay ends at (>= warmup_steps)
  double final_lr = 0.0;

  double at(int64_t step) const;  // the rate for optimiser step `step` (0-based)
};

}  // namespace vtla::train
