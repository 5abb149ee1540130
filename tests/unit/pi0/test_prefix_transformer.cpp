// fusion.prefix_transformer: the Context it builds (shapes, masks, RoPE'd K/V per layer), which
// tokens influence which cache entries, input errors, meta construction and parameter counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <torch/torch.h>

#include "error_of.hpp"
#include "pi0_setup.hpp"

using namespace pi0test;

TEST(PrefixTransformer, ContextShapesAndMasks) {
  auto fusion = make_fusion();
  EXPECT_EQ(fusion->width(), 32);
  auto groups = prefix_groups();
  vtla::Context ctx = fusion->fuse(groups);
  ASSERT_EQ(ctx.keys.size(), 2u);
  ASSERT_EQ(ctx.values.size(), 2u);
  for (size_t l = 0; l < 2; ++l) {
    EXPECT_EQ(vtla::shape_of(ctx.keys[l]), (std::vector<int64_t>{2, 1, 9, 8}));
    EXPECT_EQ(vtla::shape_of(ctx.values[l]), (std::vector<int64_t>{2, 1, 9, 8}));
  }
  EXPECT_TRUE(torch::equal(ctx.prefix_valid, torch::cat({groups[0].valid, groups[1].valid}, 1)));
  EXPECT_TRUE(torch::equal(ctx.prefix_ar, torch::tensor({0, 0, 0, 0, 0, 0, 0, 1, 0}, torch::kLong)));
}

TEST(PrefixTransformer, UndefinedValidAndArMeanAllValidOneBlock) {
  auto fusion = make_fusion();
  auto groups = prefix_groups();
  groups[0].valid = torch::Tensor();
  groups[0].ar = torch::Tensor();
  vtla::Context ctx = fusion->fuse(groups);
  EXPECT_TRUE(ctx.prefix_valid.narrow(1, 0, 5).all().item<bool>());
  EXPECT_EQ(ctx.prefix_ar.narrow(0, 0, 5).sum().item<int64_t>(), 0);
}

// Layer-0 keys of a token depend on nothing but the token and its position; layer-1 keys depend on
// what the token attended to in layer 0. So the last layer's cache shows the mask.
TEST(PrefixTransformer, InvalidTokensAndLaterBlocksAreInvisible) {
  auto fusion = make_fusion();
  auto groups = prefix_groups();
  vtla::Context base = fusion->fuse(groups);

  // An invalid token (element 1, image token 2) changes nothing that a valid token caches.
  auto changed = prefix_groups();
  changed[0].x[1][2] += 5.0;
  vtla::Context c1 = fusion->fuse(changed);
  auto valid1 = base.prefix_valid[1];
  for (size_t l = 0; l < 2; ++l)
    EXPECT_LT(max_abs(c1.keys[l][1].index({torch::indexing::Slice(), valid1}),
                      base.keys[l][1].index({torch::indexing::Slice(), valid1})), 1e-6);

  // A token after the ar mark (element 1, prompt token 2, sequence index 7) is invisible to
  // indices 0..6, and visible to index 8 (same block).
  auto later = prefix_groups();
  later[1].x[1][2] += 5.0;
  vtla::Context c2 = fusion->fuse(later);
  using torch::indexing::Slice;
  EXPECT_LT(max_abs(c2.keys[1][1].index({Slice(), Slice(0, 7)}), base.keys[1][1].index({Slice(), Slice(0, 7)})), 1e-6);
  EXPECT_GT(max_abs(c2.keys[1][1].index({Slice(), 8}), base.keys[1][1].index({Slice(), 8})), 1e-4);
  // ... while a token before the mark is visible to everything valid.
  auto earlier = prefix_groups();
  earlier[0].x[0][0] += 5.0;
  vtla::Context c3 = fusion->fuse(earlier);
  EXPECT_GT(max_abs(c3.keys[1][0].index({Slice(), 6}), base.keys[1][0].index({Slice(), 6})), 1e-4);
}

TEST(PrefixTransformer, KeysCarryRoPEAtValidPositions) {
  // Identical token content at two sequence places gets identical values but rotated keys; with
  // an invalid token in between, positions skip it (cumsum(valid) - 1).
  auto fusion = make_fusion();
  auto row = torch::randn({1, 1, 32});
  vtla::Tokens g{row.expand({1, 3, 32}).clone(), torch::tensor({{true, false, true}}), torch::zeros({3}, torch::kLong), "x"};
  vtla::Context ctx = fusion->fuse({g});
  EXPECT_LT(max_abs(ctx.values[0][0][0][0], ctx.values[0][0][0][2]), 1e-6);
  EXPECT_GT(max_abs(ctx.keys[0][0][0][0], ctx.keys[0][0][0][2]), 1e-4);
  // Position 1 (after skipping the invalid token) rotates the same as a valid neighbour would.
  vtla::Tokens two{row.expand({1, 2, 32}).clone(), torch::ones({1, 2}, torch::kBool), torch::zeros({2}, torch::kLong), "y"};
  vtla::Context ref = fusion->fuse({two});
  EXPECT_LT(max_abs(ctx.keys[0][0][0][2], ref.keys[0][0][0][1]), 1e-5);
}

