// The MAE pieces and zero-shot retrieval, on small fixed tensors.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"
#include "vtla/pretrain/mae.hpp"
#include "vtla/pretrain/retrieval.hpp"
#include "vtla/train/metrics_log.hpp"

using namespace vtla::pretrain;

TEST(Mae, PatchifyOrdersPatchesRowMajorWithChannelsLast) {
  // 1 image, 3 channels, 4 x 4, patch 2: patch k = (row k / 2, col k % 2).
  const torch::Tensor img = torch::arange(48, torch::kFloat).reshape({1, 3, 4, 4});
  const torch::Tensor p = patchify(img, 2);
  EXPECT_EQ(vtla::shape_of(p), (std::vector<int64_t>{1, 4, 12}));
  // Patch 1 (top right), pixel (0, 0), channel 1: img[0][1][0][2] = 16 + 2.
  EXPECT_EQ(p[0][1][1].item<float>(), 18.f);
  // Patch 2 (bottom left), pixel (1, 1), channel 2: img[0][2][3][1] = 32 + 13.
  EXPECT_EQ(p[0][2][(1 * 2 + 1) * 3 + 2].item<float>(), 45.f);
}

TEST(Mae, RandomMaskingKeepsAQuarterPerSampleDeterministically) {
  const PatchMasking a = random_masking(3, 16, 0.75, 7), b = random_masking(3, 16, 0.75, 7), c = random_masking(3, 16, 0.75, 8);
  EXPECT_EQ(vtla::shape_of(a.keep), (std::vector<int64_t>{3, 4}));
  EXPECT_TRUE(torch::equal(a.keep, b.keep));
  EXPECT_FALSE(torch::equal(a.keep, c.keep));
  EXPECT_FALSE(torch::equal(a.keep[0], a.keep[1]));  // per sample
  EXPECT_EQ(a.removed.sum().item<float>(), 3.f * 12.f);
  for (int64_t i = 0; i < 3; ++i)
    for (int64_t k = 0; k < 4; ++k) EXPECT_EQ(a.removed[i][a.keep[i][k]].item<float>(), 0.f);
}

TEST(Mae, SinCosPositionsMatchTheirDefinition) {
  const torch::Tensor p = sincos_positions_2d(8, 3);  // q = 2 frequencies: 1 and 10000^-0.5
  EXPECT_EQ(vtla::shape_of(p), (std::vector<int64_t>{9, 8}));
  const int64_t k = 5;  // row 1, column 2
  const double w1 = std::pow(10000.0, -0.5);
  EXPECT_NEAR(p[k][0].item<double>(), std::sin(2.0), 1e-6);
  EXPECT_NEAR(p[k][1].item<double>(), std::sin(2.0 * w1), 1e-6);
  EXPECT_NEAR(p[k][2].item<double>(), std::cos(2.0), 1e-6);
  EXPECT_NEAR(p[k][4].item<double>(), std::sin(1.0), 1e-6);
  EXPECT_NEAR(p[k][7].item<double>(), std::cos(1.0 * w1), 1e-6);
}

TEST(Mae, DecoderPredictsEveryPatchAndTheLossCountsOnlyRemovedOnes) {
  vtla::BuildOptions b;
  MaeDecoderConfig c;
  c.encoder_width = 16, c.width = 8, c.depth = 1, c.heads = 2, c.grid = 2, c.patch = 2;
  MaeDecoder dec(c, b);
  const PatchMasking m = random_masking(2, 4, 0.5, 1);
  const torch::Tensor tokens = torch::randn({2, 3 + 2, 16});  // 3 prefix tokens + 2 visible
  const torch::Tensor pred = dec.forward(tokens, m.keep, 3);
  EXPECT_EQ(vtla::shape_of(pred), (std::vector<int64_t>{2, 4, 12}));
  // The loss ignores kept patches: a target wrong only there gives the same loss.
  const torch::Tensor target = torch::randn({2, 4, 12});
  torch::Tensor shifted = target.clone();
  shifted += (1 - m.removed).unsqueeze(-1) * 5.0;
  EXPECT_NEAR(masked_patch_mse(pred, target, m.removed).item<double>(), masked_patch_mse(pred, shifted, m.removed).item<double>(), 1e-6);
  const double manual = ((pred - target).pow(2).mean(-1) * m.removed).sum().item<double>() / 4.0;
  EXPECT_NEAR(masked_patch_mse(pred, target, m.removed).item<double>(), manual, 1e-6);
  EXPECT_THROW(dec.forward(tokens, m.keep, 2), vtla::Error);
}

