// action_head.flow_matching: suffix masks and positions, the velocity field and its inputs'
// errors, sampling (KV-cache equivalence with the recompute path, the cache never grows, default
// steps), the loss against its definition, the Beta time sampler, meta construction and counts.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "error_of.hpp"
#include "pi0_setup.hpp"
#include "vtla/nn/attention.hpp"

using namespace pi0test;
using torch::indexing::Slice;

namespace {
struct Tiny {
  std::shared_ptr<vtla::Fusion> fusion = make_fusion();
  std::shared_ptr<vtla::heads::FlowMatchingHead> head = make_head();
  std::vector<vtla::Tokens> groups = prefix_groups();
  vtla::Context ctx = fusion->fuse(groups);
  torch::Tensor state = torch::randn({2, 5});
};
}  // namespace

TEST(FlowMatching, PluginLoadsAndSamplesAChunk) {
  auto head = vtla::test::make<vtla::ActionHead>(kHeadYaml);
  EXPECT_EQ(head->horizon(), 4);
  EXPECT_EQ(head->action_dim(), 3);
  Tiny s;
  auto gen = at::detail::createCPUGenerator(3);
  torch::Tensor a = head->sample(s.ctx, s.state, gen, 0);
  EXPECT_EQ(vtla::shape_of(a), (std::vector<int64_t>{2, 4, 3}));
  EXPECT_TRUE(torch::isfinite(a).all().item<bool>());
}

TEST(FlowMatching, SuffixMaskFollowsPi0Rules) {
  Tiny s;
  EXPECT_TRUE(torch::equal(s.head->suffix_ar(), torch::tensor({1, 1, 0, 0, 0}, torch::kLong)));
  torch::Tensor m = s.head->suffix_mask(s.ctx);  // [B, S=5, N+S=14]
  ASSERT_EQ(vtla::shape_of(m), (std::vector<int64_t>{2, 5, 14}));
  // Every suffix query sees exactly the valid prefix keys.
  for (int64_t q = 0; q < 5; ++q)
    EXPECT_TRUE(torch::equal(m.index({Slice(), q, Slice(0, 9)}), s.ctx.prefix_valid)) << q;
  // The state (suffix 0) sees itself but no action; every action sees the state and all actions.
  EXPECT_TRUE(m.index({Slice(), 0, 9}).all().item<bool>());
  EXPECT_FALSE(m.index({Slice(), 0, Slice(10, 14)}).any().item<bool>());
  EXPECT_TRUE(m.index({Slice(), Slice(1, 5), Slice(9, 14)}).all().item<bool>());
  // It is the suffix rows of the pi0 mask over the joint sequence, whose prefix rows see no suffix
  // key: the prefix never sees the suffix, so the one prefix pass of the fusion is exact.
  torch::Tensor joint = vtla::nn::prefix_mask(torch::cat({s.ctx.prefix_valid, torch::ones({2, 5}, torch::kBool)}, 1),
                                              torch::cat({s.ctx.prefix_ar, s.head->suffix_ar()}));
  EXPECT_TRUE(torch::equal(joint.index({Slice(), Slice(9, 14)}), m));
  EXPECT_FALSE(joint.index({Slice(), Slice(0, 9), Slice(9, 14)}).any().item<bool>());
}

TEST(FlowMatching, InvalidPrefixTokensDoNotAffectTheVelocity) {
  Tiny s;
  auto x_t = torch::randn({2, 4, 3}), t = torch::tensor({0.5f, 0.25f});
  torch::Tensor v = s.head->velocity(s.ctx, s.state, x_t, t);
  auto changed = s.groups;
  changed[0].x = changed[0].x.clone();
  changed[0].x[1][2] += 3.0;
  torch::Tensor v2 = s.head->velocity(s.fusion->fuse(changed), s.state, x_t, t);
  EXPECT_LT(max_abs(v, v2), 1e-6);
  // ... while a valid one does (the test can fail).
  changed[0].x[1][1] += 3.0;
  EXPECT_GT(max_abs(v, s.head->velocity(s.fusion->fuse(changed), s.state, x_t, t)), 1e-4);
  // And the velocity depends on t, on x_t and on the state.
  EXPECT_GT(max_abs(v, s.head->velocity(s.ctx, s.state, x_t, t * 0.5)), 1e-4);
  EXPECT_GT(max_abs(v, s.head->velocity(s.ctx, s.state + 1.0, x_t, t)), 1e-4);
}

