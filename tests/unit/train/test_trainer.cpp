// The trainer (trainer.hpp) end to end on recorded demonstrations (`vtla datagen demos`, 3
// episodes): 12 steps in one go equal 6 steps, a stop and a resume for 6 more — the same loss
// at every step and bitwise-equal raw and EMA weights at 1 thread; checkpoints are policy
// directories and only the newest K are kept; bad input is refused before the first step with an
// error naming the file, key or shape, leaving an existing run untouched.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "build_registry.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/train/checkpoint.hpp"
#include "vtla/train/metrics_log.hpp"
#include "vtla/train/offline_eval.hpp"
#include "vtla/data/chunk_frames.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/tasks/checkpoint_rollouts.hpp"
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
                   "train.checkpoint.keep=2", "train.validation.every=6", "train.validation.batches=2",
                   // a schedule that does not follow train.steps, so a run can be extended (12 = 6 + 6)
                   "train.schedule.warmup_steps=2", "train.schedule.decay_steps=12"};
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
  // A writer killed between renaming step 12 into place and re-pointing `last` leaves `last` at 9:
  // the newest complete step still wins (resuming from 9 would redo, and lose, step 12).
  const fs::path link = dir_ / "whole/checkpoints/last";
  fs::remove(link);
  fs::create_directory_symlink("9", link);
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

TEST_F(Trainer, EvaluationRollsCheckpointsOutAndLogsTheSuccessRate) {
  TrainOptions o = options("evaluated", 6);
  o.eval_every = 4;  // steps 4 and 6 (the end)
  std::vector<std::pair<std::string, int64_t>> calls;
  o.evaluate = [&](const std::string& checkpoint, int64_t step) {
    calls.emplace_back(checkpoint, step);
    tasks::RolloutSpec spec;
    spec.task = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml";
    spec.episodes = 1;
    spec.max_steps = 12;  // a short episode: the point is that the checkpoint drives the task
    const auto rows = tasks::rollout_checkpoint(checkpoint, spec, test::registry());
    EXPECT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].completion_steps, 12);  // 6 steps of training do not pick anything up
    return step == 4 ? 0.25 : tasks::success_rate(rows);
  };
  ASSERT_EQ(train(o, test::registry()).steps, 6);
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0].second, 4);
  EXPECT_EQ(calls[0].first, (dir_ / "evaluated/checkpoints/4").string());  // written for the evaluation
  EXPECT_EQ(calls[1].second, 6);
  MetricsLog log((dir_ / "evaluated/metrics.csv").string(), 1000);
  int evaluated = 0;
  for (const MetricsRow& r : log.rows()) {
    if (r.step == 4) EXPECT_DOUBLE_EQ(r.eval_success_rate, 0.25);
    else if (r.step == 6) EXPECT_DOUBLE_EQ(r.eval_success_rate, 0.0);
    else EXPECT_LT(r.eval_success_rate, 0);
    evaluated += r.eval_success_rate >= 0;
  }
  EXPECT_EQ(evaluated, 2);
}

TEST_F(Trainer, OfflineEvaluationScoresChunksInTheDemonstrationsFrame) {
  ASSERT_EQ(train(options("offline", 2), test::registry()).steps, 2);
  Policy policy = Policy::load((dir_ / "offline/checkpoints/last").string(), test::registry());
  OfflineEvalOptions eo;
  eo.data = {demos_};
  eo.stride = 7;
  const OfflineEvalResult r = evaluate_offline(policy, eo);
  EpisodeReader reader(demos_);
  int64_t chunks = 0;
  for (const auto& d : reader.demos()) chunks += (reader.length(d) + eo.stride - 1) / eo.stride;
  ASSERT_FALSE(r.objects.empty());
  const OfflineScore& all = r.objects.back();
  EXPECT_EQ(all.object, "all");
  EXPECT_EQ(all.demos, static_cast<int64_t>(reader.demos().size()));
  EXPECT_EQ(all.chunks, chunks);
  int64_t steps = 0;
  double se = 0;
  for (size_t i = 0; i + 1 < r.objects.size(); ++i) steps += r.objects[i].steps, se += r.objects[i].mse * r.objects[i].steps;
  EXPECT_EQ(steps, all.steps);
  EXPECT_NEAR(se / steps, all.mse, 1e-9 * (1 + all.mse));
  EXPECT_GT(all.position_mm, 0);  // 2 steps of training predict nothing exact
  EXPECT_EQ(r.dim_mse.size(), 10u);
  // The demonstrated targets the figure shows are the recorded actions decoded from their own
  // recorded states (independent of the re-basing the scores use).
  ASSERT_FALSE(r.trajectories.empty());
  const OfflineTrajectory& tr = r.trajectories.front();
  const Episode ep = reader.read(tr.demo, false);
  const auto& ee = *policy.composition().end_effector();
  ASSERT_EQ(static_cast<int64_t>(tr.demonstrated.size()), ep.length());
  for (int64_t t = 0; t < ep.length(); ++t) {
    const RobotState rs = robot_state_from_q(ee, ep.robot_q.data.data() + t * ep.robot_q.row_size(), ep.robot_q.row_size());
    Eigen::MatrixXd a(1, ep.actions.row_size());
    for (int64_t j = 0; j < a.cols(); ++j) a(0, j) = ep.actions.data[static_cast<size_t>(t * a.cols() + j)];
    const EffectorCommand c = ee.decode_poses(a, rs).at(0);
    if (!std::isfinite(tr.demonstrated[static_cast<size_t>(t)][0])) continue;  // past the last chunk of a stride
    EXPECT_NEAR(tr.demonstrated[static_cast<size_t>(t)][1], c.tool_pose.translation().y(), 1e-5) << "step " << t;
    EXPECT_NEAR(tr.demonstrated[static_cast<size_t>(t)][3], c.gripper_width, 1e-5) << "step " << t;
  }
  const fs::path png = dir_ / "offline" / "plot.png";
  write_offline_plot(tr, png.string());
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_NE(offline_markdown(r, "t").find("| **all** |"), std::string::npos);
}

