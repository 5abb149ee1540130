// encoder.state: proprioception state [B,S] -> one token [B,1,width] through a Linear projection.
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/init_weights.hpp"
#include "vtla/nn/layers.hpp"

namespace {

using vtla::Error;
constexpr const char* kType = "encoder.state";

class StateEncoder : public vtla::Encoder {
 public:
  explicit StateEncoder(const vtla::PluginArgs& args) : vtla::Encoder(kType), options_(args.build.tensor_options) {
    const vtla::ConfigNode& cfg = args.config;
    state_dim_ = cfg.at("state_dim").as_int();
    width_ = cfg.at("width").as_int();
    ar_ = cfg.at("ar").as_int();
    vtla::nn::ParamFactory pf(args.build);
    proj_ = register_module("proj", std::make_shared<vtla::nn::Linear>(pf, state_dim_, width_));
    vtla::nn::apply_init(*this, cfg.at("init"), args.build);
    if (cfg.at("freeze").as_bool()) vtla::nn::freeze(*this);
  }

  std::vector<std::string> input_keys() const override { return {"state"}; }
  int64_t output_width() const override { return width_; }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    const torch::Tensor& s = obs.state;
    if (!s.defined()) throw Error(kType, "observation has no 'state' (expected [B," + std::to_string(state_dim_) + "])");
    if (s.dim() != 2 || s.size(1) != state_dim_)
      throw Error(kType, "observation 'state': expected [B," + std::to_string(state_dim_) + "], got " +
                             vtla::shape_string(vtla::shape_of(s)));
    torch::Tensor x = s.to(options_.device(), options_.dtype());
    torch::Tensor bad = torch::nonzero(~torch::isfinite(x));
    if (bad.size(0) > 0) {
      const int64_t b = bad[0][0].item<int64_t>(), j = bad[0][1].item<int64_t>();
      throw Error(kType, "observation 'state' " + vtla::shape_string(vtla::shape_of(s)) + " has a non-finite value (" +
                             std::to_string(x[b][j].item<double>()) + ") at [" + std::to_string(b) + ", " +
                             std::to_string(j) + "]");
    }
    vtla::Tokens out;
    out.x = proj_->forward(x).unsqueeze(1);
    out.valid = torch::ones({x.size(0), 1}, torch::TensorOptions().dtype(torch::kBool).device(x.device()));
    out.ar = torch::full({1}, ar_, torch::TensorOptions().dtype(torch::kLong).device(x.device()));
    out.source = kType;
    return out;
  }

 private:
  torch::TensorOptions options_;
  int64_t state_dim_ = 0, width_ = 0, ar_ = 0;
  std::shared_ptr<vtla::nn::Linear> proj_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("state_dim", "int").required().min(1).doc("S of the observation's state [B,S]"),
    vtla::Param("width", "int").def("64").min(1).doc("token width"),
    vtla::Param("ar", "int").def("0").min(0).max(1).doc("pi0 causal-block mark of the token (pi0's state token: 1)"),
    vtla::Param("freeze", "bool").def("false").doc("stop gradients to every parameter"),
    vtla::Param("init", "path").def("scratch").doc("scratch, or a safetensors file with proj.weight and proj.bias"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, StateEncoder>(kType, "1.0.0",
                                                    "proprioception state [B,S] -> one token via Linear(S, width)", kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("state", kFactories)
