#include "vtla/nn/attention_plan.hpp"

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

namespace vtla::nn {

RopeTable RopeTable::make(const torch::Tensor& positions, int64_t head_dim, double max_wavelength,
                          torch::Device device) {
  if (head_dim % 2 != 0) throw Error("rope", "head dim must be even, got " + std::to_string(head_dim));
  const int64_t half = head_dim / 2;
  torch::Tensor exponents =
      torch::arange(half, torch::TensorOptions().dtype(torch::kFloat32).device(device)) * (2.0 / head_dim);
  torch::Tensor timescale = torch::pow(max_wavelength, exponents);                       // [D/2]
  torch::Tensor radians = positions.to(torch::kFloat32).unsqueeze(-1) / timescale;       // [B,N,D/2]
  radians = radians.unsqueeze(1);                                                        // [B,1,N,D/2]
  return {torch::sin(radians), torch::cos(radians)};
}

torch::Tensor RopeTable::apply(const torch::Tensor& x) const {
  const int64_t half = x.size(-1) / 2;
  if (x.size(-1) != 2 * sin.size(-1))
    throw Error("rope", "head dim " + std::to_string(x.size(-1)) + " does not match the table's " +
                            std::to_string(2 * sin.size(-1)));
  torch::Tensor xf = x.to(torch::kFloat32);
  torch::Tensor x1 = xf.narrow(-1, 0, half), x2 = xf.narrow(-1, half, half);
  return torch::cat({x1 * cos - x2 * sin, x2 * cos + x1 * sin}, -1).to(x.scalar_type());
}

AttentionMask AttentionMask::make(const torch::Tensor& mask) {
  if (!mask.defined() || (mask.dim() != 3 && !(mask.dim() == 4 && mask.size(1) == 1)))
    throw Error("attention", "a prepared mask must be [B,Nq,Nk] or [B,1,Nq,Nk], got " +
                                 (mask.defined() ? shape_string(shape_of(mask)) : std::string("undefined")));
  torch::Tensor m = (mask.dim() == 3 ? mask.unsqueeze(1) : mask).unsqueeze(1).to(torch::kBool);  // [B,1,1,Nq,Nk]
  AttentionMask out;
  out.hidden = m.logical_not();
  out.any_visible = m.any(-1, /*keepdim=*/true).to(torch::kFloat32);
  out.every_query_sees_a_key = out.any_visible.numel() == 0 || out.any_visible.min().item<float>() > 0.0f;
  out.queries = m.size(-2);
  out.keys = m.size(-1);
  return out;
}

}  // namespace vtla::nn