TEST(FlowMatching, TimeEmbeddingIsSinCosOverPeriods) {
  Tiny s;
  torch::Tensor e = s.head->time_embedding(torch::tensor({0.3f}));
  ASSERT_EQ(vtla::shape_of(e), (std::vector<int64_t>{1, 24}));
  const double t = static_cast<double>(0.3f);
  for (int64_t i : {0, 5, 11}) {
    const double period = 4e-3 * std::pow(4.0 / 4e-3, i / 11.0);
    EXPECT_NEAR(e[0][i].item<double>(), std::sin(2 * M_PI * t / period), 1e-6);
    EXPECT_NEAR(e[0][12 + i].item<double>(), std::cos(2 * M_PI * t / period), 1e-6);
  }
}

TEST(FlowMatching, SampleWithCacheEqualsRecomputeEveryStep) {
  Tiny s;
  s.ctx.extra["noise"] = torch::randn({2, 4, 3});
  int calls = 0;
  vtla::Context no_cache = s.ctx;
  no_cache.recompute = [&] {
    ++calls;
    vtla::Context fresh = s.fusion->fuse(s.groups);
    fresh.extra = s.ctx.extra;
    return fresh;
  };
  const std::vector<torch::Tensor> keys_before = [&] {
    std::vector<torch::Tensor> k;
    for (const auto& t : s.ctx.keys) k.push_back(t.clone());
    return k;
  }();
  auto gen = at::detail::createCPUGenerator(0);
  torch::Tensor cached = s.head->sample(s.ctx, s.state, gen, 10);
  torch::Tensor recomputed = s.head->sample(no_cache, s.state, gen, 10);
  EXPECT_EQ(calls, 10);
  std::printf("cache vs recompute: max abs diff %.3g\n", max_abs(cached, recomputed));
  EXPECT_LT(max_abs(cached, recomputed), 1e-5);
  EXPECT_GT(max_abs(cached, s.ctx.extra["noise"]), 1e-3);  // it moved away from the noise
  // The recomputed Context is the one used: a recompute that sees other tokens changes the chunk.
  vtla::Context other = s.ctx;
  other.recompute = [&] {
    auto changed = s.groups;
    changed[1].x = changed[1].x + 1.0;
    vtla::Context fresh = s.fusion->fuse(changed);
    fresh.extra = s.ctx.extra;
    return fresh;
  };
  EXPECT_GT(max_abs(cached, s.head->sample(other, s.state, gen, 10)), 1e-4);
  // The cache is neither extended nor modified by sampling.
  for (size_t l = 0; l < keys_before.size(); ++l) {
    EXPECT_EQ(s.ctx.keys[l].size(2), 9);
    EXPECT_EQ(s.ctx.values[l].size(2), 9);
    EXPECT_TRUE(torch::equal(s.ctx.keys[l], keys_before[l]));
  }
}

TEST(FlowMatching, DefaultStepsAndNoiseFromTheGenerator) {
  Tiny s;
  auto g1 = at::detail::createCPUGenerator(5), g2 = at::detail::createCPUGenerator(5);
  torch::Tensor a = s.head->sample(s.ctx, s.state, g1, 0);
  torch::Tensor b = s.head->sample(s.ctx, s.state, g2, 10);
  EXPECT_LT(max_abs(a, b), 1e-7);
  auto g3 = at::detail::createCPUGenerator(5);
  EXPECT_GT(max_abs(a, s.head->sample(s.ctx, s.state, g3, 3)), 1e-5);
  // One Euler step from the given noise: x = noise - v(noise, t = 1).
  s.ctx.extra["noise"] = torch::randn({2, 4, 3});
  torch::Tensor one = s.head->sample(s.ctx, s.state, g3, 1);
  torch::Tensor v = s.head->velocity(s.ctx, s.state, s.ctx.extra["noise"], torch::ones({2}));
  EXPECT_LT(max_abs(one, s.ctx.extra["noise"] - v), 1e-6);
}

