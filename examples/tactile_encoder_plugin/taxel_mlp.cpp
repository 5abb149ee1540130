// encoder.taxel_mlp: the smallest useful tactile encoder. It reads the raw taxel forces of
// `tactile/<group>` [B, n_taxels, 3] (newtons, pads in the sensor layout's order; it says so with
// tactile_form, so the policy hands it the forces instead of the rendered tactile image), scales
// them by 1/force_scale, flattens them and maps them through a two-layer MLP (GELU) to one token.
// Parameters come from vtla::nn's ParamFactory, as in the SDK's own plugins: seeded per block and
// allocating nothing on the `meta` device (so `vtla inspect` can count them at any size).
#include <torch/torch.h>

#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/layers.hpp"
#include "vtla/nn/param_factory.hpp"

namespace {

class TaxelMlp : public vtla::Encoder {
 public:
  explicit TaxelMlp(const vtla::PluginArgs& args)
      : vtla::Encoder("TaxelMlp"),
        key_("tactile/" + args.config.at("group").as_string()),
        taxels_(args.config.at("taxels").as_int()),
        force_scale_(args.config.at("force_scale").as_float()) {
    const int64_t hidden = args.config.at("hidden").as_int(), width = args.config.at("width").as_int();
    vtla::nn::ParamFactory pf(args.build);
    fc1_ = register_module("fc1", std::make_shared<vtla::nn::Linear>(pf, taxels_ * 3, hidden));
    fc2_ = register_module("fc2", std::make_shared<vtla::nn::Linear>(pf, hidden, width));
  }

  std::vector<std::string> input_keys() const override { return {key_}; }
  int64_t output_width() const override { return fc2_->out_features; }
  vtla::TactileForm tactile_form(const std::string&) const override { return vtla::TactileForm::Forces; }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    const torch::Tensor& f = obs.tensor(key_);
    if (f.dim() != 3 || f.size(1) != taxels_ || f.size(2) != 3)
      throw vtla::Error("encoder.taxel_mlp", "'" + key_ + "' must be raw forces [B, " + std::to_string(taxels_) +
                                                 ", 3] (set taxels: to the layout's count), got " +
                                                 vtla::shape_string(vtla::shape_of(f)));
    torch::Tensor x = f.to(fc1_->weight.scalar_type()).reshape({f.size(0), -1}) / force_scale_;
    x = fc2_->forward(torch::gelu(fc1_->forward(x)));
    vtla::Tokens t;
    t.x = x.unsqueeze(1);
    t.valid = torch::ones({f.size(0), 1}, torch::kBool);
    t.ar = torch::zeros({1}, torch::kInt32);
    t.source = "encoder.taxel_mlp(" + key_ + ")";
    return t;
  }

 private:
  std::string key_;
  int64_t taxels_;
  double force_scale_;
  std::shared_ptr<vtla::nn::Linear> fc1_, fc2_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("group", "string").def("gripper").doc("tactile group: reads tactile/<group>"),
    vtla::Param("taxels", "int").required().min(1).doc("taxels in the group (paxini_gripper: 2 pads x 54)"),
    vtla::Param("hidden", "int").def("128").min(1).doc("MLP hidden width"),
    vtla::Param("width", "int").def("64").min(1).doc("output token width"),
    vtla::Param("force_scale", "float").def("25.5").min(1e-6).doc("newtons that map to 1.0 (Paxini Fz range)"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, TaxelMlp>("encoder.taxel_mlp", "0.2.0", "raw taxel forces -> one token (MLP)",
                                               kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("taxel_mlp", kFactories)
