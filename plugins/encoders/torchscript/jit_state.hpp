#pragma once
// The TorchScript module's parameters and buffers, registered in a torch::nn::Module under their
// dotted jit names ("layer1.0.conv1.weight" -> submodules layer1 / 0 / conv1, parameter weight).
// The registered tensors ARE the jit module's (same TensorImpl): an optimiser step or an in-place
// load_state_dict is what the jit module computes with. On the meta device (counting only) empty
// meta tensors of the same shapes are registered instead.
#include <torch/nn/module.h>
#include <torch/script.h>

namespace vtla::torchscript {

// Moves the jit module's floating tensors to `options`' device and dtype in place (set_data, so
// their identity is kept); integer buffers (num_batches_tracked) keep their dtype.
void move_floating_state(torch::jit::Module& jit, const torch::TensorOptions& options);

// Registers jit's parameters (requires_grad as saved) and buffers under `root`. A tensor reachable
// under two names (tied weights) is registered once, under its first name.
void register_jit_state(torch::nn::Module& root, const torch::jit::Module& jit, const torch::TensorOptions& options);

}  // namespace vtla::torchscript
