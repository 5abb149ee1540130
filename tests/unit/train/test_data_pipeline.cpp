// The training data pipeline's pieces: the split by episode (deterministic, never empty), the batch
// sampler (a permutation per (seed, epoch), exact resume from a position, rank slices that add up
// to the global batch), and camera augmentation (deterministic per seed, every factor within its
// configured range, wrist cameras only colour-jittered, the warp a real crop + rotation).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "vtla/core/error.hpp"
#include "vtla/train/augment.hpp"
#include "vtla/train/batch_sampler.hpp"
#include "vtla/train/episode_split.hpp"
#include "vtla/train/train_batch.hpp"

namespace vtla::train {
namespace {

std::vector<std::string> demos(int n) {
  std::vector<std::string> d;
  for (int i = 0; i < n; ++i) d.push_back("demo_" + std::to_string(i));
  return d;
}

TEST(EpisodeSplit, ByEpisodeDeterministicNeverEmpty) {
  const EpisodeSplit a = split_episodes(demos(40), 0.1, 7), b = split_episodes(demos(40), 0.1, 7);
  EXPECT_EQ(a.train, b.train);
  EXPECT_EQ(a.val, b.val);
  EXPECT_EQ(a.val.size(), 4u);
  EXPECT_EQ(a.train.size(), 36u);
  std::set<std::string> all(a.train.begin(), a.train.end());
  for (const auto& v : a.val) EXPECT_TRUE(all.insert(v).second) << v << " in both";
  EXPECT_EQ(all.size(), 40u);
  EXPECT_NE(split_episodes(demos(40), 0.1, 8).val, a.val);  // the seed decides which
  EXPECT_TRUE(std::is_sorted(a.train.begin(), a.train.end(), [](const std::string& x, const std::string& y) {
    return std::stoi(x.substr(5)) < std::stoi(y.substr(5));
  }));  // file order kept
  EXPECT_EQ(split_episodes(demos(3), 0.01, 1).val.size(), 1u);  // at least one
  EXPECT_EQ(split_episodes(demos(2), 0.5, 1).train.size(), 1u);
  EXPECT_TRUE(split_episodes(demos(1), 0.5, 1).val.empty());  // one episode: all of it trains
  EXPECT_TRUE(split_episodes(demos(5), 0.0, 1).val.empty());
  EXPECT_THROW(split_episodes({}, 0.1, 1), Error);
  EXPECT_THROW(split_episodes(demos(5), 1.0, 1), Error);
}

TEST(BatchSampler, EpochsResumeAndRanks) {
  BatchSampler s(103, 10, 5);
  EXPECT_EQ(s.batches_per_epoch(), 10);
  std::vector<std::vector<size_t>> seen;
  std::set<size_t> epoch0;
  for (int i = 0; i < 25; ++i) {
    seen.push_back(s.next());
    ASSERT_EQ(seen.back().size(), 10u);
    if (i < 10) epoch0.insert(seen.back().begin(), seen.back().end());
  }
  EXPECT_EQ(epoch0.size(), 100u);  // one epoch: distinct samples, the 3 left over dropped
  EXPECT_EQ(s.position().epoch, 2);
  EXPECT_EQ(s.position().batch, 5);
  EXPECT_NE(seen[0], seen[10]);  // a new order each epoch
  // Resume at batch 13 gives batches 13.. exactly.
  BatchSampler r(103, 10, 5);
  r.seek({1, 3});
  for (int i = 13; i < 25; ++i) EXPECT_EQ(r.next(), seen[static_cast<size_t>(i)]) << i;
  // Ranks' slices of a global batch: contiguous, disjoint, together the batch.
  const std::vector<size_t> g = seen[3];
  std::vector<size_t> joined;
  for (int rank = 0; rank < 3; ++rank) {
    const auto part = BatchSampler::slice(g, rank, 3);
    EXPECT_GE(part.size(), 3u);
    joined.insert(joined.end(), part.begin(), part.end());
  }
  EXPECT_EQ(joined, g);
  EXPECT_THROW(BatchSampler(5, 10, 0), Error);  // fewer samples than a batch
  EXPECT_THROW(r.seek({0, 11}), Error);
  EXPECT_THROW(BatchSampler::slice(g, 3, 3), Error);
}

std::vector<uint8_t> pattern(int h, int w) {
  std::vector<uint8_t> img(static_cast<size_t>(h * w * 3));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &img[static_cast<size_t>((y * w + x) * 3)];
      p[0] = static_cast<uint8_t>(4 * x), p[1] = static_cast<uint8_t>(4 * y), p[2] = static_cast<uint8_t>((x * y) % 200 + 20);
    }
  return img;
}

TEST(Augment, DeterministicAndWithinRanges) {
  AugmentSpec spec;  // openpi's: crop 0.95, +-5 deg, jitter 0.3 / 0.4 / 0.5
  std::mt19937_64 a(11), b(11);
  for (int i = 0; i < 2000; ++i) {
    const bool wrist = i % 4 == 0;
    const AugmentDraw d = draw_augmentation(spec, wrist, a), e = draw_augmentation(spec, wrist, b);
    EXPECT_EQ(d.angle_deg, e.angle_deg);
    EXPECT_EQ(d.brightness, e.brightness);
    if (wrist) {
      EXPECT_EQ(d.crop, 1.0);
      EXPECT_EQ(d.angle_deg, 0.0);
    } else {
      EXPECT_EQ(d.crop, 0.95);
      EXPECT_LE(std::abs(d.angle_deg), 5.0);
      EXPECT_GE(d.offset_x, 0.0);
      EXPECT_LE(d.offset_x, 1.0);
    }
    EXPECT_GE(d.brightness, 0.7);
    EXPECT_LE(d.brightness, 1.3);
    EXPECT_GE(d.contrast, 0.6);
    EXPECT_LE(d.contrast, 1.4);
    EXPECT_GE(d.saturation, 0.5);
    EXPECT_LE(d.saturation, 1.5);
  }
  AugmentSpec off = spec;
  off.enabled = false;
  const AugmentDraw id = draw_augmentation(off, false, a);
  const std::vector<uint8_t> img = pattern(32, 48);
  std::vector<uint8_t> out(img.size()), again(img.size());
  augment_image(img.data(), 32, 48, id, out.data());
  EXPECT_EQ(out, img);  // disabled: the image itself
  std::mt19937_64 c(3), d3(3);
  const AugmentDraw x = draw_augmentation(spec, false, c), y = draw_augmentation(spec, false, d3);
  augment_image(img.data(), 32, 48, x, out.data());
  augment_image(img.data(), 32, 48, y, again.data());
  EXPECT_EQ(out, again);  // same seed, same pixels
  EXPECT_NE(out, img);
}

TEST(Augment, WarpIsACropAndARotation) {
  const std::vector<uint8_t> img = pattern(40, 40);
  std::vector<uint8_t> out(img.size());
  // A centred half crop without rotation: output pixel (x, y) shows input (10 + x / 2, 10 + y / 2).
  AugmentDraw half;
  half.crop = 0.5;
  augment_image(img.data(), 40, 40, half, out.data());
  for (int y : {4, 20, 36})
    for (int x : {2, 18, 30}) {
      const double sx = 10 + (x + 0.5) / 2 - 0.5;  // pixel centres
      EXPECT_NEAR(out[static_cast<size_t>((y * 40 + x) * 3)], 4 * sx, 2.1) << x << "," << y;
    }
  // A 90 degree turn of the full image moves the red gradient (along x) onto the y axis.
  AugmentDraw turn;
  turn.angle_deg = 90;
  augment_image(img.data(), 40, 40, turn, out.data());
  int red_along_x = 0, red_along_y = 0;
  for (int i = 1; i < 39; ++i) {
    red_along_x += std::abs(out[static_cast<size_t>((20 * 40 + i + 1) * 3)] - out[static_cast<size_t>((20 * 40 + i) * 3)]);
    red_along_y += std::abs(out[static_cast<size_t>(((i + 1) * 40 + 20) * 3)] - out[static_cast<size_t>((i * 40 + 20) * 3)]);
  }
  EXPECT_LT(red_along_x, 10);
  EXPECT_GT(red_along_y, 100);
  // Brightness alone scales, saturating at 255.
  AugmentDraw bright;
  bright.brightness = 1.5;
  const std::vector<uint8_t> grey(12, 100), white(12, 200);
  std::vector<uint8_t> o(12);
  augment_image(grey.data(), 2, 2, bright, o.data());
  EXPECT_EQ(o, std::vector<uint8_t>(12, 150));
  augment_image(white.data(), 2, 2, bright, o.data());
  EXPECT_EQ(o, std::vector<uint8_t>(12, 255));
  AugmentDraw bad;
  bad.crop = 0;
  EXPECT_THROW(augment_image(grey.data(), 2, 2, bad, o.data()), Error);
}

TEST(TrainBatch, HistoryStepsShareOneAugmentationDraw) {
  // Two samples of two observation steps; each sample's steps hold the same image, so one draw per
  // (sample, camera) gives the two steps the same pixels, and the two samples other ones.
  const int64_t B = 2, T = 2, H = 32, W = 48;
  const std::vector<uint8_t> img = pattern(static_cast<int>(H), static_cast<int>(W));
  EpisodeBatch b;
  b.base_rgb = ByteArray({B, T, H, W, 3});
  for (int64_t i = 0; i < B * T; ++i) std::copy(img.begin(), img.end(), b.base_rgb.data.begin() + i * H * W * 3);
  b.state = FloatArray({B, T, 4});
  for (size_t i = 0; i < b.state.data.size(); ++i) b.state.data[i] = static_cast<float>(i);
  b.actions = FloatArray({B, 5, 3});
  b.prompts = {"a", "b"};
  const std::vector<ObservationKey> keys = {{"images/base", {H, W, 3}, "uint8", ""}, {"state", {4}, "float32", ""}};
  AugmentSpec spec;
  const TrainBatch tb = make_train_batch(b, keys, &spec, /*seed=*/5);
  const torch::Tensor im = tb.obs.images.at("images/base");
  ASSERT_EQ(im.sizes(), (std::vector<int64_t>{B, T, H, W, 3}));
  EXPECT_TRUE(im[0][0].equal(im[0][1]));
  EXPECT_TRUE(im[1][0].equal(im[1][1]));
  EXPECT_FALSE(im[0][0].equal(im[1][0]));
  ASSERT_EQ(tb.obs.state.sizes(), (std::vector<int64_t>{B, T, 4}));
  EXPECT_EQ(tb.obs.state[1][0][2].item<float>(), 10.0f);  // [b=1, t=0, 2] = (1 * 2 + 0) * 4 + 2
  // One step: [B, ...] as before.
  EpisodeBatch one = b;
  one.base_rgb = ByteArray({B, 1, H, W, 3});
  one.state = FloatArray({B, 1, 4});
  EXPECT_EQ(make_train_batch(one, keys, nullptr, 0).obs.images.at("images/base").sizes(), (std::vector<int64_t>{B, H, W, 3}));
}

}  // namespace
}  // namespace vtla::train
