#include "flow_matching_head.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <ATen/core/grad_mode.h>

#include "vtla/core/error.hpp"
#include "vtla/nn/activations.hpp"
#include "vtla/nn/attention.hpp"
#include "vtla/nn/param_factory.hpp"

namespace vtla::heads {

namespace {
std::string num(int64_t v) { return std::to_string(v); }
std::string shape(const torch::Tensor& t) { return t.defined() ? shape_string(shape_of(t)) : "undefined"; }
bool all_finite(const torch::Tensor& t) { return torch::isfinite(t).all().item<bool>(); }
}  // namespace

FlowMatchingHead::FlowMatchingHead(const PluginArgs& args) : ActionHead(kType) {
  const ConfigNode& c = args.config;
  horizon_ = c.at("horizon").as_int();
  action_dim_ = c.at("action_dim").as_int();
  state_dim_ = c.at("state_dim").as_int();
  default_steps_ = c.at("steps").as_int();
  min_period_ = c.at("min_period").as_float();
  max_period_ = c.at("max_period").as_float();
  beta_a_ = c.at("time_beta_a").as_float();
  beta_b_ = c.at("time_beta_b").as_float();
  sizes_ = nn::GemmaSizes::from_config(c);
  if (sizes_.width % 2 != 0)
    throw Error(kType, "width must be even (sin/cos time embedding), got " + num(sizes_.width));
  if (beta_a_ <= 0 || beta_b_ <= 0)
    throw Error(kType, "time_beta_a and time_beta_b must be > 0, got " + std::to_string(beta_a_) + ", " +
                           std::to_string(beta_b_));
  if (min_period_ <= 0 || max_period_ <= 0)
    throw Error(kType, "min_period and max_period must be > 0, got " + std::to_string(min_period_) + ", " +
                           std::to_string(max_period_));
  const int64_t W = sizes_.width;
  nn::ParamFactory pf(args.build);
  try {
    layers_ = register_module("layers", std::make_shared<nn::GemmaLayers>(pf, sizes_, c.at("depth").as_int()));
  } catch (const Error& e) {
    throw e.with_context(kType);
  }
  norm_ = register_module("norm", std::make_shared<nn::RMSNorm>(pf, W, sizes_.rms_eps));
  if (state_dim_ > 0) state_proj_ = register_module("state_proj", std::make_shared<nn::Linear>(pf, state_dim_, W));
  action_in_proj_ = register_module("action_in_proj", std::make_shared<nn::Linear>(pf, action_dim_, W));
  action_time_mlp_in_ = register_module("action_time_mlp_in", std::make_shared<nn::Linear>(pf, 2 * W, W));
  action_time_mlp_out_ = register_module("action_time_mlp_out", std::make_shared<nn::Linear>(pf, W, W));
  action_out_proj_ = register_module("action_out_proj", std::make_shared<nn::Linear>(pf, W, action_dim_));
}

void FlowMatchingHead::check_context(const Context& ctx, int64_t& batch, int64_t& prefix_len) const {
  const int64_t depth = layers_->depth();
  if (static_cast<int64_t>(ctx.keys.size()) != depth || static_cast<int64_t>(ctx.values.size()) != depth)
    throw Error(kType, "context has " + num(static_cast<int64_t>(ctx.keys.size())) + " key and " +
                           num(static_cast<int64_t>(ctx.values.size())) + " value layers, the expert has depth " +
                           num(depth) + " (fusion and head depth must match)");
  if (!ctx.prefix_valid.defined() || ctx.prefix_valid.dim() != 2)
    throw Error(kType, "context prefix_valid must be [B,N], got " + shape(ctx.prefix_valid));
  batch = ctx.prefix_valid.size(0);
  prefix_len = ctx.prefix_valid.size(1);
  if (ctx.prefix_ar.defined() && (ctx.prefix_ar.dim() != 1 || ctx.prefix_ar.size(0) != prefix_len))
    throw Error(kType, "context prefix_ar must be [" + num(prefix_len) + "], got " + shape(ctx.prefix_ar));
  const std::vector<int64_t> want{batch, sizes_.kv_heads, prefix_len, sizes_.head_dim};
  for (int64_t l = 0; l < depth; ++l) {
    for (const auto* kind : {"keys", "values"}) {
      const torch::Tensor& t = (kind[0] == 'k' ? ctx.keys : ctx.values)[static_cast<size_t>(l)];
      if (!t.defined() || shape_of(t) != want)
        throw Error(kType, std::string("context ") + kind + "[" + num(l) + "] is " + shape(t) +
                               ", the expert expects [B, kv_heads, N, head_dim] = " + shape_string(want));
    }
  }
}

void FlowMatchingHead::check_state(const torch::Tensor& state, int64_t batch) const {
  if (state_dim_ == 0) {
    if (state.defined() && state.numel() > 0)
      throw Error(kType, "state " + shape(state) + " given but state_dim is 0 (no state token)");
    return;
  }
  const std::vector<int64_t> want{batch, state_dim_};
  if (!state.defined() || shape_of(state) != want)
    throw Error(kType, "observation 'state' is " + shape(state) + ", expected [B, state_dim] = " + shape_string(want));
  if (!all_finite(state)) throw Error(kType, "observation 'state' " + shape(state) + " contains NaN or Inf");
}

torch::Tensor FlowMatchingHead::time_frequencies(torch::Device device) const {
  const int64_t half = sizes_.width / 2;
  auto f64 = torch::TensorOptions().dtype(torch::kFloat64).device(device);
  torch::Tensor fraction = torch::linspace(0.0, 1.0, half, f64);
  torch::Tensor period = min_period_ * torch::pow(max_period_ / min_period_, fraction);
  return 2.0 * M_PI / period;
}

namespace {
torch::Tensor embed_time(const torch::Tensor& t, const torch::Tensor& freq, torch::ScalarType dtype) {
  torch::Tensor arg = t.to(torch::kFloat64).unsqueeze(1) * freq.unsqueeze(0);  // [B,W/2]
  return torch::cat({torch::sin(arg), torch::cos(arg)}, 1).to(dtype);
}
}  // namespace

torch::Tensor FlowMatchingHead::time_embedding(const torch::Tensor& t) const {
  return embed_time(t, time_frequencies(t.device()), action_in_proj_->weight.scalar_type());
}

FlowMatchingHead::SuffixPlan FlowMatchingHead::plan(const Context& ctx, const torch::Tensor& state) const {
  SuffixPlan p;
  int64_t N = 0;
  check_context(ctx, p.batch, N);
  check_state(state, p.batch);
  const auto dev = ctx.keys.front().device();
  const auto long_opts = torch::TensorOptions().dtype(torch::kLong).device(dev);
  if (state_dim_ > 0) p.state_token = state_proj_->forward(state.to(dev)).unsqueeze(1);
  const int64_t S = horizon_ + (state_dim_ > 0 ? 1 : 0);
  // Suffix positions continue after each element's valid prefix tokens.
  torch::Tensor positions =
      ctx.prefix_valid.to(dev).to(torch::kLong).sum(1, /*keepdim=*/true) + torch::arange(S, long_opts).unsqueeze(0);
  p.rope = (*layers_)[0].rope_table(positions);
  p.mask = nn::AttentionMask::make(suffix_mask(ctx));
  p.time_freq = time_frequencies(dev);
  return p;
}

torch::Tensor FlowMatchingHead::velocity(const Context& ctx, const torch::Tensor& state, const torch::Tensor& x_t,
                                         const torch::Tensor& t) const {
  return velocity(ctx, plan(ctx, state), x_t, t);
}

torch::Tensor FlowMatchingHead::velocity(const Context& ctx, const SuffixPlan& plan, const torch::Tensor& x_t,
                                         const torch::Tensor& t) const {
  const int64_t B = plan.batch;
  const std::vector<int64_t> want_x{B, horizon_, action_dim_};
  if (!x_t.defined() || shape_of(x_t) != want_x)
    throw Error(kType, "noisy actions x_t are " + shape(x_t) + ", expected [B, horizon, action_dim] = " +
                           shape_string(want_x));
  if (!t.defined() || shape_of(t) != std::vector<int64_t>{B})
    throw Error(kType, "time is " + shape(t) + ", expected [B] = [" + num(B) + "]");

  // Suffix tokens: [state], then H action tokens mixed with the time embedding.
  torch::Tensor time = embed_time(t, plan.time_freq, action_in_proj_->weight.scalar_type())
                           .unsqueeze(1)
                           .expand({B, horizon_, sizes_.width});
  torch::Tensor actions = action_in_proj_->forward(x_t);
  torch::Tensor x = action_time_mlp_out_->forward(
      nn::silu(action_time_mlp_in_->forward(torch::cat({actions, time}, 2))));
  if (state_dim_ > 0) x = torch::cat({plan.state_token, x}, 1);
  const int64_t S = x.size(1);

  for (int64_t l = 0; l < layers_->depth(); ++l) {
    const nn::GemmaLayer& layer = (*layers_)[l];
    nn::GemmaQKV qkv = layer.project(x, plan.rope);
    torch::Tensor k = torch::cat({ctx.keys[static_cast<size_t>(l)].to(qkv.k.dtype()), qkv.k}, 2);
    torch::Tensor v = torch::cat({ctx.values[static_cast<size_t>(l)].to(qkv.v.dtype()), qkv.v}, 2);
    x = layer.finish(x, nn::attention(qkv.q, k, v, plan.mask, layer.query_scale()));
  }
  x = norm_->forward(x).narrow(1, S - horizon_, horizon_);
  return action_out_proj_->forward(x);
}

torch::Tensor FlowMatchingHead::suffix_ar() const {
  std::vector<int64_t> marks;
  if (state_dim_ > 0) marks.push_back(1);
  marks.push_back(1);
  marks.resize(static_cast<size_t>(horizon_ + (state_dim_ > 0 ? 1 : 0)), 0);
  return torch::tensor(marks, torch::kLong);
}

torch::Tensor FlowMatchingHead::suffix_mask(const Context& ctx) const {
  int64_t B = 0, N = 0;
  check_context(ctx, B, N);
  const auto dev = ctx.prefix_valid.device();
  const auto long_opts = torch::TensorOptions().dtype(torch::kLong).device(dev);
  torch::Tensor prefix_ar = ctx.prefix_ar.defined() ? ctx.prefix_ar.to(dev).to(torch::kLong) : torch::zeros({N}, long_opts);
  torch::Tensor prefix_cum = torch::cumsum(prefix_ar, 0);
  // The suffix's blocks come after every prefix block, so suffix queries see all valid prefix keys.
  torch::Tensor offset = N > 0 ? prefix_cum[N - 1] : torch::zeros({}, long_opts);
  torch::Tensor suffix_cum = torch::cumsum(suffix_ar().to(dev), 0) + offset;
  torch::Tensor prefix_valid = ctx.prefix_valid.to(torch::kBool);
  torch::Tensor suffix_valid = torch::ones({B, suffix_cum.size(0)}, long_opts.dtype(torch::kBool));
  return nn::block_mask(suffix_cum, suffix_valid, torch::cat({prefix_cum, suffix_cum}, 0),
                        torch::cat({prefix_valid, suffix_valid}, 1));
}

torch::Tensor FlowMatchingHead::sample_time(int64_t batch, torch::Generator& rng) const {
  // Beta(a, b) = X / (X + Y), X ~ Gamma(a), Y ~ Gamma(b); then pi0's t = beta * 0.999 + 0.001.
  torch::Tensor x = at::_standard_gamma(torch::full({batch}, beta_a_, torch::kFloat64), rng);
  torch::Tensor y = at::_standard_gamma(torch::full({batch}, beta_b_, torch::kFloat64), rng);
  return (x / (x + y)) * 0.999 + 0.001;
}

torch::Tensor FlowMatchingHead::loss(const Context& ctx, const torch::Tensor& state, const torch::Tensor& actions,
                                     torch::Generator& rng) {
  int64_t B = 0, N = 0;
  check_context(ctx, B, N);
  const std::vector<int64_t> want{B, horizon_, action_dim_};
  if (!actions.defined() || shape_of(actions) != want)
    throw Error(kType, "actions are " + shape(actions) + ", expected [B, horizon, action_dim] = " + shape_string(want));
  if (!all_finite(actions)) throw Error(kType, "actions " + shape(actions) + " contain NaN or Inf");
  const auto opts = actions.options();
  auto it = ctx.extra.find("noise");
  torch::Tensor noise = it != ctx.extra.end() ? it->second.to(opts) : torch::randn(want, rng, torch::kFloat32).to(opts);
  if (shape_of(noise) != want)
    throw Error(kType, "context extra 'noise' is " + shape(noise) + ", expected " + shape_string(want));
  it = ctx.extra.find("time");
  torch::Tensor t = it != ctx.extra.end() ? it->second.to(opts) : sample_time(B, rng).to(opts);
  if (shape_of(t) != std::vector<int64_t>{B})
    throw Error(kType, "context extra 'time' is " + shape(t) + ", expected [" + num(B) + "]");
  torch::Tensor tt = t.view({B, 1, 1});
  torch::Tensor x_t = tt * noise + (1.0 - tt) * actions;
  torch::Tensor target = noise - actions;
  return (velocity(ctx, state, x_t, t) - target).pow(2).mean();
}

torch::Tensor FlowMatchingHead::sample(const Context& ctx, const torch::Tensor& state, torch::Generator& rng,
                                       int steps) {
  at::NoGradGuard no_grad;
  if (steps <= 0) steps = static_cast<int>(default_steps_);
  int64_t B = 0, N = 0;
  check_context(ctx, B, N);
  const std::vector<int64_t> want{B, horizon_, action_dim_};
  const auto opts = ctx.keys.front().options();
  auto it = ctx.extra.find("noise");
  torch::Tensor x = it != ctx.extra.end() ? it->second.to(opts) : torch::randn(want, rng, torch::kFloat32).to(opts);
  if (shape_of(x) != want)
    throw Error(kType, "context extra 'noise' is " + shape(x) + ", expected " + shape_string(want));
  const double dt = -1.0 / steps;
  double t = 1.0;
  // With the cache the context is the same at every step, and so is the plan.
  const SuffixPlan cached = ctx.recompute ? SuffixPlan{} : plan(ctx, state);
  for (int i = 0; i < steps; ++i) {
    torch::Tensor time = torch::full({B}, t, opts);
    if (ctx.recompute) {
      const Context fresh = ctx.recompute();
      x = x + dt * velocity(fresh, plan(fresh, state), x, time);
    } else {
      x = x + dt * velocity(ctx, cached, x, time);
    }
    t += dt;
  }
  return x;
}

}  // namespace vtla::heads
