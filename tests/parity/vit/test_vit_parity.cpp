// encoder.vit vs the PyTorch twins and torchvision: the same weights (in HF CLIP, HF SigLIP,
// the plugin's own, or torchvision names, loaded through load_weights) and the same images give
// the same tokens. Tolerance: max abs error <= 1e-4 in fp32.
#include <gtest/gtest.h>

#include <iostream>

#include <torch/torch.h>

#include "plugin_fixture.hpp"
#include "vtla/core/tensor_io.hpp"

namespace {

constexpr double kTol = 1e-4;

std::string dir() { return std::string(VTLA_FIXTURES_DIR) + "/parity/vit/"; }

vtla::Observation inputs() {
  vtla::TensorMap in = vtla::load_tensors(dir() + "inputs.safetensors");
  vtla::Observation obs;
  obs.images["images/base"] = in.at("images/base");  // uint8 [2,32,32,3]
  obs.images["images/wrist"] = in.at("images/wrist");  // float [2,3,32,32]
  return obs;
}

std::string block(const std::string& flavour, const std::string& extra) {
  return "type: encoder.vit\nflavour: " + flavour +
         "\ninputs: [images/base, images/wrist]\nimage_size: 32\npatch_size: 8\nwidth: 32\ndepth: 2\nheads: 2\n"
         "mlp_dim: 64\n" + extra;
}

// Loads `weights` into the block, encodes the fixture images and compares with outputs[expected].
double error_of_case(const std::string& yaml, const std::string& weights, const std::string& expected) {
  auto enc = vtla::test::make<vtla::Encoder>(yaml);
  enc->eval();
  enc->load_weights(vtla::load_tensors(dir() + weights + "_weights.safetensors"));
  torch::NoGradGuard no_grad;
  torch::Tensor got = enc->encode(inputs()).x;
  torch::Tensor want = vtla::load_tensors(dir() + "outputs.safetensors").at(expected);
  EXPECT_EQ(got.sizes(), want.sizes()) << expected;
  if (got.sizes() != want.sizes()) return 1e9;
  const double err = (got - want).abs().max().item<double>();
  std::cout << "[parity] " << expected << ": max abs error " << err << "\n";
  return err;
}

}  // namespace

TEST(VitParity, ClipFromHfClipNames) {
  EXPECT_LE(error_of_case(block("clip", "projection: 16\n"), "clip", "clip"), kTol);
}

TEST(VitParity, SiglipFromHfSiglipNames) {
  EXPECT_LE(error_of_case(block("siglip", ""), "siglip", "siglip"), kTol);
}

TEST(VitParity, SiglipMapHead) {
  EXPECT_LE(error_of_case(block("siglip", "pooling: map\nprojection: 48\n"), "siglip_map", "siglip_map"), kTol);
}

TEST(VitParity, TacSensorRowAndUniversal) {
  EXPECT_LE(error_of_case(block("tac", "pooling: cls\nsensor: paxini_hand\n"), "tac", "tac/paxini_hand"), kTol);
  EXPECT_LE(error_of_case(block("tac", "pooling: cls\nsensor: universal\n"), "tac", "tac/universal"), kTol);
}

TEST(VitParity, TorchvisionVisionTransformer) {
  // torchvision's architecture = flavour clip with these overrides; its state_dict loads as saved.
  EXPECT_LE(error_of_case(block("clip", "activation: gelu\npre_norm: false\nlayer_norm_eps: 1e-6\npatch_bias: true\n"),
                          "torchvision", "torchvision"),
            kTol);
}
