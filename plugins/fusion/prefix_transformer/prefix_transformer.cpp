// fusion.prefix_transformer: pi0's Gemma backbone over the concatenated token groups (images,
// tactile, language ...). One bidirectional-by-block prefix pass with pi0's masks; each layer's
// keys (RoPE applied) and values become the Context's KV cache, which the action expert attends to
// at every flow step. The prefix never sees the suffix, so this one pass is exact.
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/error.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/attention.hpp"
#include "vtla/nn/attention_plan.hpp"
#include "vtla/nn/gemma.hpp"
#include "vtla/nn/layers.hpp"
#include "vtla/nn/param_factory.hpp"

namespace {

constexpr const char* kType = "fusion.prefix_transformer";

std::string num(int64_t v) { return std::to_string(v); }

class PrefixTransformer : public vtla::Fusion {
 public:
  explicit PrefixTransformer(const vtla::PluginArgs& args) : vtla::Fusion(kType) {
    const vtla::ConfigNode& c = args.config;
    sizes_ = vtla::nn::GemmaSizes::from_config(c);
    const int64_t depth = c.at("depth").as_int();
    vtla::nn::ParamFactory pf(args.build);
    try {
      layers_ = register_module("layers", std::make_shared<vtla::nn::GemmaLayers>(pf, sizes_, depth));
    } catch (const vtla::Error& e) {
      throw e.with_context(kType);
    }
    norm_ = register_module("norm", std::make_shared<vtla::nn::RMSNorm>(pf, sizes_.width, sizes_.rms_eps));
    // Kept for checkpoint compatibility and the paper's parameter count; unused by action
    // prediction: the last layer only contributes keys/values, and no prefix output is read.
    layers_->items.back()->freeze_after_kv();
    norm_->weight.set_requires_grad(false);
  }

  int64_t width() const override { return sizes_.width; }

  vtla::Context fuse(const std::vector<vtla::Tokens>& groups) override {
    if (groups.empty()) throw vtla::Error(kType, "fuse: no token groups");
    std::vector<torch::Tensor> xs, valids, ars;
    const int64_t B = groups.front().batch();
    for (const vtla::Tokens& g : groups) {
      g.check();
      if (g.width() != sizes_.width)
        throw vtla::Error(kType, "token group '" + g.source + "' has width " + num(g.width()) +
                                     ", the backbone width is " + num(sizes_.width));
      if (g.batch() != B)
        throw vtla::Error(kType, "token group '" + g.source + "' has batch " + num(g.batch()) + ", group '" +
                                     groups.front().source + "' has batch " + num(B));
      if (!torch::isfinite(g.x).all().item<bool>())
        throw vtla::Error(kType, "token group '" + g.source + "' " + vtla::shape_string(vtla::shape_of(g.x)) +
                                     " contains NaN or Inf");
      const auto bool_opts = torch::TensorOptions().dtype(torch::kBool).device(g.x.device());
      const auto long_opts = torch::TensorOptions().dtype(torch::kLong).device(g.x.device());
      xs.push_back(g.x);
      valids.push_back(g.valid.defined() ? g.valid.to(torch::kBool) : torch::ones({B, g.length()}, bool_opts));
      ars.push_back(g.ar.defined() ? g.ar.to(torch::kLong) : torch::zeros({g.length()}, long_opts));
    }
    torch::Tensor x = torch::cat(xs, 1);
    vtla::Context ctx;
    ctx.prefix_valid = torch::cat(valids, 1);
    ctx.prefix_ar = torch::cat(ars, 0);
    // One mask and one RoPE table for all layers.
    const vtla::nn::AttentionMask mask = vtla::nn::AttentionMask::make(vtla::nn::prefix_mask(ctx.prefix_valid, ctx.prefix_ar));
    const vtla::nn::RopeTable rope = (*layers_)[0].rope_table(vtla::nn::positions_from_valid(ctx.prefix_valid));
    const int64_t depth = layers_->depth();
    for (int64_t l = 0; l < depth; ++l) {
      const vtla::nn::GemmaLayer& layer = (*layers_)[l];
      const bool last = l == depth - 1;
      vtla::nn::GemmaQKV qkv = layer.project(x, rope, /*with_query=*/!last);
      ctx.keys.push_back(qkv.k);
      ctx.values.push_back(qkv.v);
      if (!last) x = layer.finish(x, vtla::nn::attention(qkv.q, qkv.k, qkv.v, mask, layer.query_scale()));
    }
    return ctx;
  }

 private:
  vtla::nn::GemmaSizes sizes_;
  std::shared_ptr<vtla::nn::GemmaLayers> layers_;
  std::shared_ptr<vtla::nn::RMSNorm> norm_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("width", "int").def("2048").min(1).doc("backbone (residual stream) width; every token group must have it"),
    vtla::Param("depth", "int").def("18").min(1).doc("number of Gemma decoder layers"),
    vtla::Param("mlp_dim", "int").def("16384").min(1).doc("GeGLU hidden width"),
    vtla::Param("heads", "int").def("8").min(1).doc("query heads"),
    vtla::Param("kv_heads", "int").def("1").min(1).doc("key/value heads (1 = multi-query); heads must be a multiple"),
    vtla::Param("head_dim", "int").def("256").min(2).doc("width of one attention head (even, for RoPE)"),
    vtla::Param("rms_eps", "float").def("1e-6").min(0).doc("RMSNorm epsilon: x * rsqrt(mean(x^2) + eps) * (1 + w)"),
    vtla::Param("rope_max_wavelength", "float").def("10000").min(1).doc("RoPE maximum wavelength"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Fusion, PrefixTransformer>(
        kType, "1.0.0", "pi0 Gemma backbone: one masked prefix pass -> per-layer KV cache (RoPE'd keys) + masks",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("prefix_transformer", kFactories)
