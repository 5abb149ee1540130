#pragma once
// Masked autoencoding (MAE, He et al.; AnyTouch's stage 1) for a ViT that encodes only the visible
// patches (encoder.vit's `<key>#keep` patch indices, plugins/encoders/vit/README.md):
//   - per-sample random masking: noise ~ U(0,1) per patch, argsort, the first K = round(N (1 - r))
//     patches are kept (r = 0.75);
//   - a small decoder: Linear(D, Dd) of the encoder's tokens, a learned mask token at every removed
//     patch, fixed 2-D sin-cos positions on the patches, pre-norm blocks, LayerNorm, Linear(Dd, P*P*3);
//   - the loss: mean squared error over the removed patches only, on pixels in the encoder's
//     [-1, 1] range (MAE's norm_pix_loss off, so it compares with predicting the mean patch).
#include <cstdint>
#include <memory>
#include <vector>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/core/build_options.hpp"
#include "vtla/export.hpp"

namespace vtla::pretrain {

// [B,3,S,S] -> [B, (S/P)^2, P*P*3]: patches in row-major order, each flattened as (py, px, channel).
VTLA_API torch::Tensor patchify(const torch::Tensor& images, int64_t patch);

struct VTLA_API PatchMasking {
  torch::Tensor keep;     // [B,K] int64: the visible patches, in draw order
  torch::Tensor removed;  // [B,N] float: 1 where a patch is masked out
};
VTLA_API PatchMasking random_masking(int64_t batch, int64_t patches, double mask_ratio, uint64_t seed);

// Fixed 2-D sin-cos positions [grid*grid, dim] (dim % 4 == 0): the first half encodes the column,
// the second the row, each as [sin(p w_i), cos(p w_i)] with w_i = 10000^(-i / (dim/4)).
VTLA_API torch::Tensor sincos_positions_2d(int64_t dim, int64_t grid);

struct VTLA_API MaeDecoderConfig {
  int64_t encoder_width = 64, width = 32, depth = 1, heads = 2, mlp_dim = 0;
  int64_t grid = 4, patch = 8;  // the encoder's token grid and patch side
};

class VTLA_API MaeDecoder : public torch::nn::Module {
 public:
  MaeDecoder(const MaeDecoderConfig& config, const BuildOptions& build);
  // tokens [B, prefix + K, D]: the encoder's output (class/sensor tokens first, then the K visible
  // patches in `keep` order) -> predicted patches [B, N, P*P*3].
  torch::Tensor forward(const torch::Tensor& tokens, const torch::Tensor& keep, int64_t prefix) const;
  const MaeDecoderConfig& config() const { return cfg_; }

 private:
  MaeDecoderConfig cfg_;
  struct Parts;
  std::shared_ptr<Parts> parts_;
};

// Mean over the removed patches of the per-patch mean squared error.
VTLA_API torch::Tensor masked_patch_mse(const torch::Tensor& predicted, const torch::Tensor& target,
                                        const torch::Tensor& removed);

}  // namespace vtla::pretrain