TEST(FlowMatching, LossIsTheFlowMatchingMse) {
  Tiny s;
  auto actions = torch::randn({2, 4, 3}), noise = torch::randn({2, 4, 3});
  auto t = torch::tensor({0.2f, 0.8f});
  s.ctx.extra["noise"] = noise;
  s.ctx.extra["time"] = t;
  auto gen = at::detail::createCPUGenerator(0);
  torch::Tensor loss = s.head->loss(s.ctx, s.state, actions, gen);
  auto tt = t.view({2, 1, 1});
  torch::Tensor v = s.head->velocity(s.ctx, s.state, tt * noise + (1 - tt) * actions, t);
  EXPECT_NEAR(loss.item<double>(), (v - (noise - actions)).pow(2).mean().item<double>(), 1e-6);
  // Without overrides the draws come from the generator: same seed, same loss.
  s.ctx.extra.clear();
  auto g1 = at::detail::createCPUGenerator(9), g2 = at::detail::createCPUGenerator(9);
  EXPECT_EQ(s.head->loss(s.ctx, s.state, actions, g1).item<double>(),
            s.head->loss(s.ctx, s.state, actions, g2).item<double>());
}

TEST(FlowMatching, TrainingTimesFollowTheShiftedBeta) {
  auto head = make_head();
  auto gen = at::detail::createCPUGenerator(11);
  torch::Tensor t = head->sample_time(20000, gen);
  EXPECT_GE(t.min().item<double>(), 0.001);
  EXPECT_LE(t.max().item<double>(), 1.0);
  // Beta(1.5, 1): mean 0.6, variance 0.06857 (std error of the mean over 20000 draws ~0.002).
  EXPECT_NEAR(t.mean().item<double>(), 0.6 * 0.999 + 0.001, 0.01);
  EXPECT_NEAR(t.var().item<double>(), 0.0685714 * 0.999 * 0.999, 0.005);
}

TEST(FlowMatching, BadInputsGiveClearErrors) {
  Tiny s;
  auto gen = at::detail::createCPUGenerator(0);
  auto x_t = torch::randn({2, 4, 3}), t = torch::ones({2});
  auto has = [](const std::string& msg, const std::string& what) {
    EXPECT_NE(msg.find(what), std::string::npos) << "'" << what << "' not in: " << msg;
  };
  std::string msg = vtla::test::error_of([&] { s.head->velocity(s.ctx, torch::randn({2, 6}), x_t, t); });
  has(msg, "'state'");
  has(msg, "[2, 6]");
  has(msg, "[2, 5]");
  msg = vtla::test::error_of([&] { s.head->sample(s.ctx, torch::Tensor(), gen, 2); });
  has(msg, "'state'");
  auto nan_state = s.state.clone();
  nan_state[1][2] = NAN;
  has(vtla::test::error_of([&] { s.head->sample(s.ctx, nan_state, gen, 2); }), "NaN");
  msg = vtla::test::error_of([&] { s.head->loss(s.ctx, s.state, torch::randn({2, 4, 7}), gen); });
  has(msg, "[2, 4, 7]");
  has(msg, "[2, 4, 3]");
  has(vtla::test::error_of([&] { s.head->velocity(s.ctx, s.state, torch::randn({2, 5, 3}), t); }), "[2, 5, 3]");

  // A backbone of another depth or head layout than the expert's.
  msg = vtla::test::error_of([&] { s.head->sample(make_fusion({"depth=3"})->fuse(s.groups), s.state, gen, 2); });
  has(msg, "3 key");
  has(msg, "depth 2");
  msg = vtla::test::error_of([&] { s.head->sample(make_fusion({"head_dim=16"})->fuse(s.groups), s.state, gen, 2); });
  has(msg, "keys[0]");
  has(msg, "[2, 1, 9, 16]");
  has(msg, "[2, 1, 9, 8]");
  s.ctx.extra["noise"] = torch::randn({2, 4});
  has(vtla::test::error_of([&] { s.head->sample(s.ctx, s.state, gen, 2); }), "'noise'");
  has(vtla::test::error_of([&] { make_head({"time_beta_a=0"}); }), "time_beta_a");
  has(vtla::test::error_of([&] { make_head({"width=25"}); }), "even");
}

