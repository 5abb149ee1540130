#include "vtla/nn/attention.hpp"

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"
#include "vtla/nn/attention_plan.hpp"

namespace vtla::nn {

namespace {
// Checks q [B,H,Nq,D] against k/v [B,Hkv,Nk,D]; returns the query heads per key head.
int64_t query_groups(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v) {
  if (q.dim() != 4 || k.dim() != 4 || v.dim() != 4)
    throw Error("attention", "q, k, v must be [B,H,N,D]; got " + shape_string(shape_of(q)) + ", " +
                                 shape_string(shape_of(k)) + ", " + shape_string(shape_of(v)));
  const int64_t H = q.size(1), Hkv = k.size(1);
  if (Hkv == 0 || H % Hkv != 0 || k.size(3) != q.size(3) || v.sizes() != k.sizes() || k.size(0) != q.size(0))
    throw Error("attention", "incompatible q " + shape_string(shape_of(q)) + " and k/v " + shape_string(shape_of(k)) +
                                 "/" + shape_string(shape_of(v)));
  return H / Hkv;
}

// Scaled scores [B,Hkv,G,Nq,Nk] in float32. The G query heads that share a key head are folded into
// the rows of one matmul per key head, [G*Nq,D] x [D,Nk]: no broadcast copy of K per query head,
// and one GEMM of G*Nq rows instead of G small ones (pi0's multi-query attention has G = 8).
torch::Tensor scores_of(const torch::Tensor& q, const torch::Tensor& k, int64_t G, double scale) {
  const int64_t B = q.size(0), Hkv = k.size(1), Nq = q.size(2), D = q.size(3), Nk = k.size(2);
  torch::Tensor qf = q.to(torch::kFloat32).contiguous().view({B, Hkv, G * Nq, D});
  torch::Tensor s = torch::matmul(qf, k.to(torch::kFloat32).transpose(-1, -2));  // [B,Hkv,G*Nq,Nk]
  return s.view({B, Hkv, G, Nq, Nk}).mul_(scale);
}

// probs [B,Hkv,G,Nq,Nk] x v [B,Hkv,Nk,D] -> [B,H,Nq,D], folded the same way.
torch::Tensor weighted(const torch::Tensor& probs, const torch::Tensor& q, const torch::Tensor& v) {
  const int64_t B = probs.size(0), Hkv = probs.size(1), G = probs.size(2), Nq = probs.size(3), Nk = probs.size(4);
  torch::Tensor out = torch::matmul(probs.contiguous().view({B, Hkv, G * Nq, Nk}), v.to(torch::kFloat32));
  return out.view({q.size(0), q.size(1), q.size(2), q.size(3)}).to(q.scalar_type());
}
}  // namespace

torch::Tensor attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                        const AttentionMask& mask, double scale) {
  const int64_t G = query_groups(q, k, v);
  if (mask.queries != q.size(2) || mask.keys != k.size(2))
    throw Error("attention", "mask of " + std::to_string(mask.queries) + " queries x " + std::to_string(mask.keys) +
                                 " keys does not match " + std::to_string(q.size(2)) + " queries x " +
                                 std::to_string(k.size(2)) + " keys");
  torch::Tensor probs = torch::softmax(scores_of(q, k, G, scale).masked_fill_(mask.hidden, -1e30), -1);
  // Rows with no visible key: softmax of all -1e30 is uniform; make them exactly zero instead.
  if (!mask.every_query_sees_a_key) probs = probs * mask.any_visible;  // not in place: softmax's backward reads probs
  return weighted(probs, q, v);
}

torch::Tensor attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                        const torch::Tensor& mask, double scale) {
  const int64_t G = query_groups(q, k, v);
  if (!mask.defined()) return weighted(torch::softmax(scores_of(q, k, G, scale), -1), q, v);
  const int64_t Nq = q.size(2), Nk = k.size(2);
  if (mask.size(-2) != Nq || mask.size(-1) != Nk)
    throw Error("attention", "mask " + shape_string(shape_of(mask)) + " does not match " + std::to_string(Nq) +
                                 " queries x " + std::to_string(Nk) + " keys");
  if (mask.dim() == 3 || mask.size(1) == 1) return attention(q, k, v, AttentionMask::make(mask), scale);
  // A mask per query head [B,H,Nq,Nk].
  torch::Tensor m = mask.reshape({q.size(0), k.size(1), G, Nq, Nk});
  torch::Tensor probs = torch::softmax(scores_of(q, k, G, scale).masked_fill_(m.logical_not(), -1e30), -1);
  probs = probs * m.any(-1, /*keepdim=*/true).to(probs.scalar_type());
  return weighted(probs, q, v);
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
  return RopeTable::make(positions, x.size(-1), max_wavelength, x.device()).apply(x);
}

}  // namespace vtla::nn
