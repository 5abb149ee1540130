// The Policy end to end over the real plugins: every paper variant composes from YAML, acts, and
// trains (gradients cross the plugin libraries); inspection counts; checkpoints; bad inputs.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <ATen/CPUGeneratorImpl.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/core/action_head.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/policy/policy.hpp"

namespace fs = std::filesystem;
using namespace vtla;
using vtla::test::error_of;

namespace {

using test::registry;

std::string variant(const std::string& name) { return std::string(VTLA_SOURCE_DIR) + "/configs/variants/" + name + ".yaml"; }

Policy random_policy(const std::string& name, uint64_t seed = 0) {
  PolicyOptions o;
  o.random_init = true;
  o.overrides = {"runtime.seed=" + std::to_string(seed)};
  return Policy::from_config(variant(name), registry(), o);
}

Composition inspect(const std::string& name, const std::string& scale) {
  ComposeOptions o;
  o.meta = true;
  return Composition::compose(load_variant(variant(name), scale), registry(), o);
}

const std::vector<std::string> kVariants = {"vla_pi0", "vtla_fs", "vtla_pre", "vtla_sa", "vtla_pre_pre",
                                            "vtla_pre_tac", "omnivtla", "dp", "vta", "vla_pi0_hand", "omnivtla_hand"};

}  // namespace

TEST(Policy, EveryVariantActsWithDecodedCommands) {
  for (const auto& name : kVariants) {
    SCOPED_TRACE(name);
    Policy p = random_policy(name);
    Observation obs = p.example_observation(2, 1);
    p.train(false);
    ActionChunk c = p.act(obs);
    ASSERT_EQ(c.batch(), 2);
    EXPECT_EQ(c.horizon(), p.horizon());
    EXPECT_EQ(c.dim(), p.action_dim());
    EXPECT_TRUE(torch::isfinite(c.actions).all().item<bool>());
    ASSERT_EQ(c.commands.size(), 2u);
    EXPECT_EQ(static_cast<int64_t>(c.commands[0].size()), p.horizon());
  }
}

TEST(Policy, ActWithoutIkKeepsThePosesAndLeavesJointTargetsEmpty) {
  Policy p = random_policy("omnivtla", 6);
  p.train(false);
  std::vector<RobotState> robot;
  Observation obs = p.example_observation(1, 2, &robot);
  ActOptions without;
  without.solve_ik = false;
  const ActionChunk a = p.act(obs, robot), b = p.act(obs, robot, without);
  EXPECT_TRUE(torch::equal(a.actions, b.actions));
  ASSERT_EQ(b.commands.at(0).size(), a.commands.at(0).size());
  for (size_t h = 0; h < a.commands[0].size(); ++h) {
    const EffectorCommand &ik = a.commands[0][h], &poses = b.commands[0][h];
    EXPECT_EQ(ik.arm_q.size(), 6) << h;  // the UR5's joint targets
    EXPECT_EQ(poses.arm_q.size(), 0) << h;
    EXPECT_FALSE(poses.ik_converged) << h;
    // The same decoded target; with IK, tool_pose is where arm_q puts the tool (the target when IK
    // converged, FK(arm_q) when random weights asked for an unreachable pose).
    EXPECT_TRUE(poses.tool_pose.isApprox(ik.target_pose, 1e-15)) << h;
    EXPECT_TRUE(poses.target_pose.isApprox(ik.target_pose, 1e-15)) << h;
    if (ik.ik_converged) EXPECT_TRUE(ik.tool_pose.isApprox(ik.target_pose, 1e-15)) << h;
    EXPECT_EQ(poses.gripper_width, ik.gripper_width) << h;
    EXPECT_EQ(poses.effector_q, ik.effector_q) << h;
  }
}

TEST(Policy, SameSeedSameChunkAndCacheEqualsRecompute) {
  Policy a = random_policy("omnivtla", 3), b = random_policy("omnivtla", 3), other = random_policy("omnivtla", 4);
  for (Policy* p : {&a, &b, &other}) p->train(false);
  Observation obs = a.example_observation(1, 5);
  ActOptions opt;
  opt.seed = 11;
  torch::NoGradGuard no_grad;
  torch::Tensor x = a.predict(obs, opt), y = b.predict(obs, opt);
  EXPECT_TRUE(torch::equal(x, y));
  EXPECT_GT((other.predict(obs, opt) - x).abs().max().item<double>(), 1e-4);  // weights follow the seed
  opt.use_cache = false;
  torch::Tensor z = a.predict(obs, opt);
  EXPECT_LT((z - x).abs().max().item<double>(), 1e-5) << "sampling without the KV cache must equal sampling with it";
}

