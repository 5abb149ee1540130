// CLIP, SigLIP, the tri-modal loss and the cross-sensor BCE against the PyTorch twins: on the
// same float64 inputs the loss and the gradient of every input and parameter agree within 1e-5
// (max abs error); plus the shape errors and the logit-scale clamp.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/train/contrastive.hpp"

namespace vtla::train {
namespace {

constexpr double kTol = 1e-5;

const TensorMap& fixture() {
  static const TensorMap t = load_tensors(std::string(VTLA_FIXTURES_DIR) + "/parity/contrastive/cases.safetensors");
  return t;
}

torch::Tensor in(const std::string& name) { return fixture().at("in/" + name).clone(); }
torch::Tensor scalar(const std::string& name) { return in(name).reshape({}); }

using Leaves = std::map<std::string, torch::Tensor>;

// Runs `loss` on fresh leaves and compares its value and every leaf's gradient with the twin's.
void expect_case(const std::string& name, Leaves leaves, const std::function<torch::Tensor(Leaves&)>& loss) {
  for (auto& [k, v] : leaves) v = v.detach().clone().to(torch::kDouble).requires_grad_(true);
  torch::Tensor value = loss(leaves);
  value.backward();
  const torch::Tensor want = fixture().at(name + "/loss");
  EXPECT_LE(std::abs(value.item<double>() - want.item<double>()), kTol) << name << ": loss " << value.item<double>()
                                                                         << " vs " << want.item<double>();
  for (auto& [k, v] : leaves) {
    ASSERT_TRUE(v.grad().defined()) << name << ": no gradient for " << k;
    const torch::Tensor want_grad = fixture().at(name + "/grad/" + k).reshape(v.sizes());
    const double err = (v.grad() - want_grad).abs().max().item<double>();
    EXPECT_LE(err, kTol) << name << ": gradient of " << k << " differs by " << err;
  }
}

TEST(ContrastiveParity, InfoNceOneDirection) {
  expect_case("info_nce", {{"a", in("a")}, {"b", in("b")}, {"scale", scalar("clip_scale")}},
              [](Leaves& x) { return info_nce(x["a"], x["b"], x["scale"]); });
}

TEST(ContrastiveParity, ClipSymmetricInfoNce) {
  expect_case("clip", {{"a", in("a")}, {"b", in("b")}, {"scale", scalar("clip_scale")}},
              [](Leaves& x) { return clip_loss(x["a"], x["b"], x["scale"]); });
}

TEST(ContrastiveParity, SiglipAtItsInitialisationAndAfter) {
  expect_case("siglip_init", {{"a", in("a")}, {"b", in("b")}, {"t", scalar("siglip_t_init")}, {"bias", scalar("siglip_b_init")}},
              [](Leaves& x) { return siglip_loss(x["a"], x["b"], x["t"], x["bias"]); });
  expect_case("siglip", {{"a", in("a")}, {"b", in("b")}, {"t", scalar("siglip_t")}, {"bias", scalar("siglip_b")}},
              [](Leaves& x) { return siglip_loss(x["a"], x["b"], x["t"], x["bias"]); });
}

TEST(ContrastiveParity, TriModalWithItsAlphaWeights) {
  const Leaves leaves = {{"v", in("a")}, {"l", in("b")}, {"t", in("t")}, {"scale", scalar("clip_scale")}};
  expect_case("trimodal_default", leaves, [](Leaves& x) { return trimodal_loss(x["v"], x["l"], x["t"], x["scale"]); });
  expect_case("trimodal_weighted", leaves, [](Leaves& x) {
    return trimodal_loss(x["v"], x["l"], x["t"], x["scale"], TriModalWeights{0.5, 0.7, 0.3});
  });
}

TEST(ContrastiveParity, CrossSensorMatchingBce) {
  torch::nn::Linear head(torch::nn::LinearOptions(8, 1));
  head->to(torch::kDouble);
  expect_case("cross_sensor", {{"anchor", in("a")}, {"candidate", in("t")}, {"w", in("head_weight")}, {"bias", in("head_bias")}},
              [&](Leaves& x) {
                // The twin's head parameters are leaves too: route them through the module.
                head->weight = x["w"];
                head->bias = x["bias"];
                return cross_sensor_bce(x["anchor"], x["candidate"], in("labels"), head);
              });
}

TEST(Contrastive, InitialTemperaturesAreTheRecipes) {
  EXPECT_NEAR(std::exp(kClipLogitScaleInit), 1 / 0.07, 1e-9);
  EXPECT_NEAR(std::exp(kClipLogitScaleMax), 100.0, 1e-9);
  EXPECT_NEAR(std::exp(kSiglipTemperatureInit), 10.0, 1e-9);
  torch::Tensor s = torch::tensor(7.0).requires_grad_(true);
  clamp_logit_scale_(s);
  EXPECT_NEAR(s.item<double>(), kClipLogitScaleMax, 1e-6);
  EXPECT_TRUE(s.requires_grad());
}

TEST(Contrastive, ShapeErrorsNameTheShapes) {
  const torch::Tensor a = torch::randn({4, 8}), b = torch::randn({3, 8}), s = torch::tensor(2.0);
  try {
    clip_loss(a, b, s);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("[4, 8] and [3, 8]"), std::string::npos) << e.what();
  }
  torch::nn::Linear head(torch::nn::LinearOptions(5, 1));
  EXPECT_THROW(cross_sensor_bce(a, a, torch::ones({4}), head), Error);
  EXPECT_THROW(cross_sensor_bce(a, a, torch::ones({3}), head), Error);
  EXPECT_THROW(siglip_loss(a, a, torch::ones({2}), s), Error);
}

}  // namespace
}  // namespace vtla::train
