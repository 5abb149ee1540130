// encoder.torchscript: a TorchScript module (torch.jit.save of a traced or scripted PyTorch
// encoder) as an SDK encoder. Each input key is run through the module on its own and the tokens
// are concatenated in input_keys order. The module's parameters and buffers are this Module's
// (`module.<jit name>`, same storage), so they train, save and load with the policy.
#include <memory>
#include <string>
#include <vector>

#include <torch/script.h>

#include "load_module.hpp"
#include "jit_state.hpp"
#include "module_input.hpp"
#include "module_output.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/init_weights.hpp"
#include "vtla/nn/layers.hpp"

namespace {

using vtla::Error;
namespace ts = vtla::torchscript;
constexpr const char* kType = "encoder.torchscript";

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

class TorchScriptEncoder : public vtla::Encoder {
 public:
  explicit TorchScriptEncoder(const vtla::PluginArgs& args) : vtla::Encoder(kType), options_(args.build.tensor_options) {
    const vtla::ConfigNode& cfg = args.config;
    keys_ = cfg.at("input_keys").as_string_list();
    if (keys_.empty()) throw Error(cfg.at("input_keys").loc().str(), "input_keys: at least one observation key");
    for (const auto& k : keys_)
      if (!(starts_with(k, "images/") || starts_with(k, "tactile/") || k == "state"))
        throw Error(cfg.at("input_keys").loc().str(),
                    "input_keys: '" + k + "' is not an observation tensor key (images/<camera>, tactile/<group> or state)");
    width_ = cfg.at("output_width").as_int();
    pool_ = cfg.at("output").as_string() == "mean";
    forces_ = cfg.at("tactile_form").as_string() == "forces";
    pixels_.unit = cfg.at("pixel_range").as_string() == "unit";
    pixels_.mean = cfg.at("mean").as_float_list();
    pixels_.std = cfg.at("std").as_float_list();
    if (pixels_.mean.size() != pixels_.std.size() || (!pixels_.mean.empty() && pixels_.mean.size() != 3))
      throw Error(cfg.at("mean").loc().str(), "mean and std: both empty, or 3 values each (one per channel); got " +
                                                  std::to_string(pixels_.mean.size()) + " and " +
                                                  std::to_string(pixels_.std.size()));
    for (double s : pixels_.std)
      if (!(s > 0)) throw Error(cfg.at("std").loc().str(), "std: every value must be > 0, got " + std::to_string(s));

    // Relative to the config file that set it (then the config dirs), like every path parameter.
    try {
      path_ = vtla::resolve_config_path(cfg.at("module"), vtla::default_config_dirs());
    } catch (const Error& e) {
      throw e.with_context(std::string(kType) + ": module file");
    }
    jit_ = ts::load_module(path_);
    if (!options_.device().is_meta()) ts::move_floating_state(jit_, options_);
    auto root = register_module("module", std::make_shared<torch::nn::Module>());
    ts::register_jit_state(*root, jit_, options_);
    jit_.train(is_training());
    vtla::nn::apply_init(*this, cfg.at("init"), args.build);
    if (cfg.at("freeze").as_bool()) vtla::nn::freeze(*this);
  }

  std::vector<std::string> input_keys() const override { return keys_; }
  int64_t output_width() const override { return width_; }
  vtla::TactileForm tactile_form(const std::string&) const override {
    return forces_ ? vtla::TactileForm::Forces : vtla::TactileForm::Image;
  }

  // torch::nn::Module's mode and the jit module's (BatchNorm, Dropout in scripted modules) move together.
  void train(bool on) override {
    vtla::Encoder::train(on);
    jit_.train(on);
  }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    if (options_.device().is_meta())
      throw Error(kType, "built on the meta device (parameter counting only): it cannot encode");
    std::vector<torch::Tensor> groups;
    for (const auto& key : keys_) {
      const torch::Tensor* t = nullptr;
      try {
        t = &obs.tensor(key);
      } catch (const Error& e) {
        throw e.with_context(kType);
      }
      const bool image = starts_with(key, "images/") || (starts_with(key, "tactile/") && !forces_);
      torch::Tensor x = image ? ts::image_input(*t, key, pixels_, options_) : ts::raw_input(*t, key, options_);
      c10::IValue result;
      try {
        result = jit_.forward({x});
      } catch (const std::exception& e) {  // c10::Error, torch::jit::JITException
        throw Error(std::string(kType) + ": module " + path_,
                    "input '" + key + "' " + vtla::shape_string(vtla::shape_of(x)) + ": forward() failed: " + ts::torch_message(e));
      }
      torch::Tensor y = ts::output_tokens(result, {path_, key, x.size(0), width_});
      if (y.scalar_type() != options_.dtype().toScalarType()) y = y.to(options_.dtype());
      groups.push_back(pool_ ? y.mean(1, /*keepdim=*/true) : y);
    }
    vtla::Tokens out;
    out.x = groups.size() == 1 ? groups.front() : torch::cat(groups, 1);
    const int64_t b = out.x.size(0), n = out.x.size(1);
    out.valid = torch::ones({b, n}, torch::TensorOptions().dtype(torch::kBool).device(out.x.device()));
    out.ar = torch::zeros({n}, torch::TensorOptions().dtype(torch::kLong).device(out.x.device()));
    out.source = kType;
    return out;
  }

 private:
  torch::TensorOptions options_;
  std::vector<std::string> keys_;
  int64_t width_ = 0;
  bool pool_ = false, forces_ = false;
  ts::PixelConvention pixels_;
  std::string path_;
  torch::jit::Module jit_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("module", "path").required()
        .doc("the torch.jit.save file (.pt); relative to the config file that sets it, then the config dirs"),
    vtla::Param("input_keys", "string_list").def("[images/base]")
        .doc("observation keys (images/<cam>, tactile/<group>, state); each runs through the module on its own, tokens concatenated in this order"),
    vtla::Param("output_width", "int").required().min(1)
        .doc("D: the module returns [B,D] (one token), [B,N,D] (N tokens) or [B,D,h,w] (h*w tokens); checked at encode time"),
    vtla::Param("output", "choice").choices("tokens|mean").def("tokens")
        .doc("tokens: the module's tokens as they are; mean: their mean, one token per input key"),
    vtla::Param("pixel_range", "choice").choices("signed|unit").def("signed")
        .doc("images reach the module as float [B,3,H,W] in [-1,1] (signed, the policy's convention) or [0,1] (unit)"),
    vtla::Param("mean", "float_list").def("[]").doc("per-channel mean subtracted after pixel_range ([] = none; 3 values)"),
    vtla::Param("std", "float_list").def("[]").doc("per-channel std divided by after the mean ([] = none; 3 values > 0)"),
    vtla::Param("tactile_form", "choice").choices("image|forces").def("image")
        .doc("tactile keys: the rendered tactile image [B,3,S,S] (treated like a camera) or the raw forces [B,n,3] in newtons"),
    vtla::Param("freeze", "bool").def("false").doc("stop gradients to every parameter"),
    vtla::Param("init", "path").def("scratch")
        .doc("scratch: the module file's own weights; or a safetensors file in this block's names (module.<jit name>) loaded over them"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, TorchScriptEncoder>(
        kType, "1.0.0", "a TorchScript module (torch.jit.save) as an encoder; its parameters train, save and load with the policy",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("torchscript", kFactories)