TEST(FlowMatching, WithoutStateDimThereIsNoStateToken) {
  auto head = make_head({"state_dim=0"});
  EXPECT_EQ(head->state_dict().count("state_proj.weight"), 0u);
  EXPECT_TRUE(torch::equal(head->suffix_ar(), torch::tensor({1, 0, 0, 0}, torch::kLong)));
  Tiny s;
  auto gen = at::detail::createCPUGenerator(0);
  EXPECT_EQ(vtla::shape_of(head->sample(s.ctx, torch::Tensor(), gen, 2)), (std::vector<int64_t>{2, 4, 3}));
  std::string msg = vtla::test::error_of([&] { head->sample(s.ctx, s.state, gen, 2); });
  EXPECT_NE(msg.find("state_dim is 0"), std::string::npos) << msg;
}

// Expert: Gemma stack (as the backbone's) + state_proj, action_in_proj, action_time_mlp_in/out,
// action_out_proj, each with bias.
static int64_t expert_count(int64_t W, int64_t depth, int64_t M, int64_t H, int64_t Hkv, int64_t hd, int64_t A,
                            int64_t S) {
  const int64_t gemma = depth * (2 * W + 2 * W * H * hd + 2 * W * Hkv * hd + 3 * W * M) + W;
  return gemma + (S * W + W) + (A * W + W) + (2 * W * W + W) + (W * W + W) + (W * A + A);
}

TEST(FlowMatching, MetaConstructionAndParameterCounts) {
  auto tiny = make_head({}, 0, /*meta=*/true);
  EXPECT_TRUE(tiny->parameters().front().is_meta());
  EXPECT_EQ(tiny->parameter_count(), expert_count(24, 2, 40, 2, 1, 8, 3, 5));
  EXPECT_EQ(tiny->parameter_count(/*trainable_only=*/true), tiny->parameter_count());
  EXPECT_EQ(make_head()->parameter_count(), expert_count(24, 2, 40, 2, 1, 8, 3, 5));
  // Paper: gemma_300m expert (width 1024, depth 18, MLP 4096, 8 heads, 1 KV head, head_dim 256),
  // action/state dim 32, horizon 50 (the defaults).
  auto paper = vtla::test::registry().create_action_head(vtla::parse_yaml("type: action_head.flow_matching\n"),
                                                         vtla::test::cpu_build(0, true));
  EXPECT_EQ(paper->horizon(), 50);
  EXPECT_EQ(expert_count(1024, 18, 4096, 8, 1, 256, 32, 32), 314713120);
  EXPECT_EQ(paper->parameter_count(), expert_count(1024, 18, 4096, 8, 1, 256, 32, 32));
}

TEST(FlowMatching, StateDictNamesFollowLerobot) {
  auto sd = make_head()->state_dict();
  for (const char* name : {"layers.0.self_attn.q_proj.weight", "layers.1.mlp.down_proj.weight", "norm.weight",
                           "state_proj.weight", "state_proj.bias", "action_in_proj.weight", "action_time_mlp_in.weight",
                           "action_time_mlp_out.bias", "action_out_proj.weight", "action_out_proj.bias"})
    EXPECT_EQ(sd.count(name), 1u) << name;
  EXPECT_EQ(vtla::shape_of(sd.at("action_time_mlp_in.weight")), (std::vector<int64_t>{24, 48}));
  EXPECT_EQ(vtla::shape_of(sd.at("action_out_proj.weight")), (std::vector<int64_t>{3, 24}));
}
