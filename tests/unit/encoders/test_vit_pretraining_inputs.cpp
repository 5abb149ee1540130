// What the representation-learning stages ask of encoder.vit: visible patches only
// (`<key>#keep`, MAE), per-sample sensor-token rows (`<key>#sensor`), and a patch kernel trained at
// another patch size loaded through PI-resize.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <iostream>

#include "encoder_test_util.hpp"
#include "error_of.hpp"
#include "plugin_fixture.hpp"

using vtla::Encoder;
using vtla::test::error_of;
using vtla::test::make;
using vtla::test::max_abs;
using vtla::test::tiny_vit;

namespace {

vtla::Observation tactile_obs(int64_t B, uint64_t seed = 3) {
  torch::manual_seed(seed);
  vtla::Observation obs;
  obs.tactile["tactile/gripper"] = torch::rand({B, 3, 32, 32}) * 2 - 1;
  return obs;
}

}  // namespace

TEST(VitVisiblePatches, KeepingEveryPatchInOrderIsTheFullPass) {
  auto enc = make<Encoder>(tiny_vit("tac", "sensor: paxini_gripper\n", "[tactile/gripper]"));
  enc->train(false);
  vtla::Observation obs = tactile_obs(2);
  const torch::Tensor full = enc->encode(obs).x;
  obs.image_masks["tactile/gripper#keep"] = torch::arange(16, torch::kLong).repeat({2, 1});
  EXPECT_LT(max_abs(enc->encode(obs).x, full), 1e-6);
}

TEST(VitVisiblePatches, KeptPatchesComeOutInKeepOrderAndThePrefixStays) {
  auto enc = make<Encoder>(tiny_vit("tac", "sensor: paxini_gripper\n", "[tactile/gripper]"));
  enc->train(false);
  vtla::Observation obs = tactile_obs(2);
  // Attention without positions of its own is permutation-equivariant: a permuted keep permutes
  // the patch outputs; prefix = CLS + 5 sensor tokens.
  const torch::Tensor perm = torch::randperm(16, torch::kLong);
  obs.image_masks["tactile/gripper#keep"] = torch::arange(16, torch::kLong).repeat({2, 1});
  const torch::Tensor ordered = enc->encode(obs).x;
  obs.image_masks["tactile/gripper#keep"] = perm.repeat({2, 1});
  const torch::Tensor permuted = enc->encode(obs).x;
  EXPECT_LT(max_abs(permuted.narrow(1, 6, 16), ordered.narrow(1, 6, 16).index_select(1, perm)), 1e-5);
  EXPECT_LT(max_abs(permuted.narrow(1, 0, 6), ordered.narrow(1, 0, 6)), 1e-5);
  // A quarter of the patches: 6 + 4 tokens.
  obs.image_masks["tactile/gripper#keep"] = perm.narrow(0, 0, 4).repeat({2, 1});
  const vtla::Tokens t = enc->encode(obs);
  t.check();
  EXPECT_EQ(vtla::shape_of(t.x), (std::vector<int64_t>{2, 10, 32}));
}

TEST(VitVisiblePatches, BadKeepIndicesAreErrorsNamingTheKey) {
  auto enc = make<Encoder>(tiny_vit("clip", "", "[tactile/gripper]"));
  vtla::Observation obs = tactile_obs(2);
  obs.image_masks["tactile/gripper#keep"] = torch::full({2, 3}, 16, torch::kLong);
  EXPECT_NE(error_of([&] { enc->encode(obs); }).find("tactile/gripper#keep'] holds a patch index outside [0, 16)"),
            std::string::npos);
  obs.image_masks["tactile/gripper#keep"] = torch::zeros({3, 3}, torch::kLong);
  EXPECT_NE(error_of([&] { enc->encode(obs); }).find("expected int64 [2, K]"), std::string::npos);
}

TEST(VitSensorRows, PerSampleRowsPickEachSamplesSensorTokens) {
  auto gripper = make<Encoder>(tiny_vit("tac", "sensor: paxini_gripper\n", "[tactile/gripper]"));
  auto hand = make<Encoder>(tiny_vit("tac", "sensor: paxini_hand\n", "[tactile/gripper]"));  // same seed: same weights
  gripper->train(false), hand->train(false);
  vtla::Observation obs = tactile_obs(2);
  const torch::Tensor g = gripper->encode(obs).x, h = hand->encode(obs).x;
  obs.image_masks["tactile/gripper#sensor"] = torch::tensor({1, 2}, torch::kLong);  // rows: gripper, hand
  const torch::Tensor mixed = gripper->encode(obs).x;
  EXPECT_LT(max_abs(mixed[0], g[0]), 1e-6);
  EXPECT_LT(max_abs(mixed[1], h[1]), 1e-6);
  obs.image_masks["tactile/gripper#sensor"] = torch::tensor({0, 3}, torch::kLong);
  EXPECT_NE(error_of([&] { gripper->encode(obs); }).find("sensor-token rows in [0, 3)"), std::string::npos);
}

TEST(VitPatchResample, AKernelTrainedAtPatch8LoadsAtPatch16GivingTheSameProjection) {
  // Upsampling is exact: the patch-16 kernel applied to a bilinearly doubled image equals the
  // patch-8 kernel on the image (FlexiViT's PI-resize).
  auto small = make<Encoder>(tiny_vit("siglip", "pooling: tokens\n", "[tactile/gripper]"));
  auto big = make<Encoder>("type: encoder.vit\nflavour: siglip\ninputs: [tactile/gripper]\nimage_size: 64\npatch_size: 16\n"
                           "width: 32\ndepth: 2\nheads: 2\nmlp_dim: 64\n");
  big->load_weights(small->state_dict(), true);
  const torch::Tensor w8 = small->state_dict().at("patch_embed.weight"), w16 = big->state_dict().at("patch_embed.weight");
  EXPECT_EQ(vtla::shape_of(w16), (std::vector<int64_t>{32, 3, 16, 16}));
  torch::manual_seed(5);
  const torch::Tensor x = torch::rand({2, 3, 8, 8}, torch::kFloat64);
  const torch::Tensor up = torch::nn::functional::interpolate(
      x, torch::nn::functional::InterpolateFuncOptions().size(std::vector<int64_t>{16, 16}).mode(torch::kBilinear).align_corners(false));
  const torch::Tensor a = torch::conv2d(x, w8.to(torch::kFloat64)), b = torch::conv2d(up, w16.to(torch::kFloat64));
  EXPECT_LT(max_abs(a, b), 1e-4);
  // Every other tensor is copied as it is.
  EXPECT_LT(max_abs(big->state_dict().at("pos_embed"), small->state_dict().at("pos_embed")), 0.0 + 1e-12);
}
