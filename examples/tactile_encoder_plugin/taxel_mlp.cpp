// encoder.taxel_mlp: the smallest useful tactile encoder. It reads raw taxel forces
// `tactile/<group>` [B, n_taxels, 3] (newtons), scales them by 1/force_scale, flattens them and maps
// them through a two-layer MLP (GELU) to one token of width `width`.
#include <torch/torch.h>

#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"

namespace {

class TaxelMlp : public vtla::Encoder {
 public:
  explicit TaxelMlp(const vtla::PluginArgs& args)
      : vtla::Encoder("TaxelMlp"),
        key_("tactile/" + args.config.at("group").as_string()),
        taxels_(args.config.at("taxels").as_int()),
        width_(args.config.at("width").as_int()),
        force_scale_(args.config.at("force_scale").as_float()) {
    const int64_t hidden = args.config.at("hidden").as_int();
    torch::manual_seed(args.build.seed);
    const auto& opt = args.build.tensor_options;
    w1_ = register_parameter("fc1.weight", torch::randn({hidden, taxels_ * 3}, opt) / std::sqrt(3.0 * taxels_));
    b1_ = register_parameter("fc1.bias", torch::zeros({hidden}, opt));
    w2_ = register_parameter("fc2.weight", torch::randn({width_, hidden}, opt) / std::sqrt(double(hidden)));
    b2_ = register_parameter("fc2.bias", torch::zeros({width_}, opt));
  }

  std::vector<std::string> input_keys() const override { return {key_}; }
  int64_t output_width() const override { return width_; }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    const torch::Tensor& f = obs.tensor(key_);
    if (f.dim() != 3 || f.size(1) != taxels_ || f.size(2) != 3)
      throw vtla::Error("encoder.taxel_mlp", "'" + key_ + "' must be [B, " + std::to_string(taxels_) + ", 3], got " +
                                                 vtla::shape_string(vtla::shape_of(f)));
    torch::Tensor x = f.to(w1_.scalar_type()).reshape({f.size(0), -1}) / force_scale_;
    x = torch::gelu(torch::linear(x, w1_, b1_));
    x = torch::linear(x, w2_, b2_);
    vtla::Tokens t;
    t.x = x.unsqueeze(1);
    t.valid = torch::ones({f.size(0), 1}, torch::kBool);
    t.ar = torch::zeros({1}, torch::kInt32);
    t.source = "encoder.taxel_mlp(" + key_ + ")";
    return t;
  }

 private:
  std::string key_;
  int64_t taxels_, width_;
  double force_scale_;
  torch::Tensor w1_, b1_, w2_, b2_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("group", "string").def("gripper").doc("tactile group: reads tactile/<group>"),
    vtla::Param("taxels", "int").required().min(1).doc("taxels in the group (e.g. 2 pads x 52)"),
    vtla::Param("hidden", "int").def("128").min(1).doc("MLP hidden width"),
    vtla::Param("width", "int").def("64").min(1).doc("output token width"),
    vtla::Param("force_scale", "float").def("25.5").min(1e-6).doc("newtons that map to 1.0 (Paxini Fz range)"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, TaxelMlp>("encoder.taxel_mlp", "0.1.0", "raw taxel forces -> one token (MLP)",
                                               kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("taxel_mlp", kFactories)
