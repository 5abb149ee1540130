// action_head.diffusion: Diffusion Policy's head. ConditionalUnet1D predicts the noise of a noised
// action chunk given [step embedding ++ Context.global]; DDPM training (epsilon MSE), DDIM sampling.
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "noise_schedule.hpp"
#include "unet1d.hpp"
#include "vtla/core/action_head.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/init_weights.hpp"

namespace {

using vtla::Error;
using vtla::shape_of;
using vtla::shape_string;
constexpr const char* kType = "action_head.diffusion";

vtla::dp::UnetConfig unet_config(const vtla::ConfigNode& cfg) {
  vtla::dp::UnetConfig u;
  u.action_dim = cfg.at("action_dim").as_int();
  u.global_cond_dim = cfg.at("global_cond_dim").as_int();
  u.down_dims = cfg.at("down_dims").as_int_list();
  u.kernel_size = cfg.at("kernel_size").as_int();
  u.n_groups = cfg.at("n_groups").as_int();
  u.step_embed_dim = cfg.at("diffusion_step_embed_dim").as_int();
  const int64_t horizon = cfg.at("horizon").as_int();
  if (u.down_dims.empty()) throw Error(cfg.at("down_dims").loc().str(), "down_dims: at least one level");
  const int64_t factor = int64_t{1} << (u.down_dims.size() - 1);
  if (horizon % factor != 0)
    throw Error(cfg.at("horizon").loc().str(), "horizon " + std::to_string(horizon) + " is not divisible by 2^(len(down_dims)-1) = " +
                                                   std::to_string(factor) + " (the UNet halves it at every level but the last)");
  for (int64_t d : u.down_dims)
    if (d % u.n_groups != 0)
      throw Error(cfg.at("down_dims").loc().str(), "down_dims entry " + std::to_string(d) + " is not divisible by n_groups " +
                                                       std::to_string(u.n_groups));
  if (u.kernel_size % 2 == 0)
    throw Error(cfg.at("kernel_size").loc().str(), "kernel_size must be odd (padding k/2 keeps the length)");
  if (u.step_embed_dim % 2 != 0 || u.step_embed_dim < 4)
    throw Error(cfg.at("diffusion_step_embed_dim").loc().str(), "diffusion_step_embed_dim must be even and >= 4");
  return u;
}

class DiffusionHead : public vtla::ActionHead {
 public:
  explicit DiffusionHead(const vtla::PluginArgs& args)
      : vtla::ActionHead(kType),
        ucfg_(unet_config(args.config)),
        schedule_(args.config.at("train_steps").as_int()),
        options_(args.build.tensor_options) {
    const vtla::ConfigNode& cfg = args.config;
    horizon_ = cfg.at("horizon").as_int();
    sample_steps_ = cfg.at("sample_steps").as_int();
    clip_ = cfg.at("clip_sample").as_bool();
    if (sample_steps_ > schedule_.train_steps())
      throw Error(cfg.at("sample_steps").loc().str(), "sample_steps " + std::to_string(sample_steps_) +
                                                          " exceeds train_steps " + std::to_string(schedule_.train_steps()));
    vtla::nn::ParamFactory pf(args.build);
    // The UNet's modules are registered on this head directly, so the state dict has DP's names.
    unet_ = std::make_shared<vtla::dp::ConditionalUnet1D>(pf, ucfg_);
    for (const auto& child : unet_->named_children()) register_module(child.key(), child.value());
    vtla::nn::apply_init(*this, cfg.at("init"), args.build);
  }

  int64_t horizon() const override { return horizon_; }
  int64_t action_dim() const override { return ucfg_.action_dim; }

  torch::Tensor loss(const vtla::Context& ctx, const torch::Tensor&, const torch::Tensor& actions,
                     torch::Generator& rng) override {
    torch::Tensor g = global(ctx);
    const int64_t b = g.size(0);
    check_chunk("actions", actions, b);
    torch::Tensor x0 = actions.to(g.device(), g.dtype());
    torch::Tensor noise = noise_for(ctx, b, rng);
    torch::Tensor t;
    if (auto it = ctx.extra.find("time"); it != ctx.extra.end()) {
      t = it->second;
      if (t.dim() != 1 || t.size(0) != b || t.is_floating_point())
        throw Error(kType, "Context.extra[\"time\"]: expected integer timesteps [" + std::to_string(b) + "], got " +
                               shape_string(shape_of(t)) + (t.is_floating_point() ? " (floating)" : ""));
      if (t.numel() > 0 && (t.min().item<int64_t>() < 0 || t.max().item<int64_t>() >= schedule_.train_steps()))
        throw Error(kType, "Context.extra[\"time\"]: timesteps must lie in [0, " + std::to_string(schedule_.train_steps()) + ")");
      t = t.to(torch::kLong);
    } else {
      t = torch::randint(0, schedule_.train_steps(), {b}, rng, torch::TensorOptions().dtype(torch::kLong));
    }
    t = t.to(g.device());
    torch::Tensor noisy = schedule_.add_noise(x0, noise, t);
    return torch::mse_loss(unet_->forward(noisy, t, g), noise);
  }

