// action_head.regression: MLP baseline from Context.global [B,C] straight to a chunk [B,H,A];
// MSE loss against the normalised actions; sample() returns the prediction (rng and steps unused).
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/action_head.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/activations.hpp"
#include "vtla/nn/init_weights.hpp"
#include "vtla/nn/layers.hpp"

namespace {

using vtla::Error;
constexpr const char* kType = "action_head.regression";

class RegressionHead : public vtla::ActionHead {
 public:
  explicit RegressionHead(const vtla::PluginArgs& args) : vtla::ActionHead(kType) {
    const vtla::ConfigNode& cfg = args.config;
    horizon_ = cfg.at("horizon").as_int();
    action_dim_ = cfg.at("action_dim").as_int();
    cond_dim_ = cfg.at("cond_dim").as_int();
    activation_ = cfg.at("activation").as_string();
    vtla::nn::ParamFactory pf(args.build);
    auto layers = register_module("layers", std::make_shared<torch::nn::Module>());
    int64_t in = cond_dim_;
    std::vector<int64_t> dims = cfg.at("hidden").as_int_list();
    dims.push_back(horizon_ * action_dim_);
    for (size_t i = 0; i < dims.size(); ++i) {
      layers_.push_back(layers->register_module(std::to_string(i), std::make_shared<vtla::nn::Linear>(pf, in, dims[i])));
      in = dims[i];
    }
    vtla::nn::apply_init(*this, cfg.at("init"), args.build);
  }

  int64_t horizon() const override { return horizon_; }
  int64_t action_dim() const override { return action_dim_; }

  torch::Tensor loss(const vtla::Context& ctx, const torch::Tensor&, const torch::Tensor& actions,
                     torch::Generator&) override {
    torch::Tensor pred = predict(ctx);
    if (!actions.defined() || actions.sizes() != pred.sizes())
      throw Error(kType, "actions: expected " + vtla::shape_string(vtla::shape_of(pred)) + ", got " +
                             vtla::shape_string(vtla::shape_of(actions)));
    return torch::mse_loss(pred, actions.to(pred.dtype()));
  }

  torch::Tensor sample(const vtla::Context& ctx, const torch::Tensor&, torch::Generator&, int) override {
    return predict(ctx);
  }

 private:
  torch::Tensor predict(const vtla::Context& ctx) const {
    const torch::Tensor& g = ctx.global;
    if (!g.defined())
      throw Error(kType, "Context.global is undefined: this head needs a pooled conditioning vector (fusion.concat)");
    if (g.dim() != 2 || g.size(1) != cond_dim_)
      throw Error(kType, "Context.global: expected [B," + std::to_string(cond_dim_) + "] (cond_dim), got " +
                             vtla::shape_string(vtla::shape_of(g)));
    torch::Tensor x = g;
    for (size_t i = 0; i < layers_.size(); ++i) {
      x = layers_[i]->forward(x);
      if (i + 1 < layers_.size()) x = vtla::nn::activate(activation_, x);
    }
    return x.reshape({g.size(0), horizon_, action_dim_});
  }

  int64_t horizon_ = 0, action_dim_ = 0, cond_dim_ = 0;
  std::string activation_;
  std::vector<std::shared_ptr<vtla::nn::Linear>> layers_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("horizon", "int").def("16").min(1).doc("actions per chunk H"),
    vtla::Param("action_dim", "int").def("10").min(1).doc("action dimension A (parallel gripper: 10)"),
    vtla::Param("cond_dim", "int").required().min(1).doc("width C of Context.global (the fusion's width())"),
    vtla::Param("hidden", "int_list").def("[256, 256]").min(1).doc("hidden layer widths; [] = one Linear"),
    vtla::Param("activation", "choice").def("relu").choices("relu|mish|silu|gelu|gelu_tanh")
        .doc("activation between layers"),
    vtla::Param("init", "path").def("scratch").doc("scratch, or a safetensors file in this head's names (layers.N.*)"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::ActionHead, RegressionHead>(
        kType, "1.0.0", "MLP baseline: Context.global -> [B,H,A], MSE loss", kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("regression", kFactories)