TEST(Policy, GradientsCrossPluginsAndAdamWHalvesTheLoss) {
  for (const auto& name : kVariants) {
    SCOPED_TRACE(name);
    const auto start = std::chrono::steady_clock::now();
    Policy p = random_policy(name, 1);
    p.train(true);
    Observation obs = p.example_observation(4, 2);
    torch::Generator data = at::detail::createCPUGenerator(9);
    torch::Tensor actions = torch::randn({4, p.horizon(), p.action_dim()}, data) * 0.5;
    std::vector<torch::Tensor> params = p.parameters(true);
    ASSERT_FALSE(params.empty());
    torch::optim::AdamW opt(params, torch::optim::AdamWOptions(1e-3).weight_decay(0.0));
    double first = 0, last = 0;
    for (int step = 0; step < 100; ++step) {
      torch::Generator rng = at::detail::createCPUGenerator(7);  // same noise and time each step: a fixed batch
      opt.zero_grad();
      torch::Tensor loss = p.loss(obs, actions, rng);
      loss.backward();
      if (step == 0) {
        first = loss.item<double>();
        // Every trainable parameter, in every plugin library, receives a gradient.
        for (const auto& [key, t] : p.state_dict())
          if (t.requires_grad()) {
            ASSERT_TRUE(t.grad().defined()) << key << " got no gradient";
            EXPECT_GT(t.grad().abs().max().item<double>(), 0.0) << key << " has an all-zero gradient";
          } else {
            EXPECT_FALSE(t.grad().defined() && t.grad().abs().max().item<double>() > 0) << key << " is frozen but got a gradient";
          }
      }
      last = loss.item<double>();
      opt.step();
    }
    EXPECT_LT(last, 0.5 * first) << "loss " << first << " -> " << last;
    std::cout << "[ trained  ] " << name << ": loss " << first << " -> " << last << " in 100 AdamW steps, "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
  }
}

TEST(Inspect, DualVariantsHaveIdenticalCountsAtBothScales) {
  for (const std::string scale : {"tiny", "paper"}) {
    SCOPED_TRACE(scale);
    int64_t pre_pre = inspect("vtla_pre_pre", scale).total_params();
    EXPECT_EQ(inspect("vtla_pre_tac", scale).total_params(), pre_pre);
    EXPECT_EQ(inspect("omnivtla", scale).total_params(), pre_pre);
    EXPECT_GT(pre_pre, inspect("vla_pi0", scale).total_params());
  }
}

TEST(Inspect, PaperScaleMatchesTheAnchorSizes) {
  // Counts implied by the published sizes (openpi's gemma_2b / gemma_300m and SigLIP So400m/14,
  // AnyTouch's CLIP ViT-L/14; docs/models/pi0.md, docs/models/vit.md), computed here from the sizes alone.
  auto vit = [](int64_t W, int64_t L, int64_t M, int64_t P, int64_t S, bool cls, int64_t extra_tokens, bool pre_ln,
                bool patch_bias, int64_t proj, bool proj_bias) {
    int64_t n = (S / P) * (S / P) + (cls ? 1 : 0);
    int64_t layer = 4 * (W * W + W) + (W * M + M) + (M * W + W) + 4 * W;
    int64_t t = 3 * P * P * W + (patch_bias ? W : 0) + n * W + (cls ? W : 0) + extra_tokens * W + L * layer + 2 * W +
                (pre_ln ? 2 * W : 0);
    return t + (proj ? W * proj + (proj_bias ? proj : 0) : 0);
  };
  auto gemma = [](int64_t W, int64_t L, int64_t M, int64_t H, int64_t KV, int64_t D) {
    return L * (W * H * D + 2 * W * KV * D + H * D * W + 3 * W * M + 2 * W) + W;
  };
  const int64_t siglip = vit(1152, 27, 4304, 14, 224, false, 0, false, true, 2048, true);
  const int64_t text = 257152LL * 2048;
  const int64_t backbone = gemma(2048, 18, 16384, 8, 1, 256);
  const int64_t expert = gemma(1024, 18, 4096, 8, 1, 256) + (32 * 1024 + 1024) * 2 + (2048 * 1024 + 1024) +
                         (1024 * 1024 + 1024) + (1024 * 32 + 32);
  const int64_t pi0 = siglip + text + backbone + expert;
  Composition c = inspect("vla_pi0", "paper");
  EXPECT_NEAR(static_cast<double>(c.total_params()), static_cast<double>(pi0), 0.05 * pi0);
  // Published: pi0 is "3.3B"; PaliGemma's SigLIP So400m ~400M; gemma_300m ~300M.
  EXPECT_NEAR(c.total_params() / 1e9, 3.3, 0.15);
  // The tactile ViT-L/14 path (CLIP architecture) of the dual variants.
  const int64_t tac_l14 = vit(1024, 24, 4096, 14, 224, true, 5 * 3, true, false, 2048, false);
  const int64_t dual = siglip + tac_l14;
  int64_t omni = inspect("omnivtla", "paper").total_params();
  EXPECT_NEAR(static_cast<double>(omni - c.total_params()), static_cast<double>(dual), 0.05 * dual);
}

