// The representation-learning stages end to end on tiny generated data: a rendered
// vision-language corpus and a two-sensor synthetic ObjTac. SigLIP and CLIP towers that the
// variants' init sources load (through the PI-resize at the tactile blocks' patch size), exact
// resume, the tactile MAE (from the CLIP tower), alignment, every variant composing from the
// produced weights, the bad inputs the stages name, and `--nproc 2` runs of every stage that give
// the 1-process losses.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>

#include <torch/torch.h>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/pretrain/alignment.hpp"
#include "vtla/pretrain/tactile_mae.hpp"
#include "vtla/pretrain/vision_language.hpp"
#include "vtla/train/metrics_log.hpp"

namespace vtla::pretrain {
namespace {

namespace fs = std::filesystem;
using vtla::test::error_of;
using vtla::test::registry;

std::string config(const std::string& name) { return std::string(VTLA_SOURCE_DIR) + "/configs/pretrain/" + name; }

class Stages : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("vtla_stages_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const std::string vtla = VTLA_CLI;
    run(vtla + " datagen vl-corpus --n 40 --seed 1 --quiet --out " + (dir_ / "corpus").string());
    run(vtla + " datagen objtac --scale 0.02 --limit 3 --seed 2 --quiet --sensors paxini_gripper,paxini_hand --out " +
        (dir_ / "objtac2").string());
    run(vtla + " datagen objtac --scale 0.02 --limit 2 --seed 2 --quiet --sensors paxini_gripper --out " +
        (dir_ / "objtac1").string());
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static void run(const std::string& cmd) { ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd; }

  static StageOptions options(const std::string& cfg, const std::string& data, const std::string& out, int64_t steps) {
    StageOptions o;
    o.config = config(cfg);
    o.data = {(dir_ / data).string()};
    o.out = (dir_ / out).string();
    o.steps = steps;
    o.batch = 6;
    o.seed = 3;
    o.threads = 1;
    o.overrides = {"train.log_every=1", "train.checkpoint.every=2", "train.validation.every=2",
                   "train.schedule.warmup_steps=1", "train.schedule.decay_steps=8", "train.validation.batches=1"};
    return o;
  }
  static fs::path dir_;
};
fs::path Stages::dir_;

TEST_F(Stages, VisionTowersTrainResumeExactlyAndLoadIntoTheVariants) {
  const VisionLanguageResult s = pretrain_vision(options("vision_siglip.yaml", "corpus", "w", 4), "siglip", registry());
  EXPECT_TRUE(fs::exists(s.vision_file));
  EXPECT_GT(s.retrieval.pairs, 0);
  EXPECT_GT(s.retrieval.chance, 0);
  EXPECT_TRUE(fs::exists(fs::path(s.run_dir) / "metrics.csv"));
  EXPECT_TRUE(fs::exists(fs::path(s.run_dir) / "loss.png"));
  const VisionLanguageResult c = pretrain_vision(options("vision_clip.yaml", "corpus", "w", 4), "clip", registry());
  EXPECT_TRUE(fs::exists(c.text_file));
  EXPECT_EQ(load_tensors(c.text_file).count("logit_scale"), 1u);

  // 2 steps, then --resume to 4: the same tower as 4 uninterrupted steps (one thread).
  StageOptions half = options("vision_clip.yaml", "corpus", "resumed", 2);
  pretrain_vision(half, "clip", registry());
  half.steps = 4;
  half.resume = true;
  const VisionLanguageResult r = pretrain_vision(half, "clip", registry());
  EXPECT_EQ(r.first_step, 2);
  const TensorMap a = load_tensors(c.vision_file), b = load_tensors(r.vision_file);
  for (const auto& [k, v] : a) EXPECT_TRUE(torch::equal(v, b.at(k))) << k;

  // A different config on --resume is refused, naming the key.
  half.overrides.push_back("train.schedule.peak_lr=0.5");
  const std::string e = error_of([&] { pretrain_vision(half, "clip", registry()); });
  EXPECT_NE(e.find("train.schedule.peak_lr"), std::string::npos) << e;

  // pretrained-siglip (cameras 64/16 and tactile 32/8) and pretrained-clip (tactile 32/8) load.
  PolicyOptions po;
  po.weights_dir = (dir_ / "w").string();
  EXPECT_NO_THROW(Policy::from_config(std::string(VTLA_SOURCE_DIR) + "/configs/variants/vtla_pre_pre.yaml", registry(), po));
}

TEST_F(Stages, TactileMaeThenAlignmentProduceTheTactileTowers) {
  StageOptions v = options("vision_clip.yaml", "corpus", "t", 2);
  pretrain_vision(v, "clip", registry());
  StageOptions m = options("tactile_mae.yaml", "objtac2", "t", 4);
  m.overrides.push_back("train.validation.fraction=0.34");  // 1 of the 3 objects held out
  m.init = (dir_ / "t" / "clip_vision.safetensors").string();  // AnyTouch starts from CLIP
  const TactileMaeResult mae = pretrain_tactile_mae(m, registry());
  EXPECT_TRUE(fs::exists(mae.tower_file));
  EXPECT_TRUE(fs::exists(fs::path(mae.run_dir) / "reconstructions.png"));
  EXPECT_GT(mae.train_frames, 0);
  EXPECT_GT(mae.mean_patch_loss, 0);
  EXPECT_TRUE(std::isfinite(mae.val_loss));

  StageOptions al = options("align.yaml", "objtac2", "t", 4);
  al.overrides.push_back("train.validation.fraction=0.34");  // 1 of the 3 objects held out
  const AlignmentResult sa = align_tactile(al, registry());
  EXPECT_TRUE(fs::exists(sa.tower_file));
  EXPECT_EQ(sa.val_objects, 1);
  EXPECT_DOUBLE_EQ(sa.touch_to_text_chance, 1.0);
  EXPECT_EQ(load_tensors(sa.tower_file).count("proj.weight"), 1u);

  // Every tactile init source now exists in this weights directory (the siglip file too).
  pretrain_vision(options("vision_siglip.yaml", "corpus", "t", 2), "siglip", registry());
  PolicyOptions po;
  po.weights_dir = (dir_ / "t").string();
  ::setenv("VTLA_WEIGHTS_FALLBACK", "0", 1);
  for (const char* v : {"omnivtla", "vtla_sa", "vtla_pre_tac", "vtla_pre"})
    EXPECT_NO_THROW(Policy::from_config(std::string(VTLA_SOURCE_DIR) + "/configs/variants/" + v + ".yaml", registry(), po)) << v;
  ::unsetenv("VTLA_WEIGHTS_FALLBACK");

  // Cross-sensor matching needs the second sensor: a one-sensor ObjTac is refused, naming it.
  StageOptions one = options("align.yaml", "objtac1", "t1", 2);
  one.init = mae.tower_file;
  const std::string e = error_of([&] { align_tactile(one, registry()); });
  EXPECT_NE(e.find("paxini_hand"), std::string::npos) << e;
  // A tower of another architecture is refused, naming the file and a tensor (here a text tower:
  // a shape error on the first mismatched tensor, before the missing/unexpected list).
  StageOptions wrong = options("align.yaml", "objtac2", "t", 2);
  wrong.run_dir = (dir_ / "t2run").string();
  wrong.init = (dir_ / "t" / "clip_text.safetensors").string();
  const std::string w = error_of([&] { align_tactile(wrong, registry()); });
  EXPECT_NE(w.find("the model expects"), std::string::npos) << w;
  EXPECT_NE(w.find("clip_text.safetensors"), std::string::npos) << w;
}

// A demonstration file of `T` steps with one tactile group of `taxels` taxels; `press(t, taxel)` is
// the normal force.
void write_demos(const std::string& path, int64_t T, int64_t taxels, const std::function<float(int64_t, int64_t)>& press) {
  Episode ep;
  ep.state = FloatArray({T, 2}, std::vector<float>(static_cast<size_t>(T * 2), 0.f));
  ep.actions = FloatArray({T, 2}, std::vector<float>(static_cast<size_t>(T * 2), 0.f));
  std::vector<float> f(static_cast<size_t>(T * taxels * 3), 0.f);
  for (int64_t t = 0; t < T; ++t)
    for (int64_t k = 0; k < taxels; ++k) f[static_cast<size_t>((t * taxels + k) * 3 + 2)] = press(t, k);
  ep.tactile["gripper"] = FloatArray({T, taxels, 3}, std::move(f));
  ep.attrs.task = "pick_place_gripper";
  EpisodeWriter w(path);
  w.append(ep);
  w.finish();
}

// --demos: the gripper's two 9 x 6 pads become paxini_gripper frames, every 2nd step (the stride),
// in contact only; a group no ObjTac sensor's layout fits is refused, naming it.
TEST_F(Stages, TactileMaeTakesTheTactileFramesOfDemonstrations) {
  const std::string demos = (dir_ / "demos.h5").string();
  // Steps 0..5; the left pad (taxels 0..53) presses from step 2, the right pad (54..107) at step 4.
  write_demos(demos, 6, 108, [](int64_t t, int64_t k) { return (k < 54 ? t >= 2 : t == 4) ? 0.5f : 0.f; });
  StageOptions m = options("tactile_mae.yaml", "objtac2", "demo_mae", 2);
  m.overrides.push_back("train.validation.fraction=0.34");
  const TactileMaeResult plain = pretrain_tactile_mae(m, registry());
  m.out = (dir_ / "demo_mae2").string();
  m.demos = {demos};
  const TactileMaeResult with = pretrain_tactile_mae(m, registry());
  EXPECT_EQ(with.demo_frames, 3);  // step 2: the left pad; step 4: both (steps 1, 3, 5 skipped)
  EXPECT_EQ(with.train_frames, plain.train_frames + 3);
  EXPECT_EQ(with.val_frames, plain.val_frames);

  const std::string odd = (dir_ / "odd_demos.h5").string();
  write_demos(odd, 3, 7, [](int64_t, int64_t) { return 1.f; });
  m.out = (dir_ / "demo_mae3").string();
  m.demos = {odd};
  const std::string e = error_of([&] { pretrain_tactile_mae(m, registry()); });
  EXPECT_NE(e.find("odd_demos.h5"), std::string::npos) << e;
  EXPECT_NE(e.find("obs/tactile/gripper"), std::string::npos) << e;
  EXPECT_NE(e.find("7 taxels"), std::string::npos) << e;
}

// The CLI's stage on 1 process and on 2 ranks (--nproc 2), 3 steps of a global batch of 6 (align:
// 2 training objects, then 6 cross-sensor pairs, then 2 objects): the same losses and gradient norms at every step (within 1e-5 relative: only the summation order of the
// gathered features and averaged gradients differs), the same tower, and one run's files.
TEST_F(Stages, TwoRanksGiveTheOneProcessLossesForEveryStage) {
  struct Case {
    std::string stage, data, run;
    std::vector<std::string> columns;  // the stage's own metrics.csv columns
  };
  for (const Case& c : {Case{"vision --arch clip", "corpus", "vision_clip", {"retrieval_image_to_text", "retrieval_text_to_image", "logit_scale"}},
                        Case{"tactile-mae", "objtac2", "tactile_mae", {"universal_prob", "mean_patch_loss"}},
                        Case{"align", "objtac2", "align", {"trimodal_loss", "mae_loss", "cross_sensor_loss", "touch_to_text_top1", "logit_scale"}}}) {
    std::vector<train::MetricsRow> rows[2];
    TensorMap towers[2];
    std::vector<std::string> files[2];
    for (int nproc : {1, 2}) {
      const fs::path out = dir_ / ("dp" + std::to_string(nproc) + "_" + c.run);
      run(std::string(VTLA_CLI) + (c.stage == "align" ? " " : " pretrain ") + c.stage + " --data " + (dir_ / c.data).string() + " --out " + out.string() +
          " --steps 3 --batch 6 --seed 5 --threads 1 --quiet --nproc " + std::to_string(nproc) +
          " --set train.log_every=1 --set train.validation.batches=1 --set train.validation.fraction=0.34 > /dev/null");
      rows[nproc - 1] = train::MetricsLog((out / "runs" / c.run / "metrics.csv").string(), 1 << 30, c.columns).rows();
      const std::string file = c.run == "tactile_mae" ? "tac_vit_mae.safetensors" : c.run == "align" ? "sa_vit.safetensors" : "clip_vision.safetensors";
      towers[nproc - 1] = load_tensors((out / file).string());
      for (const auto& e : fs::recursive_directory_iterator(out))
        files[nproc - 1].push_back(fs::relative(e.path(), out).string());
      std::sort(files[nproc - 1].begin(), files[nproc - 1].end());
    }
    EXPECT_EQ(files[0], files[1]) << c.stage << ": rank 0 alone writes, the files of one run";
    ASSERT_EQ(rows[0].size(), 3u) << c.stage;
    ASSERT_EQ(rows[1].size(), 3u) << c.stage;
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(rows[0][i].loss, rows[1][i].loss, 1e-5 * std::abs(rows[0][i].loss)) << c.stage << " step " << i + 1;
      EXPECT_NEAR(rows[0][i].grad_norm, rows[1][i].grad_norm, 1e-5 * rows[0][i].grad_norm) << c.stage << " step " << i + 1;
    }
    EXPECT_NEAR(rows[0][2].val_loss, rows[1][2].val_loss, 1e-5 * std::abs(rows[0][2].val_loss)) << c.stage;
    ASSERT_EQ(towers[0].size(), towers[1].size());
    for (const auto& [k, v] : towers[0]) EXPECT_TRUE(torch::allclose(v, towers[1].at(k), 1e-4, 1e-5)) << c.stage << ": " << k;
  }
}

}  // namespace
}  // namespace vtla::pretrain
