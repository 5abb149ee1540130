// fusion.prefix_transformer + action_head.flow_matching against the openpi-style twin, which runs
// ONE joint forward over [prefix ++ suffix] with the full pi0 mask and no cache. Same weights,
// same inputs; tolerance: max abs error <= 1e-4 in fp32 for every output.
#include <gtest/gtest.h>

#include <string>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "flow_matching_head.hpp"
#include "plugin_fixture.hpp"
#include "vtla/core/param_schema.hpp"
#include "vtla/core/tensor_io.hpp"

namespace {

constexpr double kTol = 1e-4;
const std::string kDir = std::string(VTLA_FIXTURES_DIR) + "/parity/pi0/";

struct Pi0Parity : ::testing::Test {
  vtla::TensorMap io = vtla::load_tensors(kDir + "io.safetensors");
  std::shared_ptr<vtla::Fusion> fusion;
  std::shared_ptr<vtla::heads::FlowMatchingHead> head;
  std::vector<vtla::Tokens> groups;

  void SetUp() override {
    fusion = vtla::test::make<vtla::Fusion>(
        "type: fusion.prefix_transformer\nwidth: 48\ndepth: 2\nmlp_dim: 64\nheads: 2\nkv_heads: 1\nhead_dim: 16\n");
    fusion->load_state_dict(vtla::load_tensors(kDir + "fusion_weights.safetensors"));
    auto schema = vtla::test::registry().schema_of(vtla::heads::FlowMatchingHead::kType);
    vtla::ConfigNode cfg = vtla::check_params(
        vtla::parse_yaml("horizon: 4\naction_dim: 3\nstate_dim: 5\nwidth: 32\ndepth: 2\nmlp_dim: 48\nheads: 2\n"
                         "kv_heads: 1\nhead_dim: 16\n"),
        *schema);
    head = std::make_shared<vtla::heads::FlowMatchingHead>(
        vtla::PluginArgs{cfg, vtla::test::cpu_build(), nullptr, vtla::heads::FlowMatchingHead::kType});
    head->load_state_dict(vtla::load_tensors(kDir + "head_weights.safetensors"));
    fusion->eval();
    head->eval();
    groups = {{io.at("img_x"), io.at("img_valid"), io.at("img_ar"), "images/base"},
              {io.at("lang_x"), io.at("lang_valid"), io.at("lang_ar"), "prompt"}};
  }
  double err(const torch::Tensor& a, const std::string& name) {
    return (a - io.at(name)).abs().max().item<double>();
  }
};

}  // namespace

// The cache of one prefix pass equals the prefix K/V of the twin's joint forward (suffix present):
// the prefix never sees the suffix. Compared at valid tokens: an invalid query attends to nothing
// (the SDK's attention gives zeros, openpi's a uniform average), which no valid token or action
// ever reads.
TEST_F(Pi0Parity, PrefixKeyValueCacheMatchesJointForward) {
  torch::NoGradGuard no_grad;
  vtla::Context ctx = fusion->fuse(groups);
  ASSERT_EQ(ctx.keys.size(), 2u);
  torch::Tensor valid = ctx.prefix_valid.unsqueeze(1).unsqueeze(-1);  // [B,1,N,1]
  for (size_t l = 0; l < 2; ++l) {
    const std::string k = "keys." + std::to_string(l), v = "values." + std::to_string(l);
    ASSERT_EQ(vtla::shape_of(ctx.keys[l]), vtla::shape_of(io.at(k)));
    const double ek = ((ctx.keys[l] - io.at(k)) * valid).abs().max().item<double>();
    const double ev = ((ctx.values[l] - io.at(v)) * valid).abs().max().item<double>();
    std::printf("layer %zu: keys max abs err %.3g, values %.3g\n", l, ek, ev);
    EXPECT_LE(ek, kTol);
    EXPECT_LE(ev, kTol);
  }
  // Layer 0 has no attention before it, so even invalid tokens agree there.
  EXPECT_LE(err(ctx.keys[0], "keys.0"), kTol);
}

TEST_F(Pi0Parity, VelocityAtFixedTimeAndNoisyActions) {
  torch::NoGradGuard no_grad;
  torch::Tensor v = head->velocity(fusion->fuse(groups), io.at("state"), io.at("x_t"), io.at("t"));
  std::printf("velocity max abs err %.3g\n", err(v, "velocity"));
  EXPECT_LE(err(v, "velocity"), kTol);
}

TEST_F(Pi0Parity, TenStepEulerSampleUnderFixedNoise) {
  vtla::Context ctx = fusion->fuse(groups);
  ctx.extra["noise"] = io.at("noise");
  auto gen = at::detail::createCPUGenerator(0);
  torch::Tensor a = head->sample(ctx, io.at("state"), gen, 10);
  std::printf("sample max abs err %.3g\n", err(a, "sample"));
  EXPECT_LE(err(a, "sample"), kTol);
}

TEST_F(Pi0Parity, TrainingLossAtFixedNoiseAndTime) {
  torch::NoGradGuard no_grad;
  vtla::Context ctx = fusion->fuse(groups);
  ctx.extra["noise"] = io.at("loss_noise");
  ctx.extra["time"] = io.at("loss_time");
  auto gen = at::detail::createCPUGenerator(0);
  torch::Tensor loss = head->loss(ctx, io.at("state"), io.at("actions"), gen).reshape({1});
  std::printf("loss %.6f, twin %.6f\n", loss.item<double>(), io.at("loss").item<double>());
  EXPECT_LE(err(loss, "loss"), kTol);
}
