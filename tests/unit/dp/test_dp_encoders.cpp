// encoder.resnet and encoder.state: shapes, token contract, errors naming keys and shapes, meta
// construction at DP size, freezing, gradients, and init from torchvision-named weights.
#include <gtest/gtest.h>

#include <filesystem>

#include <torch/types.h>

#include "dp_test_util.hpp"
#include "error_of.hpp"
#include "plugin_fixture.hpp"
#include "vtla/core/tensor_io.hpp"

namespace {

using vtla::test::error_of;
using vtla::test::make;

const char* kTinyResnet =
    "type: encoder.resnet\ninputs: [images/base, images/wrist]\nimage_size: 64\nwidth: 8\ngroup_size: 4\n"
    "num_keypoints: 8\nout_width: 12\n";

vtla::Observation two_cameras(int64_t b, int64_t size = 64) {
  vtla::Observation obs;
  obs.images["images/base"] = torch::randint(0, 256, {b, size, size, 3}, torch::kByte);
  obs.images["images/wrist"] = torch::rand({b, 3, size, size}) * 2 - 1;
  return obs;
}

TEST(ResNetEncoder, OneTokenPerCameraUint8AndFloat) {
  auto enc = make<vtla::Encoder>(kTinyResnet);
  EXPECT_EQ(enc->input_keys(), (std::vector<std::string>{"images/base", "images/wrist"}));
  EXPECT_EQ(enc->output_width(), 12);
  const vtla::Tokens tok = enc->encode(two_cameras(3));
  tok.check();
  EXPECT_EQ(tok.x.sizes(), (std::vector<int64_t>{3, 2, 12}));
  EXPECT_TRUE(tok.valid.all().item<bool>());
  EXPECT_EQ(tok.ar.sizes(), (std::vector<int64_t>{2}));
  EXPECT_EQ(tok.ar.sum().item<int64_t>(), 0);
}

TEST(ResNetEncoder, OneNetworkPerKeyUnlessShared) {
  auto own = make<vtla::Encoder>(kTinyResnet);
  auto shared = make<vtla::Encoder>(std::string(kTinyResnet) + "share_weights: true\n");
  EXPECT_EQ(own->parameter_count(), 2 * shared->parameter_count());
  EXPECT_TRUE(own->state_dict().count("cameras.1.backbone.layer4.1.bn2.weight"));
  EXPECT_FALSE(shared->state_dict().count("cameras.1.backbone.conv1.weight"));
}

TEST(ResNetEncoder, ErrorsNameKeyAndShapes) {
  auto enc = make<vtla::Encoder>(kTinyResnet);
  vtla::Observation obs = two_cameras(2);
  obs.images["images/base"] = torch::zeros({2, 32, 32, 3}, torch::kByte);
  std::string msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("images/base"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[2, 32, 32, 3]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[B,64,64,3]"), std::string::npos) << msg;

  obs = two_cameras(2);
  obs.images["images/wrist"] = torch::zeros({2, 64, 64, 3});  // float but channels-last
  msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("images/wrist"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[2, 64, 64, 3]"), std::string::npos) << msg;

  obs = two_cameras(2);
  obs.images.erase("images/wrist");
  msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("images/wrist"), std::string::npos) << msg;

  obs = two_cameras(2);
  obs.images["images/wrist"][0][0][0][0] = NAN;
  msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;

  msg = error_of([&] { make<vtla::Encoder>("type: encoder.resnet\nwidth: 24\n"); });
  EXPECT_NE(msg.find("group_size"), std::string::npos) << msg;
}

TEST(ResNetEncoder, DpSizeOnMetaMatchesTorchvisionCount) {
  auto enc = make<vtla::Encoder>("type: encoder.resnet\ninputs: [images/base, images/wrist]\n",
                                 vtla::test::cpu_build(0, /*meta=*/true));
  // Per camera: torchvision resnet18 without fc (11,176,512; GroupNorm has BatchNorm's affine
  // parameters) + keypoint conv 512*32+32 + Linear(64, 64); the twin counts 11,197,088.
  EXPECT_EQ(enc->parameter_count(), 2 * 11197088);
  EXPECT_TRUE(enc->state_dict().at("cameras.0.backbone.conv1.weight").is_meta());
}

TEST(ResNetEncoder, FreezeAndGradients) {
  auto frozen = make<vtla::Encoder>(std::string(kTinyResnet) + "freeze: true\n");
  vtla::test::expect_all_frozen(*frozen);
  EXPECT_EQ(frozen->parameter_count(/*trainable_only=*/true), 0);

  auto enc = make<vtla::Encoder>(kTinyResnet);
  enc->encode(two_cameras(2)).x.pow(2).sum().backward();
  vtla::test::expect_grad_everywhere(*enc);
}

TEST(ResNetEncoder, InitFromTorchvisionNamesFillsEveryBackbone) {
  auto source = make<vtla::Encoder>(std::string(kTinyResnet) + "share_weights: true\n", vtla::test::cpu_build(7));
  vtla::TensorMap tv;  // torchvision names: conv1.weight, layer1.0.bn1.bias, ... plus an fc to ignore
  for (const auto& [k, v] : source->state_dict())
    if (k.rfind("cameras.0.backbone.", 0) == 0) tv[k.substr(19)] = v;
  tv["fc.weight"] = torch::zeros({1000, 32});
  tv["fc.bias"] = torch::zeros({1000});
  const auto path = (std::filesystem::temp_directory_path() / "vtla_test_resnet_tv.safetensors").string();
  vtla::save_tensors(path, tv);
  auto enc = make<vtla::Encoder>(std::string(kTinyResnet) + "init: " + path + "\n");
  const vtla::TensorMap sd = enc->state_dict();
  for (const char* cam : {"cameras.0.", "cameras.1."})
    EXPECT_TRUE(torch::equal(sd.at(std::string(cam) + "backbone.layer3.1.conv2.weight"), tv.at("layer3.1.conv2.weight")));
  std::filesystem::remove(path);
}

TEST(StateEncoder, OneTokenWithConfiguredAr) {
  auto enc = make<vtla::Encoder>("type: encoder.state\nstate_dim: 7\nwidth: 16\nar: 1\n");
  EXPECT_EQ(enc->input_keys(), std::vector<std::string>{"state"});
  vtla::Observation obs;
  obs.state = torch::randn({4, 7});
  const vtla::Tokens tok = enc->encode(obs);
  tok.check();
  EXPECT_EQ(tok.x.sizes(), (std::vector<int64_t>{4, 1, 16}));
  EXPECT_EQ(tok.ar.item<int64_t>(), 1);
  EXPECT_TRUE(tok.valid.all().item<bool>());
  EXPECT_EQ(enc->parameter_count(), 7 * 16 + 16);
  tok.x.sum().backward();
  vtla::test::expect_grad_everywhere(*enc);
}

TEST(StateEncoder, ErrorsNameStateAndShapesOrIndex) {
  auto enc = make<vtla::Encoder>("type: encoder.state\nstate_dim: 7\n");
  vtla::Observation obs;
  std::string msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("'state'"), std::string::npos) << msg;

  obs.state = torch::randn({2, 5});
  msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("[B,7]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[2, 5]"), std::string::npos) << msg;

  obs.state = torch::randn({2, 7});
  obs.state[1][3] = NAN;
  obs.state[1][5] = INFINITY;
  msg = error_of([&] { enc->encode(obs); });
  EXPECT_NE(msg.find("state"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[1, 3]"), std::string::npos) << msg;

  EXPECT_NE(error_of([] { make<vtla::Encoder>("type: encoder.state\n"); }).find("state_dim"), std::string::npos);
  auto frozen = make<vtla::Encoder>("type: encoder.state\nstate_dim: 3\nfreeze: true\n");
  vtla::test::expect_all_frozen(*frozen);
}

}  // namespace