TEST(Retrieval, IdenticalCaptionsCountAsHitsAndChanceFollowsThem) {
  // Pair 2 retrieves pair 0's caption, which has the same text: a hit. Pair 3 retrieves pair 1's: a miss.
  const torch::Tensor img = torch::tensor({{1.f, 0.f}, {0.f, 1.f}, {1.f, 0.1f}, {0.1f, 1.f}});
  const torch::Tensor txt = torch::tensor({{1.f, 0.f}, {0.f, 1.f}, {-1.f, 0.f}, {0.f, -1.f}});
  const RetrievalScore s = zero_shot_retrieval(img, txt, {"a red box", "a blue ball", "a red box", "two cubes"});
  EXPECT_EQ(s.pairs, 4);
  EXPECT_DOUBLE_EQ(s.image_to_text, 0.75);  // 0, 1, 2 (via 0) hit; 3 retrieves "a blue ball"
  EXPECT_DOUBLE_EQ(s.chance, (0.5 + 0.25 + 0.5 + 0.25) / 4);
  EXPECT_THROW(zero_shot_retrieval(img, txt.narrow(0, 0, 3), {"a", "b", "c"}), vtla::Error);
}

TEST(StageMetrics, ExtraColumnsAreWrittenAndReadBackOnResume) {
  const std::string path = (std::filesystem::temp_directory_path() / "vtla_stage_metrics.csv").string();
  std::filesystem::remove(path);
  {
    vtla::train::MetricsLog log(path, -1, {"retrieval", "mae_loss"});
    for (int64_t s = 1; s <= 3; ++s) {
      vtla::train::MetricsRow r;
      r.step = s, r.loss = 1.0 / s, r.extra = {s == 3 ? 0.5 : std::nan(""), 0.1 * s};
      log.append(r);
    }
  }
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "step,epoch,loss,val_loss,lr,grad_norm,samples_per_s,data_wait_fraction,eval_success_rate,retrieval,mae_loss");
  vtla::train::MetricsLog resumed(path, 2, {"retrieval", "mae_loss"});
  ASSERT_EQ(resumed.rows().size(), 2u);
  EXPECT_TRUE(std::isnan(resumed.rows()[1].extra[0]));
  EXPECT_NEAR(resumed.rows()[1].extra[1], 0.2, 1e-9);
  EXPECT_THROW(vtla::train::MetricsLog(path, 2, {"other"}), vtla::Error);  // another stage's file
}

TEST(Retrieval, TopFiveAndGroupsOfAHundredCountTheOwnCaption) {
  // 200 pairs, image i nearest to text i: every measure is 1; with the texts reversed the nearest
  // caption is never the own one.
  const torch::Tensor f = torch::eye(200);
  std::vector<std::string> caps;
  for (int i = 0; i < 200; ++i) caps.push_back("caption " + std::to_string(i));
  const RetrievalScore s = zero_shot_retrieval(f, f, caps);
  EXPECT_DOUBLE_EQ(s.image_to_text_top5, 1.0);
  EXPECT_DOUBLE_EQ(s.image_to_text_100, 1.0);
  EXPECT_DOUBLE_EQ(s.chance_100, 0.01);
  EXPECT_NEAR(s.chance_top5, 5.0 / 200, 1e-12);
  const RetrievalScore r = zero_shot_retrieval(f, f.flip({0}), caps);
  EXPECT_DOUBLE_EQ(r.image_to_text, 0.0);
  EXPECT_LE(r.image_to_text_100, 0.01 + 1e-12);  // all-zero similarities: the first of each group wins
}
