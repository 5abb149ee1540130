#pragma once
// The optimiser a recipe asks for (docs/training.md, "Optimiser"): parameters split into a
// weight-decay group and a no-decay group by name, frozen prefixes taken out (no gradient, no
// optimiser state), AdamW (decoupled decay) or Adam (L2), the learning rate set per step, and
// global-norm gradient clipping. LibTorch's AdamWOptions default to betas (0.9, 0.999) and
// weight decay 1e-2: every value here comes from the recipe.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <torch/optim/optimizer.h>
#include <torch/types.h>

#include "vtla/export.hpp"
#include "vtla/train/recipe.hpp"

namespace vtla::train {

using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

struct VTLA_API ParamGroups {
  NamedTensors decay;     // weight decay applies
  NamedTensors no_decay;  // a name contains one of the recipe's no_decay fragments
  NamedTensors frozen;    // under a `freeze` prefix: requires_grad is switched off
  std::vector<torch::Tensor> trainable() const;  // decay then no_decay
};

// Splits `params` (Policy::named_parameters(false)) by the recipe. A `freeze` prefix that matches
// no parameter is an Error listing the top-level prefixes there are.
VTLA_API ParamGroups group_parameters(const NamedTensors& params, const TrainRecipe& recipe);

// AdamW / Adam over the two groups (the no-decay group with weight decay 0) at rate `lr`.
VTLA_API std::unique_ptr<torch::optim::Optimizer> make_optimizer(const ParamGroups& groups, const OptimizerSpec& spec,
                                                                 double lr);
VTLA_API void set_learning_rate(torch::optim::Optimizer& optimizer, double lr);

// Scales the gradients so that their global L2 norm is at most max_norm (max_norm <= 0: no
// clipping) and returns the norm before clipping (NaN when a gradient is not finite).
VTLA_API double clip_grad_norm(const std::vector<torch::Tensor>& params, double max_norm);

}  // namespace vtla::train
