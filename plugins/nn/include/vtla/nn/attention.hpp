#pragma once
// Attention written out (LibTorch 1.13 has no scaled_dot_product_attention): kept as one function
// so a newer LibTorch's fused kernel can replace it in one place. Also pi0's causal-block masks
// and RoPE, which the prefix transformer and the flow-matching expert share.
#include <torch/types.h>

namespace vtla::nn {

// q [B,H,Nq,D], k/v [B,Hkv,Nk,D] with H % Hkv == 0 (multi-query / grouped: K/V are broadcast over
// the H/Hkv query heads without copying). mask: bool, true = may attend, [B,Nq,Nk] or
// [B,1,Nq,Nk] or undefined (all visible). Scores and softmax in float32; a query whose keys are
// all masked gets zeros, never NaN. Returns [B,H,Nq,D] in q's dtype.
torch::Tensor attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v,
                        const torch::Tensor& mask, double scale);

// pi0's rule: key k is visible to query q iff cum_ar[k] <= cum_ar[q] and both are valid.
//   q_cum [Nq] or [B,Nq] (int), q_valid [B,Nq] (bool); k_cum, k_valid likewise. Returns [B,Nq,Nk].
torch::Tensor block_mask(const torch::Tensor& q_cum, const torch::Tensor& q_valid, const torch::Tensor& k_cum,
                         const torch::Tensor& k_valid);
// The same over one sequence: valid [B,N], ar [N] -> [B,N,N].
torch::Tensor prefix_mask(const torch::Tensor& valid, const torch::Tensor& ar);

// Positions = cumsum(valid) - 1 along dim 1 ([B,N] int64), pi0's RoPE positions.
torch::Tensor positions_from_valid(const torch::Tensor& valid);

// Rotary embedding, half-split rotation (openpi/Gemma): x [B,H,N,D] (D even), positions [B,N];
// frequency i = max_wavelength^(-2i/D); computed in float32, returned in x's dtype.
torch::Tensor rope(const torch::Tensor& x, const torch::Tensor& positions, double max_wavelength = 10000.0);

}  // namespace vtla::nn
