#include "vtla/nn/activations.hpp"

#include <torch/torch.h>

#include "vtla/core/error.hpp"

namespace vtla::nn {

torch::Tensor gelu_tanh(const torch::Tensor& x) { return torch::gelu(x, "tanh"); }
torch::Tensor gelu(const torch::Tensor& x) { return torch::gelu(x); }
torch::Tensor quick_gelu(const torch::Tensor& x) { return x * torch::sigmoid(1.702 * x); }
torch::Tensor mish(const torch::Tensor& x) { return x * torch::tanh(torch::softplus(x)); }
torch::Tensor silu(const torch::Tensor& x) { return torch::silu(x); }

torch::Tensor activate(const std::string& name, const torch::Tensor& x) {
  if (name == "gelu_tanh") return nn::gelu_tanh(x);
  if (name == "gelu") return nn::gelu(x);
  if (name == "quick_gelu") return nn::quick_gelu(x);
  if (name == "mish") return nn::mish(x);
  if (name == "silu") return nn::silu(x);
  if (name == "relu") return torch::relu(x);
  throw Error("activation", "unknown activation '" + name + "' (gelu_tanh, gelu, quick_gelu, mish, silu, relu)");
}

}  // namespace vtla::nn
