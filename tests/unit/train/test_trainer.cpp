// The trainer (trainer.hpp) end to end on recorded demonstrations (`vtla datagen demos`, 3
// episodes): 12 steps in one go equal 6 steps, a stop and a resume for 6 more — the same loss
// at every step and bitwise-equal raw and EMA weights at 1 thread; checkpoints are policy
// directories and only the newest K are kept; bad input is refused before the first step with an
// error naming the file, key or shape, leaving an existing run untouched.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "build_registry.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/train/checkpoint.hpp"
#include "vtla/train/metrics_log.hpp"
#include "vtla/train/trainer.hpp"

namespace vtla::train {
namespace {

namespace fs = std::filesystem;

const std::string kVariant = std::string(VTLA_SOURCE_DIR) + "/configs/variants/vla_pi0.yaml";

class Trainer : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("vtla_trainer_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    demos_ = (dir_ / "demos.h5").string();
    const std::string cmd = std::string(VTLA_BINARY_DIR) + "/bin/vtla datagen demos --task " + VTLA_SOURCE_DIR +
                            "/configs/tasks/pick_place_gripper.yaml --n 3 --seed 2 --quiet --out " + demos_;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static TrainOptions options(const std::string& out, int64_t steps) {
    TrainOptions o;
    o.variant = kVariant;
    o.data = {demos_};
    o.out = (dir_ / out).string();
    o.random_init = true;
    o.seed = 4;
    o.threads = 1;
    o.overrides = {"train.steps=" + std::to_string(steps), "train.batch=4", "train.log_every=1", "train.checkpoint.every=3",
                   "train.checkpoint.keep=2", "train.validation.every=6", "train.validation.batches=2"};
    return o;
  }

  static fs::path dir_;
  static std::string demos_;
};
fs::path Trainer::dir_;
std::string Trainer::demos_;

TEST_F(Trainer, ResumeIsExact) {
  const TrainResult whole = train(options("whole", 12), test::registry());
  EXPECT_EQ(whole.steps, 12);
  const TrainResult first = train(options("parts", 6), test::registry());
  EXPECT_EQ(first.steps, 6);
  TrainOptions more = options("parts", 12);
  more.resume = true;
  const TrainResult second = train(more, test::registry());
  EXPECT_EQ(second.first_step, 6);
  EXPECT_EQ(second.steps, 12);

  const MetricsLog a((dir_ / "whole" / "metrics.csv").string(), 1 << 30), b((dir_ / "parts" / "metrics.csv").string(), 1 << 30);
  ASSERT_EQ(a.rows().size(), 12u);
  ASSERT_EQ(b.rows().size(), 12u);
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(a.rows()[i].step, b.rows()[i].step);
    EXPECT_EQ(a.rows()[i].loss, b.rows()[i].loss) << "step " << i + 1;
    EXPECT_EQ(a.rows()[i].lr, b.rows()[i].lr);
  }
  EXPECT_GE(a.rows()[5].val_loss, 0.0);  // validated at step 6
  for (const char* file : {"raw_weights.safetensors", "weights.safetensors"}) {
    const TensorMap x = load_tensors((dir_ / "whole/checkpoints/12" / file).string());
    const TensorMap y = load_tensors((dir_ / "parts/checkpoints/12" / file).string());
    ASSERT_EQ(x.size(), y.size());
    for (const auto& [k, v] : x) EXPECT_TRUE(v.equal(y.at(k))) << file << ": " << k;
  }
  // The EMA policy differs from the raw weights (it averages), and the checkpoint loads as a policy.
  bool differs = false;
  const TensorMap raw = load_tensors((dir_ / "whole/checkpoints/12/raw_weights.safetensors").string());
  for (const auto& [k, v] : load_tensors((dir_ / "whole/checkpoints/12/weights.safetensors").string()))
    differs = differs || !v.equal(raw.at(k));
  EXPECT_TRUE(differs);
  Policy p = Policy::load((dir_ / "whole/checkpoints/last").string(), test::registry());
  EXPECT_TRUE(p.norm_stats().has_value());
  EXPECT_EQ(latest_checkpoint((dir_ / "whole").string()).value(), (dir_ / "whole/checkpoints/12").string());
  // Checkpoints every 3 steps, the newest 2 kept: 9 and 12.
  EXPECT_TRUE(fs::exists(dir_ / "whole/checkpoints/9"));
  EXPECT_FALSE(fs::exists(dir_ / "whole/checkpoints/6"));
  EXPECT_FALSE(fs::exists(dir_ / "whole/checkpoints/3"));
  EXPECT_TRUE(fs::exists(dir_ / "whole/loss.png"));
  // A run that is done has nothing left to do.
  TrainOptions again = options("whole", 12);
  again.resume = true;
  EXPECT_EQ(train(again, test::registry()).first_step, 12);
}

std::string error_of(const TrainOptions& o) {
  try {
    train(o, test::registry());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST_F(Trainer, BadInputIsRefusedBeforeTheFirstStep) {
  // An existing run is neither overwritten nor resumed with another recipe.
  ASSERT_TRUE(train(options("kept", 2), test::registry()).steps == 2);
  const std::string metrics = (dir_ / "kept" / "metrics.csv").string();
  const auto before = fs::last_write_time(metrics);
  std::string e = error_of(options("kept", 2));
  EXPECT_NE(e.find("--resume"), std::string::npos) << e;
  TrainOptions other = options("kept", 4);
  other.resume = true;
  other.overrides.push_back("train.schedule.peak_lr=0.01");
  e = error_of(other);
  EXPECT_NE(e.find("train.schedule.peak_lr"), std::string::npos) << e;
  EXPECT_EQ(fs::last_write_time(metrics), before);

  TrainOptions big = options("big", 2);
  big.overrides.push_back("train.batch=100000");
  e = error_of(big);
  EXPECT_NE(e.find("fewer than one batch"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir_ / "big" / "config.yaml"));  // a refused command leaves no run behind
  big.overrides.push_back("train.batch=4");
  EXPECT_EQ(train(big, test::registry()).steps, 2);      // so the corrected one starts there

  TrainOptions hand = options("hand", 2);  // gripper demonstrations for the hand's variant
  hand.variant = std::string(VTLA_SOURCE_DIR) + "/configs/variants/vla_pi0_hand.yaml";
  e = error_of(hand);
  EXPECT_NE(e.find(demos_), std::string::npos) << e;
  EXPECT_NE(e.find("robot_q"), std::string::npos) << e;

  // A NaN in a demonstration names the file, demo, dataset and step.
  EpisodeReader r(demos_);
  Episode ep = r.read(r.demos()[1]);
  ep.actions.data[5 * 10 + 2] = std::nanf("");
  const std::string nan_file = (dir_ / "nan.h5").string();
  {
    EpisodeWriter w(nan_file);
    w.append(r.read(r.demos()[0]));
    w.append(ep);
    w.finish();
  }
  for (const char* fraction : {"0", "0.5"}) {  // the demo in the training split, or in either
    TrainOptions nan = options(std::string("nan") + fraction, 2);
    nan.data = {nan_file};
    nan.overrides.push_back(std::string("train.validation.fraction=") + fraction);
    nan.overrides.push_back("train.batch=1");
    e = error_of(nan);
    EXPECT_NE(e.find("nan.h5:/data/demo_1/actions"), std::string::npos) << e;
    EXPECT_NE(e.find("step 5"), std::string::npos) << e;
  }

  TrainOptions missing = options("missing", 2);
  missing.data = {(dir_ / "no_such.h5").string()};
  EXPECT_NE(error_of(missing).find("no_such.h5"), std::string::npos);
  TrainOptions nowhere = options("x", 2);
  nowhere.out = "/proc/vtla_no_such_dir/run";
  EXPECT_NE(error_of(nowhere).find("/proc/vtla_no_such_dir/run"), std::string::npos);
  TrainOptions no_data = options("y", 2);
  no_data.data.clear();
  EXPECT_NE(error_of(no_data).find("--data"), std::string::npos);
}

}  // namespace
}  // namespace vtla::train
