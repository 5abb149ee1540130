// Parity of the Diffusion Policy plugins with their PyTorch twins (tests/parity/twins/dp.py; fixtures
// from make_fixtures.py): encoder.resnet features, the UNet's epsilon prediction, the DDPM loss at
// fixed noise/time, the squaredcos_cap_v2 schedule and a full 8-step DDIM sample.
// Tolerance: max abs error <= 1e-4 in fp32.
#include <gtest/gtest.h>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/types.h>

#include "noise_schedule.hpp"
#include "unet1d.hpp"

#include "plugin_fixture.hpp"
#include "vtla/core/tensor_io.hpp"

namespace {

constexpr double kTol = 1e-4;
const std::string kDir = std::string(VTLA_FIXTURES_DIR) + "/parity/dp/";

double max_abs(const torch::Tensor& a, const torch::Tensor& b) {
  EXPECT_EQ(a.sizes(), b.sizes());
  return (a.to(torch::kDouble) - b.to(torch::kDouble)).abs().max().item<double>();
}

vtla::TensorMap with_prefix(const vtla::TensorMap& all, const std::string& from, const std::string& to) {
  vtla::TensorMap out;
  for (const auto& [k, v] : all)
    if (k.rfind(from, 0) == 0) out[to + k.substr(from.size())] = v;
  return out;
}

TEST(DpParity, ResNetFeaturesFromTorchvisionNames) {
  const vtla::TensorMap f = vtla::load_tensors(kDir + "resnet.safetensors");
  auto enc = vtla::test::make<vtla::Encoder>(
      "type: encoder.resnet\ninputs: [images/base]\nimage_size: 64\nwidth: 4\ngroup_size: 4\nnum_keypoints: 8\n"
      "out_width: 8");
  // The backbone comes under torchvision's names, the keypoints and projection under the plugin's.
  vtla::TensorMap w = with_prefix(f, "tv.", "cameras.0.backbone.");
  for (const auto& [k, v] : with_prefix(f, "own.", "cameras.0.")) w[k] = v;
  enc->load_state_dict(w, /*strict=*/true);
  enc->eval();
  vtla::Observation obs;
  obs.images["images/base"] = f.at("image");
  torch::NoGradGuard no_grad;
  const vtla::Tokens tok = enc->encode(obs);
  ASSERT_EQ(tok.x.sizes(), (std::vector<int64_t>{2, 1, 8}));
  const double err = max_abs(tok.x.select(1, 0), f.at("features"));
  std::cout << "encoder.resnet max abs error " << err << "\n";
  EXPECT_LE(err, kTol);
}

class UnetParity : public ::testing::Test {
 protected:
  void SetUp() override {
    f = vtla::load_tensors(kDir + "unet.safetensors");
    head = vtla::test::make<vtla::ActionHead>(
        "type: action_head.diffusion\nhorizon: 8\naction_dim: 4\nglobal_cond_dim: 6\ndown_dims: [16, 32]\n"
        "kernel_size: 5\nn_groups: 8\ndiffusion_step_embed_dim: 16\ntrain_steps: 100\nsample_steps: 8");
    head->load_state_dict(with_prefix(f, "w.", ""), /*strict=*/true);
    head->eval();
    ctx.global = f.at("cond");
  }
  vtla::TensorMap f;
  std::shared_ptr<vtla::ActionHead> head;
  vtla::Context ctx;
  torch::Generator rng = at::detail::createCPUGenerator(0);
};

TEST_F(UnetParity, DdpmLossAtFixedNoiseAndTime) {
  ctx.extra["noise"] = f.at("noise");
  ctx.extra["time"] = f.at("t");
  torch::NoGradGuard no_grad;
  const double err = max_abs(head->loss(ctx, {}, f.at("actions"), rng).reshape({1}), f.at("loss"));
  std::cout << "diffusion loss abs error " << err << "\n";
  EXPECT_LE(err, kTol);
}

TEST(DpParity, UnetEpsilonAtFixedInputs) {
  // The plugin's UNet class itself (compiled into this test), loaded from DP's names.
  const vtla::TensorMap f = vtla::load_tensors(kDir + "unet.safetensors");
  vtla::dp::UnetConfig cfg;
  cfg.action_dim = 4;
  cfg.global_cond_dim = 6;
  cfg.down_dims = {16, 32};
  cfg.step_embed_dim = 16;
  vtla::BuildOptions build;
  vtla::nn::ParamFactory pf(build);
  vtla::dp::ConditionalUnet1D unet(pf, cfg);
  const vtla::TensorMap w = with_prefix(f, "w.", "");
  torch::NoGradGuard no_grad;
  size_t loaded = 0;
  for (auto& p : unet.named_parameters()) {
    ASSERT_TRUE(w.count(p.key())) << p.key();
    p.value().copy_(w.at(p.key()));
    ++loaded;
  }
  EXPECT_EQ(loaded, w.size());
  const double err = max_abs(unet.forward(f.at("x_t"), f.at("t"), f.at("cond")), f.at("eps"));
  std::cout << "ConditionalUnet1D epsilon max abs error " << err << "\n";
  EXPECT_LE(err, kTol);
}

TEST(DpParity, SquaredcosCapV2Schedule) {
  const vtla::TensorMap f = vtla::load_tensors(kDir + "unet.safetensors");
  const vtla::dp::NoiseSchedule schedule(100);
  const double err = max_abs(schedule.alphas_cumprod(), f.at("alphas_cumprod"));
  EXPECT_LE(err, 1e-7);
  EXPECT_EQ(schedule.ddim_timesteps(8), (std::vector<int64_t>{84, 72, 60, 48, 36, 24, 12, 0}));
}

TEST_F(UnetParity, DdimSampleUnderFixedNoise) {
  ctx.extra["noise"] = f.at("sample_noise");
  torch::NoGradGuard no_grad;
  const torch::Tensor s = head->sample(ctx, {}, rng, 0);  // 0 -> sample_steps (8)
  const double err = max_abs(s, f.at("sample"));
  std::cout << "DDIM 8-step sample max abs error " << err << "\n";
  EXPECT_LE(err, kTol);
  EXPECT_LE(s.abs().max().item<double>(), 1.0 + 1e-5);  // the final step returns the clipped x0
}

}  // namespace
