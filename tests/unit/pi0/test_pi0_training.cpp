// Training through fusion.prefix_transformer + action_head.flow_matching end to end: every
// trainable parameter receives a gradient from the flow-matching loss, the frozen (unused) ones
// none, and AdamW on a fixed synthetic batch lowers the loss.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "pi0_setup.hpp"

using namespace pi0test;

TEST(Pi0Training, EveryTrainableParameterGetsAGradient) {
  auto fusion = make_fusion();
  auto head = make_head();
  auto groups = prefix_groups();
  auto gen = at::detail::createCPUGenerator(0);
  torch::Tensor loss = head->loss(fusion->fuse(groups), torch::randn({2, 5}, gen), torch::randn({2, 4, 3}, gen), gen);
  loss.backward();
  int trainable = 0, frozen = 0;
  for (const auto* module : {static_cast<const vtla::Module*>(fusion.get()), static_cast<const vtla::Module*>(head.get())})
    for (const auto& item : module->named_parameters(/*recurse=*/true)) {
      const torch::Tensor& p = item.value();
      if (p.requires_grad()) {
        ++trainable;
        ASSERT_TRUE(p.grad().defined()) << item.key();
        EXPECT_GT(p.grad().abs().max().item<double>(), 0.0) << item.key();
      } else {
        ++frozen;
        EXPECT_FALSE(p.grad().defined() && p.grad().abs().max().item<double>() > 0.0) << item.key();
      }
    }
  EXPECT_EQ(frozen, 7);  // the backbone's last q_proj, o_proj, post-attention norm, 3 MLP weights, final norm
  EXPECT_EQ(trainable, static_cast<int>(fusion->parameters().size() + head->parameters().size()) - 7);
}

TEST(Pi0Training, AdamWOnAFixedBatchHalvesTheLoss) {
  auto fusion = make_fusion({}, 3);
  auto head = make_head({}, 4);
  auto gen = at::detail::createCPUGenerator(1);
  auto groups = prefix_groups();
  torch::Tensor state = torch::randn({2, 5}, gen), actions = torch::randn({2, 4, 3}, gen);
  std::vector<torch::Tensor> params;
  for (const auto& p : fusion->parameters()) if (p.requires_grad()) params.push_back(p);
  for (const auto& p : head->parameters()) if (p.requires_grad()) params.push_back(p);
  torch::optim::AdamW opt(params, torch::optim::AdamWOptions(1e-3).weight_decay(0.01));
  // Fixed noise and times: the same batch every step.
  std::map<std::string, torch::Tensor> fixed{{"noise", torch::randn({2, 4, 3}, gen)},
                                             {"time", torch::tensor({0.3f, 0.7f})}};
  auto step_loss = [&] {
    vtla::Context ctx = fusion->fuse(groups);
    ctx.extra = fixed;
    return head->loss(ctx, state, actions, gen);
  };
  const double first = step_loss().item<double>();
  double last = first;
  for (int i = 0; i < 100; ++i) {
    opt.zero_grad();
    torch::Tensor loss = step_loss();
    loss.backward();
    opt.step();
  }
  last = step_loss().item<double>();
  std::printf("AdamW 100 steps: loss %.5f -> %.5f\n", first, last);
  EXPECT_LT(last, 0.5 * first) << "first " << first << " last " << last;
}
