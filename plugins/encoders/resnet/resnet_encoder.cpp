// encoder.resnet: Diffusion Policy's observation encoder. Per camera: ResNet-18 (GroupNorm) trunk
// -> spatial-softmax keypoints -> Linear to out_width; one token per camera.
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "resnet18_gn.hpp"
#include "spatial_softmax.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/nn/init_weights.hpp"
#include "vtla/nn/layers.hpp"

namespace {

using vtla::Error;
constexpr const char* kType = "encoder.resnet";

// One camera's network; state-dict names cameras.N.{backbone.*, keypoints.*, proj.*}.
class CameraNet : public torch::nn::Module {
 public:
  CameraNet(vtla::nn::ParamFactory& pf, int64_t width, int64_t group_size, int64_t num_kp, int64_t out_width) {
    backbone = register_module("backbone", std::make_shared<vtla::dp::ResNet18GN>(pf, width, group_size));
    keypoints = register_module("keypoints", std::make_shared<vtla::dp::SpatialSoftmax>(pf, backbone->out_channels(), num_kp));
    proj = register_module("proj", std::make_shared<vtla::nn::Linear>(pf, 2 * num_kp, out_width));
  }
  torch::Tensor forward(const torch::Tensor& image) const {
    return proj->forward(keypoints->forward(backbone->forward(image)));
  }
  std::shared_ptr<vtla::dp::ResNet18GN> backbone;
  std::shared_ptr<vtla::dp::SpatialSoftmax> keypoints;
  std::shared_ptr<vtla::nn::Linear> proj;
};

class ResNetEncoder : public vtla::Encoder {
 public:
  explicit ResNetEncoder(const vtla::PluginArgs& args) : vtla::Encoder(kType), options_(args.build.tensor_options) {
    const vtla::ConfigNode& cfg = args.config;
    inputs_ = cfg.at("inputs").as_string_list();
    if (inputs_.empty()) throw Error(cfg.at("inputs").loc().str(), "inputs: at least one observation key");
    image_size_ = cfg.at("image_size").as_int();
    out_width_ = cfg.at("out_width").as_int();
    const int64_t width = cfg.at("width").as_int();
    const int64_t group_size = cfg.at("group_size").as_int();
    if (width % group_size != 0)
      throw Error(cfg.at("group_size").loc().str(), "width " + std::to_string(width) +
                                                        " is not a multiple of group_size " + std::to_string(group_size) +
                                                        " (GroupNorm needs channels / group_size groups)");
    const int64_t num_kp = cfg.at("num_keypoints").as_int();
    const bool share = cfg.at("share_weights").as_bool();
    auto cameras = register_module("cameras", std::make_shared<torch::nn::Module>());
    const size_t n_nets = share ? 1 : inputs_.size();
    vtla::nn::ParamFactory root(args.build);
    for (size_t i = 0; i < n_nets; ++i) {
      vtla::nn::ParamFactory pf(root.child_build(i));
      nets_.push_back(cameras->register_module(std::to_string(i),
                                               std::make_shared<CameraNet>(pf, width, group_size, num_kp, out_width_)));
    }
    vtla::nn::apply_init(*this, cfg.at("init"), args.build, [&](const vtla::TensorMap& t) { return from_torchvision(t); });
    if (cfg.at("freeze").as_bool()) vtla::nn::freeze(*this);
  }

  std::vector<std::string> input_keys() const override { return inputs_; }
  int64_t output_width() const override { return out_width_; }

  vtla::Tokens encode(const vtla::Observation& obs) override {
    std::vector<torch::Tensor> tokens;
    for (size_t i = 0; i < inputs_.size(); ++i) {
      const CameraNet& net = *nets_[nets_.size() == 1 ? 0 : i];
      tokens.push_back(net.forward(image(obs, inputs_[i])));
    }
    vtla::Tokens out;
    out.x = torch::stack(tokens, 1);
    const int64_t b = out.x.size(0), n = out.x.size(1);
    out.valid = torch::ones({b, n}, torch::TensorOptions().dtype(torch::kBool).device(out.x.device()));
    out.ar = torch::zeros({n}, torch::TensorOptions().dtype(torch::kLong).device(out.x.device()));
    out.source = kType;
    return out;
  }

