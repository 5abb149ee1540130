#include "vit_patch_resample.hpp"

#include <torch/torch.h>

namespace vtla::vit {

torch::Tensor resample_patch_kernel(const torch::Tensor& w, int64_t patch) {
  const int64_t p = w.size(-1);
  if (p == patch) return w;
  namespace F = torch::nn::functional;
  // Columns of R: each of the p*p basis patches, bilinearly resized to P x P.
  torch::Tensor basis = torch::eye(p * p, torch::kFloat64).reshape({p * p, 1, p, p});
  torch::Tensor resized = F::interpolate(basis, F::InterpolateFuncOptions()
                                                    .size(std::vector<int64_t>{patch, patch})
                                                    .mode(torch::kBilinear)
                                                    .align_corners(false));
  torch::Tensor r = resized.reshape({p * p, patch * patch}).t();  // [P^2, p^2]
  torch::Tensor flat = w.to(torch::kFloat64).reshape({-1, p * p});  // [D*C, p^2]
  torch::Tensor out = torch::matmul(flat, torch::pinverse(r.t()).t());  // rows: pinv(R^T) w
  return out.reshape({w.size(0), w.size(1), patch, patch}).to(w.scalar_type());
}

}  // namespace vtla::vit
