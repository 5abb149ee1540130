#pragma once
// An exponential moving average of the trainable weights (docs/training.md, "EMA"): after each
// optimiser step, shadow = d * shadow + (1 - d) * weight, with d fixed (openpi: 0.99) or warmed up
// as Diffusion Policy's EMAModel does, d_t = min(decay, 1 - (1 + t)^-power). A checkpoint's policy
// weights are the shadow; the raw weights are kept beside them for resuming.
#include <cstdint>
#include <string>

#include <torch/types.h>

#include "vtla/core/tensor_map.hpp"
#include "vtla/export.hpp"
#include "vtla/train/optimizer.hpp"
#include "vtla/train/recipe.hpp"

namespace vtla::train {

class VTLA_API Ema {
 public:
  // Shadows start as copies of `params` (the weights before the first step).
  Ema(const NamedTensors& params, const EmaSpec& spec);
  double decay_at(int64_t step) const;  // the d used by update(step)
  // After optimiser step `step` (0-based): blends the current weights into the shadows.
  void update(int64_t step);
  // name -> shadow tensor (for saving, or loading into a policy for evaluation).
  TensorMap shadows() const;
  // Restores shadows saved by shadows() (resume); Error naming a missing or mis-shaped tensor.
  void load(const TensorMap& shadows);

 private:
  NamedTensors params_;
  std::vector<torch::Tensor> shadow_;
  EmaSpec spec_;
};

}  // namespace vtla::train
