#pragma once
// What the TorchScript module receives for one observation key.
//   images/<cam> and tactile/<group> read as an image: uint8 [B,H,W,3] or float [B,3,H,W] in [-1,1]
//     (the policy's two image forms) -> float [B,3,H,W] in the declared pixel range, then
//     (x - mean[c]) / std[c] when mean/std are given;
//   tactile/<group> read as forces, and state: the raw float tensor ([B,n,3] newtons, [B,S]).
// Wrong layouts, dtypes and NaN/Inf are vtla::Error naming the key and the shape.
#include <string>
#include <vector>

#include <torch/types.h>

namespace vtla::torchscript {

struct PixelConvention {
  bool unit = false;          // false: [-1,1] ("signed"); true: [0,1] ("unit")
  std::vector<double> mean;   // empty, or one value per channel (3)
  std::vector<double> std;
};

torch::Tensor image_input(const torch::Tensor& t, const std::string& key, const PixelConvention& c,
                          const torch::TensorOptions& options);
torch::Tensor raw_input(const torch::Tensor& t, const std::string& key, const torch::TensorOptions& options);

}  // namespace vtla::torchscript