  torch::Tensor sample(const vtla::Context& ctx, const torch::Tensor&, torch::Generator& rng, int steps) override {
    const int64_t n = steps <= 0 ? sample_steps_ : steps;
    if (n > schedule_.train_steps())
      throw Error(kType, "steps " + std::to_string(n) + " exceeds train_steps " + std::to_string(schedule_.train_steps()));
    torch::Tensor g = global(ctx);
    torch::Tensor x = noise_for(ctx, g.size(0), rng);
    for (int64_t t : schedule_.ddim_timesteps(n)) {
      if (ctx.recompute) g = global(ctx.recompute());
      torch::Tensor tt = torch::full({1}, t, torch::TensorOptions().dtype(torch::kLong).device(g.device()));
      torch::Tensor eps = unet_->forward(x, tt, g);
      x = schedule_.ddim_step(eps, t, x, n, clip_ ? 1.0 : 0.0);
    }
    return x;
  }

 private:
  torch::Tensor global(const vtla::Context& ctx) const {
    const torch::Tensor& g = ctx.global;
    if (!g.defined())
      throw Error(kType, "Context.global is undefined: this head is conditioned on a pooled vector (fusion.concat)");
    if (g.dim() != 2 || g.size(1) != ucfg_.global_cond_dim)
      throw Error(kType, "Context.global: expected [B," + std::to_string(ucfg_.global_cond_dim) + "] (global_cond_dim), got " +
                             shape_string(shape_of(g)));
    return g.to(options_.dtype());
  }

  void check_chunk(const std::string& what, const torch::Tensor& t, int64_t b) const {
    const std::vector<int64_t> want{b, horizon_, ucfg_.action_dim};
    if (!t.defined() || shape_of(t) != want)
      throw Error(kType, what + ": expected " + shape_string(want) + ", got " + shape_string(shape_of(t)));
  }

  torch::Tensor noise_for(const vtla::Context& ctx, int64_t b, torch::Generator& rng) const {
    if (auto it = ctx.extra.find("noise"); it != ctx.extra.end()) {
      check_chunk("Context.extra[\"noise\"]", it->second, b);
      return it->second.to(options_.device(), options_.dtype());
    }
    return torch::randn({b, horizon_, ucfg_.action_dim}, rng, torch::TensorOptions().dtype(torch::kFloat))
        .to(options_.device(), options_.dtype());
  }

  vtla::dp::UnetConfig ucfg_;
  vtla::dp::NoiseSchedule schedule_;
  torch::TensorOptions options_;
  int64_t horizon_ = 0, sample_steps_ = 0;
  bool clip_ = true;
  std::shared_ptr<vtla::dp::ConditionalUnet1D> unet_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("horizon", "int").def("16").min(1).doc("actions per chunk H (DP 16; the paper's DP 64)"),
    vtla::Param("action_dim", "int").def("10").min(1).doc("action dimension A (parallel gripper: 10)"),
    vtla::Param("global_cond_dim", "int").required().min(1).doc("width of Context.global (the fusion's width())"),
    vtla::Param("down_dims", "int_list").def("[256, 512, 1024]").min(1).doc("UNet channels per level"),
    vtla::Param("kernel_size", "int").def("5").min(1).doc("Conv1d kernel of the residual blocks (odd)"),
    vtla::Param("n_groups", "int").def("8").min(1).doc("GroupNorm groups of every Conv1dBlock"),
    vtla::Param("diffusion_step_embed_dim", "int").def("128").min(4)
        .doc("sinusoidal step embedding width dsed (MLP dsed -> 4 dsed -> dsed)"),
    vtla::Param("train_steps", "int").def("100").min(1).doc("DDPM diffusion steps T (squaredcos_cap_v2 betas)"),
    vtla::Param("sample_steps", "int").def("8").min(1).doc("DDIM steps when sample() gets steps <= 0"),
    vtla::Param("clip_sample", "bool").def("true").doc("clip the predicted x0 to [-1, 1] at every DDIM step"),
    vtla::Param("init", "path").def("scratch").doc("scratch, or a safetensors file in DP's ConditionalUnet1D names"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::ActionHead, DiffusionHead>(
        kType, "1.0.0", "Diffusion Policy: ConditionalUnet1D (FiLM), DDPM epsilon training, DDIM sampling", kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("diffusion", kFactories)
