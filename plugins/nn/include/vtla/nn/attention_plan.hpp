#pragma once
// What repeated attention passes over one token layout can compute once: the RoPE sin/cos of the
// positions and the mask in the form attention() applies it. The prefix transformer reuses them in
// every layer, the flow-matching expert at every flow step. Results are identical to rope() and
// attention() with the plain positions and mask (the same operations, only done once).
#include <torch/types.h>

namespace vtla::nn {

// RoPE tables of positions [B,N] for head dim D: sin/cos [B,1,N,D/2] in float32.
struct RopeTable {
  torch::Tensor sin, cos;
  static RopeTable make(const torch::Tensor& positions, int64_t head_dim, double max_wavelength,
                        torch::Device device);
  // x [B,H,N,D] rotated by the table (half-split), in x's dtype: rope(x, positions, max_wavelength).
  torch::Tensor apply(const torch::Tensor& x) const;
};

// A bool mask [B,Nq,Nk] or [B,1,Nq,Nk] (true = may attend), prepared for attention().
struct AttentionMask {
  torch::Tensor hidden;       // bool [B,1,1,Nq,Nk]: true where the score is masked out
  torch::Tensor any_visible;  // float32 [B,1,1,Nq,1]: 0 for a query that sees no key
  bool every_query_sees_a_key = true;  // then any_visible is all ones and is not applied
  int64_t queries = 0, keys = 0;
  static AttentionMask make(const torch::Tensor& mask);
};

// attention(q, k, v, mask, scale) with a prepared mask.
torch::Tensor attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                        const AttentionMask& mask, double scale);

}  // namespace vtla::nn
