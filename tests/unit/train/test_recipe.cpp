// The training recipe (recipe.hpp): the paper preset holds the paper's appendix values for both
// families, the tiny preset parses, bad blocks are errors naming file:line, and the schedule
// follows optax.warmup_cosine_decay_schedule (openpi's CosineDecaySchedule).
#include <gtest/gtest.h>

#include <cmath>

#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/train/recipe.hpp"

namespace vtla::train {
namespace {

const std::string kVariants = std::string(VTLA_SOURCE_DIR) + "/configs/variants/";

TrainRecipe recipe_of(const std::string& variant, const std::string& scale) {
  return TrainRecipe::from_config(load_variant(kVariants + variant, scale).at("train"));
}

TEST(TrainRecipe, PaperPresetsHoldTheAppendixValues) {
  const TrainRecipe pi0 = recipe_of("omnivtla.yaml", "paper");
  EXPECT_EQ(pi0.steps, 30000);
  EXPECT_EQ(pi0.batch, 32);
  EXPECT_EQ(pi0.optimizer.type, "adamw");
  EXPECT_DOUBLE_EQ(pi0.optimizer.beta1, 0.9);
  EXPECT_DOUBLE_EQ(pi0.optimizer.beta2, 0.95);
  EXPECT_DOUBLE_EQ(pi0.optimizer.eps, 1e-8);
  EXPECT_DOUBLE_EQ(pi0.optimizer.weight_decay, 1e-10);
  EXPECT_TRUE(pi0.optimizer.no_decay.empty());  // openpi: no mask
  EXPECT_DOUBLE_EQ(pi0.schedule.peak_lr, 2.5e-5);
  EXPECT_EQ(pi0.schedule.warmup_steps, 1000);
  EXPECT_EQ(pi0.schedule.decay_steps, 30000);
  EXPECT_DOUBLE_EQ(pi0.schedule.final_lr, 2.5e-6);
  EXPECT_DOUBLE_EQ(pi0.clip_grad_norm, 1.0);
  EXPECT_TRUE(pi0.ema.enabled);
  EXPECT_DOUBLE_EQ(pi0.ema.decay, 0.99);
  EXPECT_DOUBLE_EQ(pi0.augment.crop_scale, 0.95);
  EXPECT_DOUBLE_EQ(pi0.augment.rotate_deg, 5.0);
  EXPECT_DOUBLE_EQ(pi0.augment.brightness, 0.3);
  EXPECT_DOUBLE_EQ(pi0.augment.contrast, 0.4);
  EXPECT_DOUBLE_EQ(pi0.augment.saturation, 0.5);
  EXPECT_EQ(pi0.augment.wrist_cameras, std::vector<std::string>{"images/wrist"});

  const TrainRecipe dp = recipe_of("dp.yaml", "paper");
  EXPECT_EQ(dp.steps, 200000);
  EXPECT_EQ(dp.batch, 32);
  EXPECT_EQ(dp.n_obs_steps, 2);
  EXPECT_DOUBLE_EQ(dp.optimizer.beta1, 0.95);
  EXPECT_DOUBLE_EQ(dp.optimizer.beta2, 0.999);
  EXPECT_DOUBLE_EQ(dp.optimizer.weight_decay, 1e-6);
  EXPECT_DOUBLE_EQ(dp.schedule.peak_lr, 1e-4);
  EXPECT_EQ(dp.schedule.warmup_steps, 500);
  EXPECT_DOUBLE_EQ(dp.clip_grad_norm, 0.0);
  EXPECT_DOUBLE_EQ(dp.ema.power, 0.75);
  EXPECT_EQ(recipe_of("vta.yaml", "paper").n_obs_steps, 2);  // VTA trains as the DP family
}

TEST(TrainRecipe, EveryVariantHasATinyRecipe) {
  for (const char* v : {"vla_pi0.yaml", "vtla_fs.yaml", "vtla_pre.yaml", "vtla_sa.yaml", "vtla_pre_pre.yaml",
                        "vtla_pre_tac.yaml", "omnivtla.yaml", "dp.yaml", "vta.yaml", "vla_pi0_hand.yaml", "omnivtla_hand.yaml"}) {
    const TrainRecipe r = recipe_of(v, "tiny");
    EXPECT_GT(r.steps, 0) << v;
    EXPECT_LE(r.steps, 10000) << v << ": the tiny recipe must fit a session on 2 cores";
    EXPECT_GT(r.schedule.decay_steps, r.schedule.warmup_steps) << v;
  }
}

void expect_error(const std::string& yaml, const std::vector<std::string>& parts) {
  try {
    TrainRecipe::from_config(parse_yaml(yaml, "recipe.yaml"));
    FAIL() << "accepted: " << yaml;
  } catch (const Error& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(TrainRecipe, BadBlocksNameFileAndLine) {
  expect_error("steps: 10\nlearning_rate: 1\n", {"recipe.yaml:2", "learning_rate"});
  expect_error("optimizer: {type: sgd}\n", {"recipe.yaml:1", "sgd", "adamw"});
  expect_error("optimizer: {betas: [0.9]}\n", {"recipe.yaml:1", "betas"});
  expect_error("optimizer: {betas: [0.9, 1.5]}\n", {"recipe.yaml:1", "betas"});
  expect_error("steps: 0\n", {"recipe.yaml:1", "steps"});
  expect_error("schedule:\n  warmup_steps: 100\n  decay_steps: 50\n", {"recipe.yaml:3", "decay_steps", "warmup_steps"});
  expect_error("schedule: {peak_lr: 1.0e-4, final_lr: 1.0e-3}\n", {"recipe.yaml:1", "final_lr"});
  expect_error("augment: {crop_scale: 1.5}\n", {"recipe.yaml:1", "crop_scale"});
  expect_error("validation: {fraction: 0.95}\n", {"recipe.yaml:1", "fraction"});
  expect_error("- 1\n- 2\n", {"recipe.yaml"});
  // Defaults fill what is not given; decay_steps 0 means the run's length.
  const TrainRecipe r = TrainRecipe::from_config(parse_yaml("steps: 400\n", "r.yaml"));
  EXPECT_EQ(r.schedule.decay_steps, 400);
  EXPECT_FALSE(r.ema.enabled);
  EXPECT_EQ(r.checkpoint_every, 500);
}

TEST(LrSchedule, WarmupCosineAsOptax) {
  LrSchedule s;
  s.peak_lr = 2.5e-5;
  s.warmup_steps = 1000;
  s.decay_steps = 30000;
  s.final_lr = 2.5e-6;
  const double init = 2.5e-5 / 1001;
  EXPECT_DOUBLE_EQ(s.at(0), init);  // openpi starts the warmup at peak / (warmup + 1)
  EXPECT_NEAR(s.at(500), init + (2.5e-5 - init) * 0.5, 1e-18);
  EXPECT_DOUBLE_EQ(s.at(1000), 2.5e-5);
  // Half-way through the cosine (step 1000 + 29000 / 2): the mean of peak and final.
  EXPECT_NEAR(s.at(15500), 0.5 * (2.5e-5 + 2.5e-6), 1e-18);
  EXPECT_NEAR(s.at(8250), 2.5e-6 + 2.25e-5 * 0.5 * (1 + std::cos(M_PI * 0.25)), 1e-18);
  EXPECT_DOUBLE_EQ(s.at(30000), 2.5e-6);
  EXPECT_DOUBLE_EQ(s.at(45000), 2.5e-6);
  for (int64_t t = 1000; t < 30000; t += 97) EXPECT_GE(s.at(t), s.at(t + 97)) << t;  // monotone decay
  s.type = "constant";
  EXPECT_DOUBLE_EQ(s.at(0), init);
  EXPECT_DOUBLE_EQ(s.at(20000), 2.5e-5);
  LrSchedule none;  // no warmup
  none.peak_lr = 1e-3;
  none.decay_steps = 10;
  EXPECT_DOUBLE_EQ(none.at(0), 1e-3);
  EXPECT_DOUBLE_EQ(none.at(10), 0.0);
}

}  // namespace
}  // namespace vtla::train
