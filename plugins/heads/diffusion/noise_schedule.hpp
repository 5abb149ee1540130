#pragma once
// The DDPM/DDIM arithmetic of Diffusion Policy, as diffusers' DDPMScheduler/DDIMScheduler do it
// for DP's settings (beta_schedule squaredcos_cap_v2, prediction_type epsilon, clip_sample,
// set_alpha_to_one, steps_offset 0, timestep_spacing "leading", eta 0). Values are float32 tensors
// and the arithmetic runs in float32 as in diffusers.
#include <cstdint>
#include <vector>

#include <torch/types.h>

namespace vtla::dp {

class NoiseSchedule {
 public:
  explicit NoiseSchedule(int64_t train_steps);

  int64_t train_steps() const { return train_steps_; }
  const torch::Tensor& alphas_cumprod() const { return alphas_cumprod_; }  // [T] float32, CPU

  // q(x_t | x_0): sqrt(abar_t) x0 + sqrt(1 - abar_t) noise; t [B] int64.
  torch::Tensor add_noise(const torch::Tensor& x0, const torch::Tensor& noise, const torch::Tensor& t) const;
  // DDIM timesteps for `steps` inference steps: (arange(steps) * (T / steps)) reversed.
  std::vector<int64_t> ddim_timesteps(int64_t steps) const;
  // One deterministic DDIM step from t to t - T/steps with the epsilon prediction `eps`;
  // x0 is clipped to [-clip, clip] when clip > 0.
  torch::Tensor ddim_step(const torch::Tensor& eps, int64_t t, const torch::Tensor& x, int64_t steps,
                          double clip) const;

 private:
  int64_t train_steps_;
  torch::Tensor alphas_cumprod_;
};

}  // namespace vtla::dp
