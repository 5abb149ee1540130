#pragma once
// The pi0 action expert (action_head.flow_matching): a second Gemma stream with its own weights
// whose suffix tokens [state, H noisy-action+time tokens] attend jointly to the backbone's cached
// prefix keys/values and to themselves. velocity() is the flow field v(x_t, t); loss() is pi0's
// flow-matching MSE with Beta(1.5, 1) times; sample() integrates x from noise (t = 1) to actions
// (t = 0) with Euler steps, reusing the prefix cache unchanged at every step.
#include <cstdint>
#include <memory>

#include <torch/types.h>

#include "vtla/core/action_head.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/attention_plan.hpp"
#include "vtla/nn/gemma.hpp"
#include "vtla/nn/layers.hpp"

namespace vtla::heads {

class FlowMatchingHead : public ActionHead {
 public:
  static constexpr const char* kType = "action_head.flow_matching";
  explicit FlowMatchingHead(const PluginArgs& args);

  int64_t horizon() const override { return horizon_; }
  int64_t action_dim() const override { return action_dim_; }
  int64_t state_dim() const { return state_dim_; }
  int64_t width() const { return sizes_.width; }
  int64_t depth() const { return layers_->depth(); }

  // Flow-matching MSE over [B,H,A]. ctx.extra["noise"] [B,H,A] and ctx.extra["time"] [B] replace
  // the draws from `rng`.
  torch::Tensor loss(const Context& ctx, const torch::Tensor& state, const torch::Tensor& actions,
                     torch::Generator& rng) override;
  // Euler from x = noise (ctx.extra["noise"] or N(0,1) from rng) at t = 1 down to t = 0 with
  // dt = -1/steps (steps <= 0: the configured default). With ctx.recompute set, the Context is
  // recomputed before every step (the no-cache path). Runs without autograd.
  torch::Tensor sample(const Context& ctx, const torch::Tensor& state, torch::Generator& rng, int steps) override;

  // v(x_t, t): x_t [B,H,A], t [B] (1 = noise) -> [B,H,A]. state [B,state_dim] (undefined when
  // state_dim == 0).
  torch::Tensor velocity(const Context& ctx, const torch::Tensor& state, const torch::Tensor& x_t,
                         const torch::Tensor& t) const;
  // What velocity() computes from the context and the state alone, made once for all flow steps:
  // the state token, the suffix positions' RoPE table, the suffix mask and the time frequencies.
  struct SuffixPlan {
    int64_t batch = 0;
    torch::Tensor state_token;  // [B,1,W] (undefined when state_dim == 0)
    nn::RopeTable rope;
    nn::AttentionMask mask;
    torch::Tensor time_freq;    // [W/2] float64: 2 pi / period
  };
  // Checks the context and the state (finite) and makes the plan.
  SuffixPlan plan(const Context& ctx, const torch::Tensor& state) const;
  // velocity() with a plan made from this context's layout and this state.
  torch::Tensor velocity(const Context& ctx, const SuffixPlan& plan, const torch::Tensor& x_t,
                         const torch::Tensor& t) const;
  // Sinusoidal time embedding [B,width]: [sin(2 pi t / period), cos(2 pi t / period)] with
  // period = min_period * (max_period / min_period)^linspace(0, 1, width / 2).
  torch::Tensor time_embedding(const torch::Tensor& t) const;
  torch::Tensor time_frequencies(torch::Device device) const;  // 2 pi / period [W/2], float64
  // The suffix's ar marks [S]: state 1 (when state_dim > 0), first action 1, other actions 0.
  torch::Tensor suffix_ar() const;
  // What each suffix query may see, [B,S,N+S] over keys [prefix ++ suffix], by the pi0 rule on the
  // joint sequence: valid prefix keys, then suffix keys by their blocks (state sees no action).
  torch::Tensor suffix_mask(const Context& ctx) const;
  // Training times t = Beta(time_beta_a, time_beta_b) * 0.999 + 0.001 [batch] (float64, CPU).
  torch::Tensor sample_time(int64_t batch, torch::Generator& rng) const;

 private:
  void check_context(const Context& ctx, int64_t& batch, int64_t& prefix_len) const;
  void check_state(const torch::Tensor& state, int64_t batch) const;

  nn::GemmaSizes sizes_;
  int64_t horizon_ = 0, action_dim_ = 0, state_dim_ = 0, default_steps_ = 10;
  double min_period_ = 4e-3, max_period_ = 4.0, beta_a_ = 1.5, beta_b_ = 1.0;
  std::shared_ptr<nn::GemmaLayers> layers_;
  std::shared_ptr<nn::RMSNorm> norm_;
  std::shared_ptr<nn::Linear> state_proj_, action_in_proj_, action_time_mlp_in_, action_time_mlp_out_, action_out_proj_;
};

}  // namespace vtla::heads
