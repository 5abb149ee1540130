// encoder.vit: output shapes per pooling mode, masks, freezing, meta construction and parameter
// counts (against analytic formulas), sensor tokens, and bad inputs/configs.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "encoder_test_util.hpp"
#include "error_of.hpp"
#include "plugin_fixture.hpp"

using vtla::Encoder;
using vtla::test::error_of;
using vtla::test::make;
using vtla::test::tiny_obs;
using vtla::test::tiny_vit;

namespace {

// Parameters of a ViT from its sizes: the formula the meta counts must equal.
int64_t vit_params(int64_t D, int64_t depth, int64_t mlp, int64_t patch, int64_t image, bool cls, bool pre_norm,
                   bool patch_bias, int64_t projection = 0, bool projection_bias = false, int64_t sensor_rows = 0,
                   int64_t tokens_per_sensor = 0) {
  const int64_t n = (image / patch) * (image / patch) + (cls ? 1 : 0);
  const int64_t block = 2 * 2 * D + 4 * (D * D + D) + (D * mlp + mlp) + (mlp * D + D);
  int64_t total = 3 * patch * patch * D + (patch_bias ? D : 0) + n * D + (cls ? D : 0) + (pre_norm ? 2 * D : 0) +
                  depth * block + 2 * D;
  if (projection) total += D * projection + (projection_bias ? projection : 0);
  return total + sensor_rows * tokens_per_sensor * D;
}

}  // namespace

TEST(VitShapes, TokensOfEveryInputConcatenatedInOrder) {
  auto enc = make<Encoder>(tiny_vit("clip"));
  EXPECT_EQ(enc->input_keys(), (std::vector<std::string>{"images/base", "images/wrist"}));
  EXPECT_EQ(enc->output_width(), 32);
  vtla::Observation obs = tiny_obs();
  vtla::Tokens t = enc->encode(obs);
  t.check();
  EXPECT_EQ(vtla::shape_of(t.x), (std::vector<int64_t>{2, 2 * 17, 32}));
  EXPECT_TRUE(t.valid.all().item<bool>());
  EXPECT_EQ(t.ar.numel(), 34);
  EXPECT_EQ(t.ar.sum().item<int64_t>(), 0);
  EXPECT_NE(t.source.find("encoder.vit"), std::string::npos);
  EXPECT_NE(t.source.find("images/wrist"), std::string::npos);
  // The second half is the wrist image alone: same weights, same tokens as a one-input encoder.
  auto wrist_only = make<Encoder>(tiny_vit("clip", "", "[images/wrist]"));
  vtla::Tokens w = wrist_only->encode(obs);
  EXPECT_LT(vtla::test::max_abs(w.x, t.x.narrow(1, 17, 17)), 1e-5);
}

TEST(VitShapes, PoolingModesAndProjection) {
  vtla::Observation obs = tiny_obs();
  struct Case { std::string flavour, extra; int64_t tokens, width; };
  for (const Case& c : {Case{"siglip", "", 16, 32}, Case{"clip", "pooling: cls\n", 1, 32},
                        Case{"clip", "pooling: mean\nprojection: 48\n", 1, 48},
                        Case{"siglip", "pooling: map\nprojection: 64\n", 1, 64},
                        Case{"tac", "", 1 + 5 + 16, 32}, Case{"tac", "tokens_per_sensor: 3\npooling: cls\n", 1, 32}}) {
    SCOPED_TRACE(c.flavour + " " + c.extra);
    auto enc = make<Encoder>(tiny_vit(c.flavour, c.extra));
    vtla::Tokens t = enc->encode(obs);
    t.check();
    EXPECT_EQ(vtla::shape_of(t.x), (std::vector<int64_t>{2, 2 * c.tokens, c.width}));
    EXPECT_EQ(enc->output_width(), c.width);
  }
}

TEST(VitShapes, MeanPoolingAveragesThePatchTokensOnly) {
  vtla::Observation obs = tiny_obs();
  auto tokens = make<Encoder>(tiny_vit("tac", "", "[images/wrist]"));
  auto mean = make<Encoder>(tiny_vit("tac", "pooling: mean\n", "[images/wrist]"));
  torch::Tensor all = tokens->encode(obs).x;  // [B, 1+5+16, D]
  EXPECT_LT(vtla::test::max_abs(mean->encode(obs).x, all.narrow(1, 6, 16).mean(1, true)), 1e-5);
}

TEST(VitShapes, ImageMasksMarkTheTokensOfThatInput) {
  vtla::Observation obs = tiny_obs();
  obs.image_masks["images/wrist"] = torch::tensor({true, false});
  auto enc = make<Encoder>(tiny_vit("siglip"));
  vtla::Tokens t = enc->encode(obs);
  EXPECT_TRUE(t.valid.narrow(1, 0, 16).all().item<bool>());        // base: no mask given
  EXPECT_TRUE(t.valid[0].narrow(0, 16, 16).all().item<bool>());    // wrist, sample 0
  EXPECT_FALSE(t.valid[1].narrow(0, 16, 16).any().item<bool>());   // wrist, sample 1 masked
}

