// Warmup + cosine / constant learning rates (lr_schedule.hpp).
#include "vtla/train/lr_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace vtla::train {

double LrSchedule::at(int64_t step) const {
  step = std::max<int64_t>(step, 0);
  if (step < warmup_steps) {
    const double init = peak_lr / static_cast<double>(warmup_steps + 1);
    return init + (peak_lr - init) * static_cast<double>(step) / static_cast<double>(warmup_steps);
  }
  if (type == "constant") return peak_lr;
  const int64_t span = decay_steps - warmup_steps;
  if (span <= 0 || step >= decay_steps) return step >= decay_steps ? final_lr : peak_lr;
  const double progress = static_cast<double>(step - warmup_steps) / static_cast<double>(span);
  return final_lr + (peak_lr - final_lr) * 0.5 * (1.0 + std::cos(M_PI * progress));
}

}  // namespace vtla::train