TEST(Policy, SaveLoadRoundTripGivesTheSameChunk) {
  Policy p = random_policy("omnivtla", 2);
  p.train(false);
  fs::path dir = fs::temp_directory_path() / ("vtla_policy_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  p.save(dir.string());
  EXPECT_TRUE(fs::exists(dir / "config.yaml"));
  EXPECT_TRUE(fs::exists(dir / "assets"));
  Policy q = Policy::load(dir.string(), registry());
  q.train(false);
  Observation obs = p.example_observation(1, 3);
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(p.predict(obs), q.predict(obs)));
  // Saving again over the directory replaces it whole.
  q.save(dir.string());
  EXPECT_TRUE(fs::exists(dir / "weights.safetensors"));
  fs::remove_all(dir);
}

TEST(Policy, InitSourcesThatDoNotExistNameTheFileAndTheCommand) {
  PolicyOptions o;
  o.weights_dir = (fs::temp_directory_path() / "vtla_no_weights_here").string();
  ::setenv("VTLA_WEIGHTS_FALLBACK", "0", 1);  // not the committed models/encoders either
  std::string msg = error_of([&] { Policy::from_config(variant("omnivtla"), registry(), o); });
  ::unsetenv("VTLA_WEIGHTS_FALLBACK");
  EXPECT_NE(msg.find("siglip_vision.safetensors"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vtla pretrain"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--random-init"), std::string::npos) << msg;
  o.random_init = true;
  EXPECT_NO_THROW(Policy::from_config(variant("omnivtla"), registry(), o));
}

TEST(Policy, BadInputsGiveClearErrors) {
  Policy p = random_policy("omnivtla");
  p.train(false);
  Observation good = p.example_observation(1, 0);

  Observation small = good;
  small.images["images/base"] = torch::zeros({1, 32, 32, 3}, torch::kUInt8);
  std::string msg = error_of([&] { p.act(small); });
  EXPECT_NE(msg.find("images/base"), std::string::npos) << msg;
  EXPECT_NE(msg.find("32"), std::string::npos) << msg;

  Observation missing = good;
  missing.tactile.clear();
  msg = error_of([&] { p.act(missing); });
  EXPECT_NE(msg.find("tactile/gripper"), std::string::npos) << msg;

  Observation nan = good;
  nan.state = good.state.clone();
  nan.state[0][3] = std::numeric_limits<float>::quiet_NaN();
  msg = error_of([&] { p.act(nan); });
  EXPECT_NE(msg.find("state"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0,3]"), std::string::npos) << msg;

  TensorMap w = p.state_dict();
  const std::string some = w.begin()->first;
  TensorMap missing_w = w;
  missing_w.erase(some);
  msg = error_of([&] { p.load_state_dict(missing_w); });
  EXPECT_NE(msg.find(some.substr(some.find('.') + 1)), std::string::npos) << msg;
  TensorMap extra = w;
  extra["action_head.not_a_weight"] = torch::zeros({2});
  msg = error_of([&] { p.load_state_dict(extra); });
  EXPECT_NE(msg.find("not_a_weight"), std::string::npos) << msg;
  TensorMap wrong = w;
  wrong[some] = torch::zeros({3, 1, 7});
  msg = error_of([&] { p.load_state_dict(wrong); });
  EXPECT_NE(msg.find("[3, 1, 7]"), std::string::npos) << msg;
}