TEST(VitTraining, FreezeStopsGradientsUnfrozenGetsThem) {
  vtla::Observation obs = tiny_obs();
  auto frozen = make<Encoder>(tiny_vit("clip", "freeze: true\n"));
  EXPECT_EQ(frozen->parameter_count(/*trainable_only=*/true), 0);
  EXPECT_GT(frozen->parameter_count(), 0);
  EXPECT_FALSE(frozen->encode(obs).x.requires_grad());

  auto live = make<Encoder>(tiny_vit("clip"));
  EXPECT_EQ(live->parameter_count(true), live->parameter_count());
  live->encode(obs).x.pow(2).sum().backward();
  for (const auto& item : live->named_parameters()) {
    ASSERT_TRUE(item.value().grad().defined()) << item.key();
  }
  EXPECT_GT(live->named_parameters()["blocks.0.attn.q.weight"].grad().abs().sum().item<double>(), 0.0);
}

TEST(VitTactile, SensorRowsDifferAndUniversalProbOnlyActsInTraining) {
  vtla::Observation obs = tiny_obs();
  const std::string in = "[tactile/gripper]";
  auto hand = make<Encoder>(tiny_vit("tac", "sensor: paxini_hand\npooling: cls\n", in));
  auto universal = make<Encoder>(tiny_vit("tac", "sensor: universal\npooling: cls\n", in));
  auto always = make<Encoder>(tiny_vit("tac", "sensor: paxini_hand\npooling: cls\nuniversal_prob: 1\n", in));
  // Same seed -> same weights; only the selected sensor row differs.
  universal->load_weights(hand->state_dict());
  always->load_weights(hand->state_dict());
  hand->eval(); universal->eval(); always->eval();
  torch::Tensor h = hand->encode(obs).x, u = universal->encode(obs).x;
  EXPECT_GT(vtla::test::max_abs(h, u), 1e-4);
  EXPECT_LT(vtla::test::max_abs(always->encode(obs).x, h), 1e-6);  // eval: the configured row
  always->train();
  EXPECT_LT(vtla::test::max_abs(always->encode(obs).x, u), 1e-6);  // training, p = 1: universal
  EXPECT_EQ(vtla::shape_of(hand->named_parameters()["sensor_tokens"]), (std::vector<int64_t>{3, 5, 32}));
}

TEST(VitMeta, MetaCountsEqualCpuCountsAndTheFormula) {
  const std::string blocks[] = {tiny_vit("clip", "projection: 16\n"), tiny_vit("siglip", "pooling: map\n"),
                                tiny_vit("tac", "sensors: [a, b, c]\n")};
  for (const auto& yaml : blocks) {
    auto cpu = make<Encoder>(yaml);
    auto meta = make<Encoder>(yaml, vtla::test::cpu_build(0, /*meta=*/true));
    EXPECT_EQ(meta->parameter_count(), cpu->parameter_count()) << yaml;
    EXPECT_TRUE(meta->named_parameters()["pos_embed"].is_meta());
  }
  EXPECT_EQ(make<Encoder>(blocks[0])->parameter_count(),
            vit_params(32, 2, 64, 8, 32, true, true, false, 16, false));
  EXPECT_EQ(make<Encoder>(blocks[2])->parameter_count(),
            vit_params(32, 2, 64, 8, 32, true, true, false, 0, false, 4, 5));
}

TEST(VitMeta, PaperScaleCountsOnMeta) {
  const auto meta = vtla::test::cpu_build(0, true);
  // pi0's SigLIP So400m/14 at 224 px, no pooling, linear 1152 -> 2048 to the backbone width.
  auto siglip = make<Encoder>(
      "type: encoder.vit\nflavour: siglip\ninputs: [images/base]\nimage_size: 224\npatch_size: 14\n"
      "width: 1152\ndepth: 27\nheads: 16\nmlp_dim: 4304\nprojection: 2048\n", meta);
  const int64_t so400m = vit_params(1152, 27, 4304, 14, 224, false, false, true);
  EXPECT_EQ(siglip->parameter_count(), so400m + 1152 * 2048 + 2048);
  EXPECT_EQ(siglip->output_width(), 2048);
  // AnyTouch's CLIP ViT-L/14 (224 px, projection 768) as the tactile path, plain and with sensor tokens.
  const std::string vitl = "inputs: [tactile/gripper]\nimage_size: 224\npatch_size: 14\nwidth: 1024\ndepth: 24\n"
                           "heads: 16\nmlp_dim: 4096\nprojection: 768\n";
  auto clip = make<Encoder>("type: encoder.vit\nflavour: clip\n" + vitl, meta);
  auto tac = make<Encoder>("type: encoder.vit\nflavour: tac\n" + vitl, meta);
  const int64_t vit_l = vit_params(1024, 24, 4096, 14, 224, true, true, false, 768, false);
  EXPECT_EQ(clip->parameter_count(), vit_l);
  EXPECT_EQ(tac->parameter_count(), vit_l + 3 * 5 * 1024);  // universal + 2 sensors, 5 tokens each
  std::cout << "SigLIP So400m/14 + projection: " << siglip->parameter_count() << " (" << so400m
            << " + " << 1152 * 2048 + 2048 << ")\nCLIP ViT-L/14 + projection 768: " << clip->parameter_count()
            << "\ntac ViT-L/14 + projection 768: " << tac->parameter_count() << "\n";
}