TEST(PrefixTransformer, BadInputsNameTheGroupAndShapes) {
  auto fusion = make_fusion();
  auto groups = prefix_groups();
  groups[1] = prefix_groups(24)[1];
  std::string msg = vtla::test::error_of([&] { fusion->fuse(groups); });
  EXPECT_NE(msg.find("'prompt'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("24"), std::string::npos) << msg;
  EXPECT_NE(msg.find("32"), std::string::npos) << msg;

  groups = prefix_groups();
  groups[1].x = groups[1].x.narrow(0, 0, 1);
  groups[1].valid = groups[1].valid.narrow(0, 0, 1);
  msg = vtla::test::error_of([&] { fusion->fuse(groups); });
  EXPECT_NE(msg.find("batch"), std::string::npos) << msg;

  groups = prefix_groups();
  groups[0].x[0][0][0] = NAN;
  msg = vtla::test::error_of([&] { fusion->fuse(groups); });
  EXPECT_NE(msg.find("images/base"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;

  groups = prefix_groups();
  groups[0].ar = torch::zeros({4}, torch::kLong);
  msg = vtla::test::error_of([&] { fusion->fuse(groups); });
  EXPECT_NE(msg.find("images/base"), std::string::npos) << msg;

  EXPECT_NE(vtla::test::error_of([&] { fusion->fuse({}); }).find("no token groups"), std::string::npos);
  std::string bad_heads = vtla::test::error_of([&] { make_fusion({"heads=3", "kv_heads=2"}); });
  EXPECT_NE(bad_heads.find("kv_heads"), std::string::npos) << bad_heads;
}

TEST(PrefixTransformer, StateDictNamesFollowGemma) {
  auto sd = make_fusion()->state_dict();
  for (const char* name : {"layers.0.input_layernorm.weight", "layers.0.self_attn.q_proj.weight",
                           "layers.1.self_attn.k_proj.weight", "layers.1.self_attn.v_proj.weight",
                           "layers.1.self_attn.o_proj.weight", "layers.1.post_attention_layernorm.weight",
                           "layers.1.mlp.gate_proj.weight", "layers.1.mlp.up_proj.weight",
                           "layers.1.mlp.down_proj.weight", "norm.weight"})
    EXPECT_EQ(sd.count(name), 1u) << name;
  EXPECT_EQ(vtla::shape_of(sd.at("layers.0.self_attn.q_proj.weight")), (std::vector<int64_t>{16, 32}));
  EXPECT_EQ(vtla::shape_of(sd.at("layers.0.self_attn.k_proj.weight")), (std::vector<int64_t>{8, 32}));
  EXPECT_EQ(vtla::shape_of(sd.at("layers.0.self_attn.o_proj.weight")), (std::vector<int64_t>{32, 16}));
  EXPECT_EQ(sd.size(), 2u * 9u + 1u);
}

TEST(PrefixTransformer, OnlyThePartsActionsNeverUseAreFrozen) {
  auto fusion = make_fusion();
  std::vector<std::string> frozen;
  for (const auto& item : fusion->named_parameters(/*recurse=*/true))
    if (!item.value().requires_grad()) frozen.push_back(item.key());
  std::sort(frozen.begin(), frozen.end());
  EXPECT_EQ(frozen, (std::vector<std::string>{"layers.1.mlp.down_proj.weight", "layers.1.mlp.gate_proj.weight",
                                              "layers.1.mlp.up_proj.weight", "layers.1.post_attention_layernorm.weight",
                                              "layers.1.self_attn.o_proj.weight", "layers.1.self_attn.q_proj.weight",
                                              "norm.weight"}));
}

// Analytic count of a Gemma stack: per layer 2 norms (W each), q and o (W*H*hd each), k and v
// (W*Hkv*hd each), gate/up/down (W*M each); plus the final norm.
static int64_t gemma_count(int64_t W, int64_t depth, int64_t M, int64_t H, int64_t Hkv, int64_t hd) {
  return depth * (2 * W + 2 * W * H * hd + 2 * W * Hkv * hd + 3 * W * M) + W;
}

TEST(PrefixTransformer, MetaConstructionCountsWithoutAllocating) {
  auto tiny = make_fusion({}, 0, /*meta=*/true);
  EXPECT_TRUE(tiny->parameters().front().is_meta());
  EXPECT_EQ(tiny->parameter_count(), gemma_count(32, 2, 48, 2, 1, 8));
  EXPECT_EQ(make_fusion()->parameter_count(), gemma_count(32, 2, 48, 2, 1, 8));
  // Trainable: all but the last layer's q_proj, o_proj, post-attention norm, MLP and the final norm.
  EXPECT_EQ(tiny->parameter_count(/*trainable_only=*/true),
            gemma_count(32, 2, 48, 2, 1, 8) - (2 * 32 * 16 + 32 + 3 * 32 * 48 + 32));

  // Paper: gemma_2b backbone without the 257152 x 2048 embedding table (the text encoder's).
  auto paper = vtla::test::make<vtla::Fusion>("type: fusion.prefix_transformer\n", vtla::test::cpu_build(0, true));
  const int64_t expected = gemma_count(2048, 18, 16384, 8, 1, 256);
  EXPECT_EQ(expected, 1981884416);
  EXPECT_EQ(paper->parameter_count(), expected);
  EXPECT_EQ(paper->parameter_count() + 257152LL * 2048, 2508531712LL);  // ~2.5B, Gemma 2B with embeddings
}
