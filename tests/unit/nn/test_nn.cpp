// The shared neural building blocks: attention against a direct formula, pi0 masks, RoPE, meta
// parameters, seeded initialisation (chunked and parallel for large tensors), the Gemma MLP's
// blocked inference path against its training graph.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/nn/activations.hpp"
#include "vtla/nn/attention.hpp"
#include "vtla/nn/gemma.hpp"
#include "vtla/nn/layers.hpp"

using namespace vtla;

TEST(Attention, MultiQueryMatchesRepeatedHeads) {
  torch::manual_seed(0);
  auto q = torch::randn({2, 4, 5, 8}), k = torch::randn({2, 1, 7, 8}), v = torch::randn({2, 1, 7, 8});
  auto mask = torch::rand({2, 5, 7}) > 0.3;
  mask.index_put_({torch::indexing::Slice(), torch::indexing::Slice(), 0}, true);
  auto out = nn::attention(q, k, v, mask, 0.125);
  auto kr = k.expand({2, 4, 7, 8}), vr = v.expand({2, 4, 7, 8});
  auto s = torch::matmul(q, kr.transpose(-1, -2)) * 0.125;
  s = s.masked_fill(mask.unsqueeze(1).logical_not(), -INFINITY);
  auto ref = torch::matmul(torch::softmax(s, -1), vr);
  EXPECT_LT((out - ref).abs().max().item<double>(), 1e-5);
}

TEST(Attention, FullyMaskedRowIsZeroNotNaN) {
  auto q = torch::randn({1, 2, 3, 4}), k = torch::randn({1, 2, 3, 4});
  auto mask = torch::ones({1, 3, 3}, torch::kBool);
  mask[0][1] = false;
  auto out = nn::attention(q, k, k, mask, 0.5);
  EXPECT_FALSE(out.isnan().any().item<bool>());
  EXPECT_EQ(out.select(2, 1).abs().max().item<double>(), 0.0);
}

TEST(Masks, Pi0Rules) {
  // prefix (3 tokens, ar 0), state (ar 1), actions (ar 1, 0)
  auto ar = torch::tensor({0, 0, 0, 1, 1, 0});
  auto valid = torch::ones({1, 6}, torch::kBool);
  valid[0][2] = false;
  auto m = nn::prefix_mask(valid, ar)[0];
  EXPECT_TRUE(m[0][1].item<bool>());   // prefix bidirectional
  EXPECT_FALSE(m[0][3].item<bool>());  // prefix never sees state
  EXPECT_FALSE(m[0][2].item<bool>());  // invalid key
  EXPECT_TRUE(m[3][0].item<bool>());   // state sees prefix
  EXPECT_FALSE(m[3][4].item<bool>());  // state does not see actions
  EXPECT_TRUE(m[5][4].item<bool>());   // actions see each other
  EXPECT_TRUE(m[4][5].item<bool>());
  EXPECT_TRUE(m[4][3].item<bool>());   // actions see state
  auto pos = nn::positions_from_valid(valid);
  EXPECT_EQ(pos[0][3].item<int64_t>(), 2);
}

TEST(Rope, RotatesPairsByPositionFrequency) {
  auto x = torch::randn({1, 1, 3, 4});
  auto pos = torch::tensor({{0, 1, 5}});
  auto y = nn::rope(x, pos, 10000.0);
  EXPECT_LT((y.select(2, 0) - x.select(2, 0)).abs().max().item<double>(), 1e-6);  // position 0: identity
  // Position 5, pair (0, 2) with frequency 1: rotation by 5 rad.
  double a = x[0][0][2][0].item<double>(), b = x[0][0][2][2].item<double>();
  EXPECT_NEAR(y[0][0][2][0].item<double>(), a * std::cos(5.0) - b * std::sin(5.0), 1e-5);
  EXPECT_NEAR(y[0][0][2][2].item<double>(), b * std::cos(5.0) + a * std::sin(5.0), 1e-5);
  EXPECT_NEAR(y.norm().item<double>(), x.norm().item<double>(), 1e-4);  // rotations keep norms
}

TEST(Params, MetaAllocatesNothingAndCounts) {
  BuildOptions b;
  b.tensor_options = torch::TensorOptions().dtype(torch::kFloat32).device(torch::kMeta);
  nn::ParamFactory pf(b);
  nn::Linear lin(pf, 4096, 4096);
  EXPECT_TRUE(lin.weight.is_meta());
  EXPECT_EQ(lin.weight.numel() + lin.bias.numel(), 4096 * 4096 + 4096);
  auto y = lin.forward(torch::empty({2, 4096}, b.tensor_options));
  EXPECT_EQ(y.size(1), 4096);
}

