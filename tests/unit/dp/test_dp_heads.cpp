// fusion.concat, action_head.diffusion and action_head.regression: the Context contract, shapes,
// errors, meta construction at DP sizes, gradients, and that 100 AdamW steps on a fixed synthetic
// batch at least halve the loss.
#include <gtest/gtest.h>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/optim/adamw.h>
#include <torch/types.h>

#include "dp_test_util.hpp"
#include "error_of.hpp"
#include "plugin_fixture.hpp"

namespace {

using vtla::test::error_of;
using vtla::test::make;

vtla::Tokens group(torch::Tensor x, torch::Tensor valid = {}) {
  vtla::Tokens t;
  t.x = std::move(x);
  t.valid = valid.defined() ? valid : torch::ones({t.x.size(0), t.x.size(1)}, torch::kBool);
  t.ar = torch::zeros({t.x.size(1)}, torch::kLong);
  t.source = "test";
  return t;
}

TEST(ConcatFusion, FlattenAndMaskedMean) {
  auto fusion = make<vtla::Fusion>("type: fusion.concat\nwidths: [3, 2, 4]\nlengths: [2, 1, 1]\npool: [flatten, flatten, mean]\n");
  EXPECT_EQ(fusion->width(), 2 * 3 + 2 + 4);
  torch::Tensor cams = torch::randn({2, 2, 3}), state = torch::randn({2, 1, 2}), text = torch::randn({2, 5, 4});
  torch::Tensor mask = torch::tensor({1, 1, 0, 0, 0, 1, 1, 1, 1, 0}, torch::kBool).reshape({2, 5});
  const vtla::Context ctx = fusion->fuse({group(cams), group(state), group(text, mask)});
  ASSERT_EQ(ctx.global.sizes(), (std::vector<int64_t>{2, 12}));
  EXPECT_TRUE(torch::allclose(ctx.global.narrow(1, 0, 6), cams.reshape({2, 6})));
  EXPECT_TRUE(torch::allclose(ctx.global.narrow(1, 6, 2), state.reshape({2, 2})));
  EXPECT_TRUE(torch::allclose(ctx.global[0].narrow(0, 8, 4), text[0].narrow(0, 0, 2).mean(0)));
  EXPECT_TRUE(torch::allclose(ctx.global[1].narrow(0, 8, 4), text[1].narrow(0, 0, 4).mean(0)));
}

TEST(ConcatFusion, ErrorsNameGroupAndShapes) {
  auto fusion = make<vtla::Fusion>("type: fusion.concat\nwidths: [3, 2]\nlengths: [2, 1]\n");
  EXPECT_EQ(fusion->width(), 8);
  std::string msg = error_of([&] { fusion->fuse({group(torch::randn({2, 2, 3}))}); });
  EXPECT_NE(msg.find("expected 2 token groups"), std::string::npos) << msg;
  msg = error_of([&] { fusion->fuse({group(torch::randn({2, 3, 3})), group(torch::randn({2, 1, 2}))}); });
  EXPECT_NE(msg.find("group 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[B,2,3]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[2, 3, 3]"), std::string::npos) << msg;
  msg = error_of([] { make<vtla::Fusion>("type: fusion.concat\nwidths: [3, 2]\nlengths: [2]\n"); });
  EXPECT_NE(msg.find("lengths"), std::string::npos) << msg;
  msg = error_of([] { make<vtla::Fusion>("type: fusion.concat\nwidths: [3]\npool: [max]\n"); });
  EXPECT_NE(msg.find("flatten|mean"), std::string::npos) << msg;
}

TEST(ConcatFusion, HistoryOrdersFeaturesStepMajorLikeDiffusionPolicy) {
  // Groups [a0, b0, a1, b1] (encoders a and b at steps 0 and 1) -> [a0 | b0 | a1 | b1] flattened:
  // Diffusion Policy's [B, T * per-step features].
  auto fusion = make<vtla::Fusion>("type: fusion.concat\nwidths: [2, 1]\nlengths: [2, 1]\nhistory: 2\n");
  EXPECT_EQ(fusion->width(), 10);
  auto seq = [](float from, int64_t L, int64_t W) { return group(torch::arange(from, from + L * W).reshape({1, L, W})); };
  const vtla::Context ctx = fusion->fuse({seq(1, 2, 2), seq(5, 1, 1), seq(6, 2, 2), seq(10, 1, 1)});
  EXPECT_TRUE(ctx.global.equal(torch::arange(1, 11, torch::kFloat32).reshape({1, 10})));
  const std::string msg = error_of([&] { fusion->fuse({seq(1, 2, 2), seq(5, 1, 1)}); });
  EXPECT_NE(msg.find("x 2 observation steps"), std::string::npos) << msg;
}

const char* kTinyDiffusion =
    "type: action_head.diffusion\nhorizon: 8\naction_dim: 3\nglobal_cond_dim: 5\ndown_dims: [16, 32]\n"
    "diffusion_step_embed_dim: 16\n";

struct Batch {
  vtla::Context ctx;
  torch::Tensor actions;
};

Batch fixed_batch(int64_t b, int64_t h, int64_t a, int64_t c, bool fix_noise) {
  torch::manual_seed(3);
  Batch out;
  out.ctx.global = torch::randn({b, c});
  out.actions = torch::sin(torch::arange(h, torch::kFloat).reshape({1, h, 1}) * 0.4 + out.ctx.global.narrow(1, 0, 1).reshape({b, 1, 1})) *
                torch::linspace(0.3, 0.9, a).reshape({1, 1, a});
  if (fix_noise) {
    out.ctx.extra["noise"] = torch::randn({b, h, a});
    out.ctx.extra["time"] = torch::randint(0, 100, {b}, torch::kLong);
  }
  return out;
}

double train(vtla::ActionHead& head, Batch& batch, int steps, double lr, double* first) {
  torch::optim::AdamW opt(head.parameters(), torch::optim::AdamWOptions(lr).weight_decay(0.0));
  torch::Generator rng = at::detail::createCPUGenerator(0);
  double last = 0;
  for (int i = 0; i < steps; ++i) {
    opt.zero_grad();
    torch::Tensor loss = head.loss(batch.ctx, {}, batch.actions, rng);
    if (i == 0) *first = loss.item<double>();
    last = loss.item<double>();
    loss.backward();
    opt.step();
  }
  return last;
}

TEST(DiffusionHead, LossAndSampleShapes) {
  auto head = make<vtla::ActionHead>(kTinyDiffusion);
  EXPECT_EQ(head->horizon(), 8);
  EXPECT_EQ(head->action_dim(), 3);
  Batch b = fixed_batch(4, 8, 3, 5, false);
  torch::Generator rng = at::detail::createCPUGenerator(1);
  torch::Tensor loss = head->loss(b.ctx, {}, b.actions, rng);
  EXPECT_EQ(loss.dim(), 0);
  EXPECT_TRUE(std::isfinite(loss.item<double>()));
  torch::NoGradGuard no_grad;
  torch::Tensor s = head->sample(b.ctx, {}, rng, 0);
  EXPECT_EQ(s.sizes(), (std::vector<int64_t>{4, 8, 3}));
  EXPECT_LE(s.abs().max().item<double>(), 1.0 + 1e-5);  // the last DDIM step returns the clipped x0
  // Same generator seed -> same sample; a different step count -> a different one.
  auto seeded = [] { return at::detail::createCPUGenerator(5); };
  torch::Generator r1 = seeded(), r2 = seeded(), r3 = seeded();
  const torch::Tensor four = head->sample(b.ctx, {}, r1, 4);
  EXPECT_TRUE(torch::equal(four, head->sample(b.ctx, {}, r2, 4)));
  EXPECT_FALSE(torch::equal(four, head->sample(b.ctx, {}, r3, 2)));
}

TEST(DiffusionHead, RecomputeIsCalledEveryStep) {
  auto head = make<vtla::ActionHead>(kTinyDiffusion);
  Batch b = fixed_batch(2, 8, 3, 5, false);
  int calls = 0;
  b.ctx.recompute = [&] { ++calls; vtla::Context c; c.global = b.ctx.global; return c; };
  torch::Generator rng = at::detail::createCPUGenerator(1);
  torch::NoGradGuard no_grad;
  head->sample(b.ctx, {}, rng, 4);
  EXPECT_EQ(calls, 4);
}

TEST(DiffusionHead, Errors) {
  std::string msg = error_of([] { make<vtla::ActionHead>("type: action_head.diffusion\nhorizon: 6\nglobal_cond_dim: 5\ndown_dims: [8, 16, 32]\n"); });
  EXPECT_NE(msg.find("not divisible by 2^(len(down_dims)-1) = 4"), std::string::npos) << msg;
  msg = error_of([] { make<vtla::ActionHead>(std::string(kTinyDiffusion) + "n_groups: 5\n"); });
  EXPECT_NE(msg.find("n_groups"), std::string::npos) << msg;
  msg = error_of([] { make<vtla::ActionHead>(std::string(kTinyDiffusion) + "sample_steps: 200\n"); });
  EXPECT_NE(msg.find("train_steps"), std::string::npos) << msg;

  auto head = make<vtla::ActionHead>(kTinyDiffusion);
  torch::Generator rng = at::detail::createCPUGenerator(1);
  Batch b = fixed_batch(2, 8, 3, 5, false);
  vtla::Context empty;
  msg = error_of([&] { head->sample(empty, {}, rng, 0); });
  EXPECT_NE(msg.find("Context.global is undefined"), std::string::npos) << msg;
  vtla::Context wrong;
  wrong.global = torch::randn({2, 7});
  msg = error_of([&] { head->loss(wrong, {}, b.actions, rng); });
  EXPECT_NE(msg.find("[B,5]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[2, 7]"), std::string::npos) << msg;
  msg = error_of([&] { head->loss(b.ctx, {}, torch::randn({2, 8, 4}), rng); });
  EXPECT_NE(msg.find("[2, 8, 3]"), std::string::npos) << msg;
  b.ctx.extra["time"] = torch::tensor({0, 100});
  msg = error_of([&] { head->loss(b.ctx, {}, b.actions, rng); });
  EXPECT_NE(msg.find("time"), std::string::npos) << msg;
  msg = error_of([&] { head->sample(b.ctx, {}, rng, 101); });
  EXPECT_NE(msg.find("exceeds train_steps"), std::string::npos) << msg;
}

TEST(DiffusionHead, DpSizesOnMetaMatchTwin) {
  // The twin's ConditionalUnet1D (tests/parity/twins/dp.py) counts: A 10, global 6, default dims
  // 63,081,354; global 138 (2 cameras x 64 + state 10) 64,973,706; down_dims [512,1024,2048] 251,712,650.
  const auto meta = vtla::test::cpu_build(0, true);
  EXPECT_EQ(make<vtla::ActionHead>("type: action_head.diffusion\nglobal_cond_dim: 6\n", meta)->parameter_count(), 63081354);
  EXPECT_EQ(make<vtla::ActionHead>("type: action_head.diffusion\nhorizon: 64\nglobal_cond_dim: 138\n", meta)->parameter_count(),
            64973706);
  EXPECT_EQ(make<vtla::ActionHead>("type: action_head.diffusion\nhorizon: 64\nglobal_cond_dim: 138\n"
                                   "down_dims: [512, 1024, 2048]\n", meta)->parameter_count(),
            251712650);
}

TEST(DiffusionHead, GradientsReachEveryParameter) {
  auto head = make<vtla::ActionHead>(kTinyDiffusion);
  Batch b = fixed_batch(4, 8, 3, 5, true);
  torch::Generator rng = at::detail::createCPUGenerator(0);
  head->loss(b.ctx, {}, b.actions, rng).backward();
  vtla::test::expect_grad_everywhere(*head);
}

TEST(DiffusionHead, HundredAdamWStepsHalveTheLossOnAFixedBatch) {
  auto head = make<vtla::ActionHead>(kTinyDiffusion);
  Batch b = fixed_batch(8, 8, 3, 5, true);
  double first = 0;
  const double last = train(*head, b, 100, 1e-3, &first);
  std::cout << "diffusion loss " << first << " -> " << last << "\n";
  EXPECT_LE(last, 0.5 * first);
}

const char* kTinyRegression = "type: action_head.regression\nhorizon: 8\naction_dim: 3\ncond_dim: 5\nhidden: [32, 32]\n";

TEST(RegressionHead, ShapesErrorsAndGradients) {
  auto head = make<vtla::ActionHead>(kTinyRegression);
  EXPECT_EQ(head->parameter_count(), (5 * 32 + 32) + (32 * 32 + 32) + (32 * 24 + 24));
  Batch b = fixed_batch(4, 8, 3, 5, false);
  torch::Generator rng = at::detail::createCPUGenerator(0);
  EXPECT_EQ(head->sample(b.ctx, {}, rng, 0).sizes(), (std::vector<int64_t>{4, 8, 3}));
  head->loss(b.ctx, {}, b.actions, rng).backward();
  vtla::test::expect_grad_everywhere(*head);
  vtla::Context empty;
  EXPECT_NE(error_of([&] { head->sample(empty, {}, rng, 0); }).find("Context.global is undefined"), std::string::npos);
  vtla::Context wrong;
  wrong.global = torch::randn({4, 6});
  const std::string msg = error_of([&] { head->loss(wrong, {}, b.actions, rng); });
  EXPECT_NE(msg.find("[B,5]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[4, 6]"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { head->loss(b.ctx, {}, torch::randn({4, 8, 2}), rng); }).find("[4, 8, 3]"), std::string::npos);
  EXPECT_EQ(make<vtla::ActionHead>("type: action_head.regression\ncond_dim: 138\n", vtla::test::cpu_build(0, true))
                ->parameter_count(),
            (138 * 256 + 256) + (256 * 256 + 256) + (256 * 160 + 160));
}

TEST(RegressionHead, HundredAdamWStepsHalveTheLossOnAFixedBatch) {
  auto head = make<vtla::ActionHead>(std::string(kTinyRegression) + "activation: mish\n");
  Batch b = fixed_batch(8, 8, 3, 5, false);
  double first = 0;
  const double last = train(*head, b, 100, 1e-3, &first);
  std::cout << "regression loss " << first << " -> " << last << "\n";
  EXPECT_LE(last, 0.5 * first);
}

}  // namespace
