#include "noise_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace vtla::dp {

NoiseSchedule::NoiseSchedule(int64_t train_steps) : train_steps_(train_steps) {
  // betas_for_alpha_bar(cosine) in double, stored as float32 (diffusers), capped at 0.999.
  const double pi = std::acos(-1.0);
  auto alpha_bar = [&](double t) { return std::pow(std::cos((t + 0.008) / 1.008 * pi / 2.0), 2.0); };
  std::vector<float> betas(static_cast<size_t>(train_steps));
  for (int64_t i = 0; i < train_steps; ++i) {
    const double t1 = static_cast<double>(i) / train_steps, t2 = static_cast<double>(i + 1) / train_steps;
    betas[static_cast<size_t>(i)] = static_cast<float>(std::min(1.0 - alpha_bar(t2) / alpha_bar(t1), 0.999));
  }
  torch::Tensor b = torch::tensor(betas, torch::kFloat);
  alphas_cumprod_ = torch::cumprod(1.0f - b, 0);
}

torch::Tensor NoiseSchedule::add_noise(const torch::Tensor& x0, const torch::Tensor& noise, const torch::Tensor& t) const {
  torch::Tensor abar = alphas_cumprod_.to(x0.device()).index_select(0, t.to(x0.device(), torch::kLong)).to(x0.dtype());
  abar = abar.reshape({-1, 1, 1});
  return abar.sqrt() * x0 + (1.0 - abar).sqrt() * noise;
}

std::vector<int64_t> NoiseSchedule::ddim_timesteps(int64_t steps) const {
  const int64_t ratio = train_steps_ / steps;
  std::vector<int64_t> ts;
  for (int64_t i = steps - 1; i >= 0; --i) ts.push_back(i * ratio);
  return ts;
}

torch::Tensor NoiseSchedule::ddim_step(const torch::Tensor& eps, int64_t t, const torch::Tensor& x, int64_t steps,
                                       double clip) const {
  const int64_t prev = t - train_steps_ / steps;
  // 0-dim float32 tensors, so the scalar arithmetic rounds as diffusers' does.
  torch::Tensor a_t = alphas_cumprod_[t];
  torch::Tensor a_prev = prev >= 0 ? alphas_cumprod_[prev] : torch::scalar_tensor(1.0, torch::kFloat);  // set_alpha_to_one
  torch::Tensor beta_t = 1.0f - a_t;
  auto on = [&](const torch::Tensor& s) { return s.to(x.device(), x.dtype()); };
  torch::Tensor x0 = (x - on(beta_t.pow(0.5)) * eps) / on(a_t.pow(0.5));
  if (clip > 0) x0 = x0.clamp(-clip, clip);
  return on(a_prev.pow(0.5)) * x0 + on((1.0f - a_prev).pow(0.5)) * eps;
}

}  // namespace vtla::dp
