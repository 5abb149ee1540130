// Weight EMA (ema.hpp).
#include "vtla/train/ema.hpp"

#include <algorithm>
#include <cmath>

#include "vtla/core/error.hpp"

namespace vtla::train {

Ema::Ema(const NamedTensors& params, const EmaSpec& spec) : params_(params), spec_(spec) {
  torch::NoGradGuard no_grad;
  for (const auto& [name, t] : params_) shadow_.push_back(t.detach().clone());
}

double Ema::decay_at(int64_t step) const {
  if (!(spec_.power > 0)) return spec_.decay;
  const double warm = 1.0 - std::pow(1.0 + static_cast<double>(std::max<int64_t>(step, 0)), -spec_.power);
  return std::min(spec_.decay, std::max(0.0, warm));
}

void Ema::update(int64_t step) {
  torch::NoGradGuard no_grad;
  const double d = decay_at(step);
  for (size_t i = 0; i < shadow_.size(); ++i) shadow_[i].mul_(d).add_(params_[i].second.detach(), 1.0 - d);
}

TensorMap Ema::shadows() const {
  TensorMap out;
  for (size_t i = 0; i < shadow_.size(); ++i) out[params_[i].first] = shadow_[i];
  return out;
}

void Ema::load(const TensorMap& shadows) {
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < shadow_.size(); ++i) {
    const std::string& name = params_[i].first;
    const auto it = shadows.find(name);
    if (it == shadows.end()) throw Error("ema", "the saved averages have no '" + name + "'");
    if (it->second.sizes() != shadow_[i].sizes())
      throw Error("ema", "saved average '" + name + "' has shape " + c10::str(it->second.sizes()) + ", the weight " +
                             c10::str(shadow_[i].sizes()));
    shadow_[i].copy_(it->second);
  }
}

}  // namespace vtla::train
