// A test plugin, `encoder.test_tactile_probe`: reads one tactile key in the form its `form` names
// (raw forces [B,n,3] or the tactile image [B,3,S,S]), refuses any other shape, and keeps a copy
// of the last tensor it received under its `probe` name, which tests read through the exported
// vtla_test_probe_seen(). Its one token is a Linear map of the input's mean and max, so the policy
// around it really depends on what it saw.
#include <map>
#include <mutex>
#include <string>

#include <torch/torch.h>

#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/layers.hpp"
#include "vtla/nn/param_factory.hpp"

namespace {

std::mutex g_mu;
std::map<std::string, torch::Tensor>& seen() {
  static std::map<std::string, torch::Tensor> m;
  return m;
}

class TactileProbe : public vtla::Encoder {
 public:
  explicit TactileProbe(const vtla::PluginArgs& args)
      : vtla::Encoder("TactileProbe"),
        key_(args.config.at("key").as_string()),
        probe_(args.config.at("probe").as_string()),
        forces_(args.config.at("form").as_string() == "forces"),
        taxels_(args.config.at("taxels").as_int()),
        image_size_(args.config.at("image_size").as_int()) {
    vtla::nn::ParamFactory pf(args.build);
    proj_ = register_module("proj", std::make_shared<vtla::nn::Linear>(pf, 2, args.config.at("width").as_int()));
  }

  std::vector<std::string> input_keys() const override { return {key_}; }
  int64_t output_width() const override { return proj_->out_features; }
  vtla::TactileForm tactile_form(const std::string& key) const override {
    return key == key_ && forces_ ? vtla::TactileForm::Forces : vtla::TactileForm::Image;
  }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    const torch::Tensor& x = obs.tensor(key_);
    const bool ok = forces_ ? x.dim() == 3 && x.size(1) == taxels_ && x.size(2) == 3
                            : x.dim() == 4 && x.size(1) == 3 && x.size(2) == image_size_ && x.size(3) == image_size_;
    if (!ok)
      throw vtla::Error("encoder.test_tactile_probe '" + probe_ + "'",
                        "'" + key_ + "' should be " +
                            (forces_ ? "raw forces [B," + std::to_string(taxels_) + ",3]"
                                     : "a tactile image [B,3," + std::to_string(image_size_) + "," + std::to_string(image_size_) + "]") +
                            ", got " + vtla::shape_string(vtla::shape_of(x)));
    {
      std::lock_guard<std::mutex> lock(g_mu);
      seen()[probe_] = x.detach().clone();
    }
    const torch::Tensor flat = x.to(torch::kFloat32).reshape({x.size(0), -1});
    const torch::Tensor stats = torch::stack({flat.mean(1), std::get<0>(flat.max(1))}, 1);
    vtla::Tokens t;
    t.x = proj_->forward(stats).unsqueeze(1);
    t.valid = torch::ones({x.size(0), 1}, torch::kBool);
    t.ar = torch::zeros({1}, torch::kInt32);
    t.source = "encoder.test_tactile_probe(" + probe_ + ")";
    return t;
  }

 private:
  std::string key_, probe_;
  bool forces_;
  int64_t taxels_, image_size_;
  std::shared_ptr<vtla::nn::Linear> proj_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("key", "string").def("tactile/gripper").doc("the tactile key read"),
    vtla::Param("form", "choice").choices("forces|image").def("forces").doc("raw forces or the rendered tactile image"),
    vtla::Param("probe", "string").required().doc("name the last input is kept under"),
    vtla::Param("taxels", "int").def("0").doc("forces: the expected taxel count"),
    vtla::Param("image_size", "int").def("0").doc("image: the expected size S"),
    vtla::Param("width", "int").def("64").min(1).doc("token width"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, TactileProbe>("encoder.test_tactile_probe", "1.0.0",
                                                    "records the tactile input it receives (tests)", kParams),
};

}  // namespace

// The last tensor the probe named `probe` received (a torch::Tensor*, null before any), for tests
// that run the plugin through the registry.
VTLA_PLUGIN_EXPORT const void* vtla_test_probe_seen(const char* probe) noexcept {
  std::lock_guard<std::mutex> lock(g_mu);
  auto it = seen().find(probe);
  return it == seen().end() ? nullptr : &it->second;
}

VTLA_DEFINE_PLUGIN("test_tactile_probe", kFactories)
