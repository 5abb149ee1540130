#include "vtla/nn/attention.hpp"

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

namespace vtla::nn {

torch::Tensor attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                        const torch::Tensor& mask, double scale) {
  if (q.dim() != 4 || k.dim() != 4 || v.dim() != 4)
    throw Error("attention", "q, k, v must be [B,H,N,D]; got " + shape_string(shape_of(q)) + ", " +
                                 shape_string(shape_of(k)) + ", " + shape_string(shape_of(v)));
  const int64_t B = q.size(0), H = q.size(1), Nq = q.size(2), D = q.size(3);
  const int64_t Hkv = k.size(1), Nk = k.size(2);
  if (Hkv == 0 || H % Hkv != 0 || k.size(3) != D || v.sizes() != k.sizes() || k.size(0) != B)
    throw Error("attention", "incompatible q " + shape_string(shape_of(q)) + " and k/v " + shape_string(shape_of(k)) +
                                 "/" + shape_string(shape_of(v)));
  const int64_t G = H / Hkv;
  // [B,Hkv,G,Nq,D] x [B,Hkv,1,D,Nk] -> [B,Hkv,G,Nq,Nk]
  torch::Tensor qf = q.to(torch::kFloat32).reshape({B, Hkv, G, Nq, D});
  torch::Tensor kf = k.to(torch::kFloat32).unsqueeze(2);
  torch::Tensor scores = torch::matmul(qf, kf.transpose(-1, -2)) * scale;
  if (mask.defined()) {
    torch::Tensor m = mask.dim() == 3 ? mask.unsqueeze(1) : mask;  // [B,1|H,Nq,Nk]
    if (m.size(-2) != Nq || m.size(-1) != Nk)
      throw Error("attention", "mask " + shape_string(shape_of(mask)) + " does not match " + std::to_string(Nq) +
                                   " queries x " + std::to_string(Nk) + " keys");
    m = m.size(1) == 1 ? m.unsqueeze(1) : m.reshape({B, Hkv, G, Nq, Nk});  // [B,1|Hkv,1|G,Nq,Nk]
    scores = scores.masked_fill(m.logical_not(), -1e30);
    torch::Tensor probs = torch::softmax(scores, -1);
    // Rows with no visible key: softmax of all -1e30 is uniform; make them exactly zero instead.
    probs = probs * m.any(-1, /*keepdim=*/true).to(probs.scalar_type());
    torch::Tensor out = torch::matmul(probs, v.to(torch::kFloat32).unsqueeze(2));
    return out.reshape({B, H, Nq, D}).to(q.scalar_type());
  }
  torch::Tensor probs = torch::softmax(scores, -1);
  torch::Tensor out = torch::matmul(probs, v.to(torch::kFloat32).unsqueeze(2));
  return out.reshape({B, H, Nq, D}).to(q.scalar_type());
}

torch::Tensor block_mask(const torch::Tensor& q_cum, const torch::Tensor& q_valid, const torch::Tensor& k_cum,
                         const torch::Tensor& k_valid) {
  torch::Tensor qc = q_cum.dim() == 1 ? q_cum.unsqueeze(0) : q_cum;  // [1|B,Nq]
  torch::Tensor kc = k_cum.dim() == 1 ? k_cum.unsqueeze(0) : k_cum;  // [1|B,Nk]
  torch::Tensor visible = kc.unsqueeze(1) <= qc.unsqueeze(2);        // [1|B,Nq,Nk]
  return visible.logical_and(q_valid.unsqueeze(2)).logical_and(k_valid.unsqueeze(1));
}

torch::Tensor prefix_mask(const torch::Tensor& valid, const torch::Tensor& ar) {
  torch::Tensor cum = torch::cumsum(ar.to(torch::kLong), 0);
  return block_mask(cum, valid, cum, valid);
}

torch::Tensor positions_from_valid(const torch::Tensor& valid) {
  return torch::cumsum(valid.to(torch::kLong), 1) - 1;
}

torch::Tensor rope(const torch::Tensor& x, const torch::Tensor& positions, double max_wavelength) {
  const int64_t D = x.size(-1);
  if (D % 2 != 0) throw Error("rope", "head dim must be even, got " + std::to_string(D));
  const int64_t half = D / 2;
  torch::Tensor exponents = torch::arange(half, torch::TensorOptions().dtype(torch::kFloat32).device(x.device())) * (2.0 / D);
  torch::Tensor timescale = torch::pow(max_wavelength, exponents);                        // [D/2]
  torch::Tensor radians = positions.to(torch::kFloat32).unsqueeze(-1) / timescale;        // [B,N,D/2]
  radians = radians.unsqueeze(1);                                                         // [B,1,N,D/2]
  torch::Tensor sin = torch::sin(radians), cos = torch::cos(radians);
  torch::Tensor xf = x.to(torch::kFloat32);
  torch::Tensor x1 = xf.narrow(-1, 0, half), x2 = xf.narrow(-1, half, half);
  return torch::cat({x1 * cos - x2 * sin, x2 * cos + x1 * sin}, -1).to(x.scalar_type());
}

}  // namespace vtla::nn
