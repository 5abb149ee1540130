#pragma once
// Loading a patch embedding trained at another patch size (FlexiViT's "PI-resize", as timm's
// resample_patch_embed does): a patch of side P is taken to be a resized patch of side p, x_P =
// R x_p with R the bilinear resize matrix [P^2, p^2]; the kernel w_P that gives the same
// projections, <R x_p, w_P> = <x_p, w_p>, is the least-squares solution w_P = pinv(R^T) w_p (exact
// when upsampling). At tiny scale the cameras (64 px, patch 16) and the tactile ViTs (32 px,
// patch 8) have the same 4 x 4 token grid, so one pretrained tower serves both this way.
#include <cstdint>

#include <torch/types.h>

namespace vtla::vit {

// w [D, C, p, p] -> [D, C, P, P], in w's dtype.
torch::Tensor resample_patch_kernel(const torch::Tensor& w, int64_t patch);

}  // namespace vtla::vit
