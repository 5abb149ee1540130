// The optimiser pieces (optimizer.hpp, ema.hpp): parameter groups by name and frozen prefixes on a
// real tiny policy, one AdamW step against the written-out update (decoupled weight decay, the
// recipe's betas and eps), the per-step learning rate, global-norm clipping, and the EMA's decay
// warmup and blend.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "build_registry.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/train/ema.hpp"
#include "vtla/train/optimizer.hpp"

namespace vtla::train {
namespace {

TEST(TrainOptimizer, GroupsAndFrozenPrefixesOnAPolicy) {
  PolicyOptions po;
  po.random_init = true;
  Policy p = Policy::from_config(std::string(VTLA_SOURCE_DIR) + "/configs/variants/vla_pi0.yaml", test::registry(), po);
  const NamedTensors all = p.named_parameters(false);
  ASSERT_EQ(all.size(), p.parameters(false).size());
  EXPECT_EQ(all.front().first.rfind("encoders.0.", 0), 0u) << all.front().first;
  std::set<std::string> fixed;  // what a block keeps out of training itself (the prefix's unread last-layer parts)
  for (const auto& [n, t] : all)
    if (!t.requires_grad()) fixed.insert(n);
  TrainRecipe r;
  r.optimizer.no_decay = {"norm", "bias"};
  r.freeze = {"encoders.0"};
  const ParamGroups g = group_parameters(all, r);
  EXPECT_EQ(g.decay.size() + g.no_decay.size() + g.frozen.size(), all.size());
  EXPECT_GT(g.frozen.size(), fixed.size());
  for (const auto& [n, t] : g.frozen) {
    EXPECT_TRUE(n.rfind("encoders.0.", 0) == 0 || fixed.count(n)) << n;
    EXPECT_FALSE(t.requires_grad()) << n;
  }
  for (const auto& [n, t] : g.no_decay) EXPECT_TRUE(n.find("norm") != std::string::npos || n.find("bias") != std::string::npos) << n;
  for (const auto& [n, t] : g.decay) EXPECT_TRUE(n.find("norm") == std::string::npos && n.find("bias") == std::string::npos) << n;
  EXPECT_FALSE(g.no_decay.empty());
  // Frozen parameters get no optimiser state: they are in no group.
  const auto opt = make_optimizer(g, r.optimizer, 1e-3);
  size_t in_groups = 0;
  for (const auto& group : opt->param_groups()) in_groups += group.params().size();
  EXPECT_EQ(in_groups, g.decay.size() + g.no_decay.size());
  EXPECT_EQ(p.parameters(true).size(), in_groups);  // the policy now reports them as not trainable
  // A prefix that matches nothing names the prefixes there are.
  TrainRecipe bad;
  bad.freeze = {"encoder.0"};
  try {
    group_parameters(all, bad);
    FAIL() << "accepted a freeze prefix matching nothing";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("encoders.0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("action_head"), std::string::npos) << e.what();
  }
}

TEST(TrainOptimizer, AdamWStepAsWrittenOut) {
  torch::manual_seed(3);
  torch::Tensor w = torch::randn({4, 3}, torch::kFloat64).requires_grad_(true);
  torch::Tensor b = torch::randn({3}, torch::kFloat64).requires_grad_(true);
  TrainRecipe r;
  r.optimizer.beta1 = 0.9, r.optimizer.beta2 = 0.95, r.optimizer.eps = 1e-8, r.optimizer.weight_decay = 0.1;
  r.optimizer.no_decay = {"bias"};
  const ParamGroups g = group_parameters({{"layer.weight", w}, {"layer.bias", b}}, r);
  auto opt = make_optimizer(g, r.optimizer, 0.5);
  set_learning_rate(*opt, 0.01);
  const torch::Tensor w0 = w.detach().clone(), b0 = b.detach().clone();
  for (int step = 1; step <= 2; ++step) {
    opt->zero_grad();
    ((w * w).sum() + (b * 3.0).sum()).backward();
    opt->step();
  }
  // Two steps by hand: m, v with bias correction; AdamW decays the weight by lr * wd first.
  auto by_hand = [](torch::Tensor p, auto grad_of, double lr, double wd) {
    torch::Tensor m = torch::zeros_like(p), v = torch::zeros_like(p);
    for (int t = 1; t <= 2; ++t) {
      const torch::Tensor g = grad_of(p);
      p = p * (1 - lr * wd);
      m = 0.9 * m + 0.1 * g;
      v = 0.95 * v + 0.05 * g * g;
      const torch::Tensor mh = m / (1 - std::pow(0.9, t)), vh = v / (1 - std::pow(0.95, t));
      p = p - lr * mh / (vh.sqrt() + 1e-8);
    }
    return p;
  };
  const torch::Tensor w_ref = by_hand(w0, [](const torch::Tensor& p) { return 2 * p; }, 0.01, 0.1);
  const torch::Tensor b_ref = by_hand(b0, [](const torch::Tensor& p) { return torch::full_like(p, 3.0); }, 0.01, 0.0);
  EXPECT_LT((w.detach() - w_ref).abs().max().item<double>(), 1e-12);
  EXPECT_LT((b.detach() - b_ref).abs().max().item<double>(), 1e-12);
}

TEST(TrainOptimizer, ClipGradNorm) {
  torch::Tensor a = torch::zeros({2}, torch::kFloat64).requires_grad_(true);
  torch::Tensor c = torch::zeros({1}, torch::kFloat64).requires_grad_(true);
  a.mutable_grad() = torch::tensor({3.0, 4.0}, torch::kFloat64);
  c.mutable_grad() = torch::tensor({12.0}, torch::kFloat64);
  EXPECT_DOUBLE_EQ(clip_grad_norm({a, c}, 0.0), 13.0);  // reported, not clipped
  EXPECT_DOUBLE_EQ(a.grad()[0].item<double>(), 3.0);
  EXPECT_DOUBLE_EQ(clip_grad_norm({a, c}, 1.0), 13.0);
  EXPECT_NEAR(std::sqrt(a.grad().pow(2).sum().item<double>() + c.grad().pow(2).sum().item<double>()), 1.0, 1e-6);
  c.mutable_grad() = torch::tensor({std::nan("")}, torch::kFloat64);
  EXPECT_TRUE(std::isnan(clip_grad_norm({a, c}, 1.0)));
}

TEST(TrainEma, WarmupAndBlend) {
  torch::Tensor w = torch::full({2}, 1.0, torch::kFloat64);
  EmaSpec fixed;
  fixed.decay = 0.99;
  Ema e(NamedTensors{{"w", w}}, fixed);
  EXPECT_DOUBLE_EQ(e.decay_at(0), 0.99);
  w.fill_(2.0);
  e.update(0);
  EXPECT_NEAR(e.shadows().at("w")[0].item<double>(), 0.99 * 1.0 + 0.01 * 2.0, 1e-15);
  EmaSpec dp;  // Diffusion Policy's warmup: 1 - (1 + t)^-0.75, capped at 0.9999
  dp.decay = 0.9999, dp.power = 0.75;
  Ema d(NamedTensors{{"w", w}}, dp);
  EXPECT_DOUBLE_EQ(d.decay_at(0), 0.0);  // the first update copies the weights
  EXPECT_NEAR(d.decay_at(9), 1 - std::pow(10.0, -0.75), 1e-15);
  EXPECT_DOUBLE_EQ(d.decay_at(1000000000), 0.9999);
  // Resume: shadows load back; a wrong shape is refused by name.
  Ema again(NamedTensors{{"w", torch::zeros({2}, torch::kFloat64)}}, fixed);
  again.load(e.shadows());
  EXPECT_TRUE(again.shadows().at("w").equal(e.shadows().at("w")));
  EXPECT_THROW(again.load({{"w", torch::zeros({3}, torch::kFloat64)}}), Error);
  EXPECT_THROW(again.load({{"v", torch::zeros({2}, torch::kFloat64)}}), Error);
}

}  // namespace
}  // namespace vtla::train