 private:
  // uint8 [B,H,W,3] -> [-1,1] float [B,3,H,W]; float [B,3,H,W] is taken as already in [-1,1].
  torch::Tensor image(const vtla::Observation& obs, const std::string& key) const {
    const torch::Tensor* t = nullptr;
    try {
      t = &obs.tensor(key);
    } catch (const Error& e) {
      throw e.with_context(kType);
    }
    const std::string s = std::to_string(image_size_);
    const std::string expected = "uint8 [B," + s + "," + s + ",3] or float [B,3," + s + "," + s + "]";
    const bool is_u8 = t->scalar_type() == torch::kByte;
    const bool ok = t->dim() == 4 &&
                    (is_u8 ? (t->size(1) == image_size_ && t->size(2) == image_size_ && t->size(3) == 3)
                           : (t->is_floating_point() && t->size(1) == 3 && t->size(2) == image_size_ &&
                              t->size(3) == image_size_));
    if (!ok)
      throw Error(kType, "observation '" + key + "': expected " + expected + ", got " +
                             std::string(t->is_floating_point() ? "float " : is_u8 ? "uint8 " : "other dtype ") +
                             vtla::shape_string(vtla::shape_of(*t)));
    torch::Tensor x = t->to(options_.device());
    if (is_u8) return x.permute({0, 3, 1, 2}).to(options_.dtype()) / 255.0 * 2.0 - 1.0;
    if (!torch::isfinite(x).all().item<bool>())
      throw Error(kType, "observation '" + key + "' " + vtla::shape_string(vtla::shape_of(*t)) + " has NaN or Inf values");
    return x.to(options_.dtype());
  }

  // A torchvision-layout resnet18 file (conv1.weight, layer1.0.bn1.bias, ...; fc.* dropped) goes
  // into every camera's backbone; files in this plugin's own names pass through unchanged.
  vtla::TensorMap from_torchvision(const vtla::TensorMap& in) const {
    if (in.count("conv1.weight") == 0) return in;
    vtla::TensorMap own = state_dict();
    vtla::TensorMap out;
    for (size_t i = 0; i < nets_.size(); ++i) {
      const std::string prefix = "cameras." + std::to_string(i) + ".";
      for (const auto& [name, t] : in)
        if (name.rfind("fc.", 0) != 0) out[prefix + "backbone." + name] = t;
      for (const auto& [name, t] : own)  // keypoints and proj keep their seeded values
        if (name.rfind(prefix + "backbone.", 0) != 0 && name.rfind(prefix, 0) == 0) out[name] = t;
    }
    return out;
  }

  torch::TensorOptions options_;
  std::vector<std::string> inputs_;
  int64_t image_size_ = 0, out_width_ = 0;
  std::vector<std::shared_ptr<CameraNet>> nets_;
};

constexpr VtlaParamSpec kParams[] = {
    vtla::Param("inputs", "string_list").def("[images/base]")
        .doc("observation image keys; one token per key, in this order"),
    vtla::Param("share_weights", "bool").def("false")
        .doc("false: one network per input key (Diffusion Policy); true: one network applied to every key"),
    vtla::Param("image_size", "int").def("96").min(32)
        .doc("expected square image side in pixels; other sizes are an Error naming the key and shapes"),
    vtla::Param("width", "int").def("64").min(1)
        .doc("stage-1 channels; stages have width x (1,2,4,8); 64 is torchvision's resnet18"),
    vtla::Param("group_size", "int").def("16").min(1)
        .doc("channels per GroupNorm group (DP's replace_bn_with_gn: groups = channels / 16)"),
    vtla::Param("num_keypoints", "int").def("32").min(1)
        .doc("spatial-softmax keypoints K; features per camera = 2K before the projection"),
    vtla::Param("out_width", "int").def("64").min(1).doc("token width after the Linear(2K, out_width) projection"),
    vtla::Param("freeze", "bool").def("false").doc("stop gradients to every parameter"),
    vtla::Param("init", "path").def("scratch")
        .doc("scratch, or a safetensors file in this plugin's names or torchvision resnet18 names (loaded into every backbone)"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::Encoder, ResNetEncoder>(
        kType, "1.0.0", "Diffusion Policy image encoder: ResNet-18 (GroupNorm) + spatial softmax + Linear, one token per camera",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("resnet", kFactories)
