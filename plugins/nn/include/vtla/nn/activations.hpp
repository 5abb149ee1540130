#pragma once
// Activations by the names the architectures use.
#include <string>

#include <torch/types.h>

namespace vtla::nn {

torch::Tensor gelu_tanh(const torch::Tensor& x);   // SigLIP, Gemma GeGLU
torch::Tensor gelu(const torch::Tensor& x);        // exact erf GELU (torchvision ViT)
torch::Tensor quick_gelu(const torch::Tensor& x);  // CLIP: x * sigmoid(1.702 x)
torch::Tensor mish(const torch::Tensor& x);        // Diffusion Policy
torch::Tensor silu(const torch::Tensor& x);        // swish (pi0 action-time MLP)

// By name: gelu_tanh | gelu | quick_gelu | mish | silu | relu; an unknown name is an Error.
torch::Tensor activate(const std::string& name, const torch::Tensor& x);

}  // namespace vtla::nn
