// module_input: observation tensors -> the TorchScript module's input (module_input.hpp).
#include "module_input.hpp"

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

namespace vtla::torchscript {

namespace {
constexpr const char* kType = "encoder.torchscript";

std::string dtype_word(const torch::Tensor& t) {
  return t.scalar_type() == torch::kByte ? "uint8 " : t.is_floating_point() ? "float " : "other dtype ";
}

void check_finite(const torch::Tensor& x, const std::string& key, const torch::Tensor& original) {
  if (!torch::isfinite(x).all().item<bool>())
    throw Error(kType, "observation '" + key + "' " + shape_string(shape_of(original)) + " has NaN or Inf values");
}
}  // namespace

torch::Tensor image_input(const torch::Tensor& t, const std::string& key, const PixelConvention& c,
                          const torch::TensorOptions& options) {
  const bool u8 = t.scalar_type() == torch::kByte;
  const bool ok = t.dim() == 4 && (u8 ? t.size(3) == 3 : (t.is_floating_point() && t.size(1) == 3));
  if (!ok)
    throw Error(kType, "observation '" + key + "': expected an image, uint8 [B,H,W,3] or float [B,3,H,W] in [-1,1], got " +
                           dtype_word(t) + shape_string(shape_of(t)));
  torch::Tensor x = t.to(options.device());
  if (u8) {
    x = x.permute({0, 3, 1, 2}).to(options.dtype()) / 255.0;  // [0,1]
    if (!c.unit) x = x * 2.0 - 1.0;                           // the policy's x / 255 * 2 - 1
  } else {
    check_finite(x, key, t);
    x = x.to(options.dtype());
    if (c.unit) x = (x + 1.0) / 2.0;
  }
  if (!c.mean.empty()) {
    auto per_channel = [&](const std::vector<double>& v) {
      return torch::tensor(v, torch::kDouble).to(options.device(), options.dtype().toScalarType()).view({1, 3, 1, 1});
    };
    x = (x - per_channel(c.mean)) / per_channel(c.std);
  }
  return x.contiguous();
}

torch::Tensor raw_input(const torch::Tensor& t, const std::string& key, const torch::TensorOptions& options) {
  if (!t.is_floating_point())
    throw Error(kType, "observation '" + key + "': expected a float tensor, got " + dtype_word(t) + shape_string(shape_of(t)));
  torch::Tensor x = t.to(options.device(), options.dtype().toScalarType());
  check_finite(x, key, t);
  return x;
}

}  // namespace vtla::torchscript