TEST(Params, SeededInitIsReproducibleAndChildSeedsDiffer) {
  BuildOptions b;
  b.seed = 7;
  nn::ParamFactory a(b), c(b);
  auto w1 = a.normal({8}, 1.0), w2 = c.normal({8}, 1.0);
  EXPECT_TRUE(torch::equal(w1, w2));
  nn::ParamFactory d(a.child_build(0)), e(a.child_build(1));
  EXPECT_FALSE(torch::equal(d.normal({8}, 1.0), e.normal({8}, 1.0)));
  b.random_init = false;
  nn::ParamFactory z(b);
  EXPECT_EQ(z.normal({8}, 1.0).abs().sum().item<double>(), 0.0);
}

TEST(Params, LargeTensorsDrawTheSameValuesAtAnyThreadCount) {
  // Above 4M values a tensor is filled in chunks of its own generators, in parallel.
  BuildOptions b;
  b.seed = 3;
  const int before = at::get_num_threads();
  at::set_num_threads(1);
  nn::ParamFactory one(b);
  torch::Tensor w1 = one.normal({2100, 2100}, 0.02), u1 = one.uniform({4500000}, 0.5);
  at::set_num_threads(2);
  nn::ParamFactory two(b);
  torch::Tensor w2 = two.normal({2100, 2100}, 0.02), u2 = two.uniform({4500000}, 0.5);
  at::set_num_threads(before);
  EXPECT_TRUE(torch::equal(w1, w2));
  EXPECT_TRUE(torch::equal(u1, u2));
  // The chunks are not copies of one another, and the statistics are those asked for.
  torch::Tensor flat = w1.reshape({-1});
  EXPECT_FALSE(torch::equal(flat.narrow(0, 0, 1000), flat.narrow(0, int64_t{1} << 22, 1000)));
  EXPECT_NEAR(w1.std().item<double>(), 0.02, 1e-4);
  EXPECT_NEAR(u1.abs().max().item<double>(), 0.5, 1e-3);
  EXPECT_LE(u1.abs().max().item<double>(), 0.5);
}

TEST(Gemma, BlockedInferenceMlpMatchesTheTrainingGraph) {
  // 300 tokens x 8192 hidden units = 9.8 MB per activation: inference runs the MLP in blocks of
  // hidden units (down accumulated block by block); training runs the plain graph.
  BuildOptions b;
  b.seed = 11;
  nn::ParamFactory pf(b);
  nn::GemmaSizes s;
  s.width = 64;
  s.mlp_dim = 8192;
  nn::GemmaMLP mlp(pf, s);
  torch::Tensor x = torch::randn({1, 300, 64});
  torch::Tensor plain = mlp.forward(x);  // grad mode on: the training graph
  torch::Tensor blocked, small;
  {
    torch::NoGradGuard no_grad;
    blocked = mlp.forward(x);
    small = mlp.forward(x.narrow(1, 0, 3));  // one block: in place, no accumulation
  }
  EXPECT_LT((blocked - plain).abs().max().item<double>(), 1e-5 * plain.abs().max().item<double>());
  EXPECT_TRUE(torch::allclose(small, plain.narrow(1, 0, 3), 1e-5, 1e-6));
  EXPECT_EQ(blocked.sizes(), plain.sizes());
}

TEST(Norms, RmsNormUsesOnePlusWeight) {
  BuildOptions b;
  nn::ParamFactory pf(b);
  nn::RMSNorm n(pf, 4);
  auto x = torch::tensor({{1.0f, 2.0f, 3.0f, 4.0f}});
  auto y = n.forward(x);
  double rms = std::sqrt((1 + 4 + 9 + 16) / 4.0 + 1e-6);
  EXPECT_NEAR(y[0][3].item<double>(), 4.0 / rms, 1e-5);
}

TEST(Activations, QuickGeluAndUnknownName) {
  auto x = torch::tensor({1.0f});
  EXPECT_NEAR(nn::quick_gelu(x).item<double>(), 1.0 / (1.0 + std::exp(-1.702)), 1e-6);
  EXPECT_THROW(nn::activate("gelu_fast", x), vtla::Error);
}