TEST(VitErrors, BadImagesNameTheKeyAndBothShapes) {
  auto enc = make<Encoder>(tiny_vit("clip"));
  vtla::Observation obs = tiny_obs();
  obs.images["images/wrist"] = torch::zeros({2, 3, 28, 28});
  std::string e = error_of([&] { enc->encode(obs); });
  EXPECT_NE(e.find("images/wrist"), std::string::npos) << e;
  EXPECT_NE(e.find("[2, 3, 28, 28]"), std::string::npos) << e;
  EXPECT_NE(e.find("[B,3,32,32]"), std::string::npos) << e;

  obs = tiny_obs();
  obs.images["images/base"] = torch::zeros({2, 3, 32, 32}, torch::kByte);  // uint8 must be HWC
  e = error_of([&] { enc->encode(obs); });
  EXPECT_NE(e.find("images/base"), std::string::npos) << e;
  EXPECT_NE(e.find("[B,32,32,3]"), std::string::npos) << e;

  obs = tiny_obs();
  obs.images["images/base"] = torch::zeros({2, 3, 32, 32}, torch::kInt);
  e = error_of([&] { enc->encode(obs); });
  EXPECT_NE(e.find("dtype"), std::string::npos) << e;
  EXPECT_NE(e.find("images/base"), std::string::npos) << e;

  obs = tiny_obs();
  obs.images["images/wrist"].narrow(0, 1, 1).narrow(2, 3, 1).fill_(NAN);
  e = error_of([&] { enc->encode(obs); });
  EXPECT_NE(e.find("NaN"), std::string::npos) << e;

  obs = tiny_obs();
  obs.images.erase("images/wrist");
  e = error_of([&] { enc->encode(obs); });
  EXPECT_NE(e.find("'images/wrist'"), std::string::npos) << e;
  EXPECT_NE(e.find("images/base, tactile/gripper"), std::string::npos) << e;  // the keys present

  obs = tiny_obs();
  obs.images["images/wrist"] = torch::zeros({3, 3, 32, 32});
  e = error_of([&] { enc->encode(obs); });
  EXPECT_NE(e.find("batch 3"), std::string::npos) << e;
}

TEST(VitErrors, BadConfigsNameTheKey) {
  EXPECT_NE(error_of([&] { make<Encoder>(tiny_vit("siglip", "pooling: cls\n")); }).find("class token"), std::string::npos);
  EXPECT_NE(error_of([&] { make<Encoder>(tiny_vit("clip", "patch_size: 7\n")); }).find("patch_size"), std::string::npos);
  EXPECT_NE(error_of([&] { make<Encoder>(tiny_vit("clip", "heads: 5\n")); }).find("heads"), std::string::npos);
  const std::string e = error_of([&] { make<Encoder>(tiny_vit("tac", "sensor: gelsight\n")); });
  EXPECT_NE(e.find("gelsight"), std::string::npos) << e;
  EXPECT_NE(e.find("universal, paxini_gripper, paxini_hand"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { make<Encoder>(tiny_vit("dino")); }).find("dino"), std::string::npos);
}

TEST(VitOverrides, TorchvisionArchitectureIsClipWithOverrides) {
  auto tv = make<Encoder>(tiny_vit("clip", "activation: gelu\npre_norm: false\nlayer_norm_eps: 1e-6\npatch_bias: true\n"));
  auto sd = tv->state_dict();
  EXPECT_EQ(sd.count("pre_norm.weight"), 0u);
  EXPECT_EQ(sd.count("patch_embed.bias"), 1u);
  EXPECT_EQ(sd.count("cls_token"), 1u);
  auto clip = make<Encoder>(tiny_vit("clip"));
  EXPECT_EQ(clip->state_dict().count("pre_norm.weight"), 1u);
  EXPECT_EQ(clip->state_dict().count("patch_embed.bias"), 0u);
}