// `vtla train` as a child process (fork + exec), its output discarded.
pid_t spawn_train(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null) ::dup2(::fileno(null), 1), ::dup2(::fileno(null), 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

TEST_F(Trainer, KillNineDuringCheckpointWritesKeepsTheNewestCompleteOne) {
  // A checkpoint at every step; each kill lands at a seeded random time inside a checkpoint write:
  // once the run has written its first checkpoint, the test waits a random time, then for a
  // write to start (its temp directory appears), then a random fraction of a write more.
  const fs::path run = dir_ / "killed";
  std::vector<std::string> args = {std::string(VTLA_BINARY_DIR) + "/bin/vtla", "train", kVariant, "--data", demos_, "--out",
                                   run.string(), "--random-init", "--threads", "1", "--seed", "4", "--quiet"};
  const std::vector<std::string> sets = {"train.batch=4", "train.checkpoint.every=1", "train.checkpoint.keep=2",
                                         "train.log_every=1", "train.validation.every=1000000",
                                         "train.schedule.warmup_steps=2", "train.schedule.decay_steps=100000"};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--set", "train.steps=100000"});
  std::mt19937 rng(20);
  std::uniform_int_distribution<int> delay_ms(0, 100), write_us(0, 3000);
  auto writing = [&] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(run / "checkpoints", ec))
      if (e.path().filename().string().rfind(".tmp-", 0) == 0) return true;
    return false;
  };
  // At least 10 kills must land inside a write; on a loaded machine the write window is missed
  // more often, so the test kills again (up to 60 times) until 10 have.
  int64_t newest = 0;
  int in_flight = 0;  // kills that left a half-written checkpoint behind
  int kills = 0;
  for (int kill = 0; kill < 60 && (kill < 20 || in_flight < 10); ++kill, ++kills) {
    std::vector<std::string> a = args;
    if (kill > 0) a.push_back("--resume");
    const pid_t pid = spawn_train(a);
    ASSERT_GT(pid, 0);
    // Wait for this process's first new complete checkpoint (past the previous kill's newest).
    auto newest_step = [&]() -> int64_t {
      const auto l = latest_checkpoint(run.string());
      return l ? std::stoll(fs::path(*l).filename().string()) : 0;
    };
    for (int i = 0; i < 3000 && newest_step() <= newest; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_GT(newest_step(), newest) << "kill " << kill << ": the resumed run never wrote step " << newest + 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    for (int i = 0; i < 200000 && !writing(); ++i) std::this_thread::sleep_for(std::chrono::microseconds(50));
    std::this_thread::sleep_for(std::chrono::microseconds(write_us(rng)));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "kill " << kill << ": the run ended by itself";
    in_flight += writing() ? 1 : 0;
    // The newest complete checkpoint loads, as a policy and as a training state; it never goes back.
    const auto latest = latest_checkpoint(run.string());
    ASSERT_TRUE(latest.has_value()) << "kill " << kill;
    const int64_t step = std::stoll(fs::path(*latest).filename().string());
    EXPECT_GE(step, newest + 1) << "kill " << kill;
    Policy p = Policy::load(*latest, test::registry());
    EXPECT_TRUE(p.norm_stats().has_value());
    newest = step;
  }
  std::cout << in_flight << " of " << kills << " kills landed inside a checkpoint write; the newest checkpoint reached step " << newest << "\n";
  EXPECT_GE(in_flight, 10) << "too few kills landed inside a checkpoint write to test anything";
  // --resume picks the newest complete checkpoint and continues from it (the stale temp
  // directories of the killed writers do not block it, and are removed).
  TrainOptions o = options("killed", newest + 2);
  o.overrides = sets;
  o.overrides.push_back("train.steps=" + std::to_string(newest + 2));
  o.resume = true;
  const TrainResult r = train(o, test::registry());
  EXPECT_EQ(r.first_step, newest);
  EXPECT_EQ(r.steps, newest + 2);
  for (const auto& e : fs::directory_iterator(run / "checkpoints"))
    EXPECT_NE(e.path().filename().string().rfind(".tmp-", 0), 0u) << e.path();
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
  // A decay that follows train.steps cannot be extended: the steps taken would change schedule.
  TrainOptions follow = options("follow", 2);
  follow.overrides.push_back("train.schedule.decay_steps=0");
  ASSERT_EQ(train(follow, test::registry()).steps, 2);
  follow.overrides.push_back("train.steps=4");
  follow.resume = true;
  e = error_of(follow);
  EXPECT_NE(e.find("decay_steps is 0"), std::string::npos) << e;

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
