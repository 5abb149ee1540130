// `vtla train` as a data-parallel job, end to end on recorded demonstrations (`vtla datagen demos`,
// 3 episodes). A small Diffusion Policy variant with the deterministic regression head (its loss
// draws no noise) and every camera augmentation on: 2 ranks on the same global batch give the
// 1-process losses within 1e-5 at each of 20 steps (and its validation losses and, within 1e-5 of
// the weights, every weight), both through
// `--nproc 2` and through two processes started by hand with torchrun's variables — where rank 1's
// --out is a path nobody can create, so it cannot have written into the run. A 2-rank run resumes
// exactly; a killed rank fails the job within the timeout with a message naming it; bad input is
// refused once, before any step.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "vtla/core/tensor_io.hpp"
#include "vtla/train/launcher.hpp"
#include "vtla/train/metrics_log.hpp"

extern char** environ;

namespace vtla::train {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A child process with extra environment variables and its stderr in a file.
pid_t spawn(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env, const fs::path& err) {
  std::vector<std::string> e;
  for (char** p = environ; *p; ++p) {
    const std::string kv(*p);
    if (!env.count(kv.substr(0, kv.find('=')))) e.push_back(kv);
  }
  for (const auto& [k, v] : env) e.push_back(k + "=" + v);
  std::vector<char*> a, en;
  std::vector<std::string> args = argv;
  for (auto& s : args) a.push_back(s.data());
  a.push_back(nullptr);
  for (auto& s : e) en.push_back(s.data());
  en.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::execve(a[0], a.data(), en.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid` at most `timeout_s`; its wait status, or -1 (then it is killed).
int wait_for(pid_t pid, double timeout_s) {
  const auto t0 = Clock::now();
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return status;
    if (seconds_since(t0) > timeout_s) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

bool exited_ok(int status) { return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0; }

class DistributedTrainer : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("vtla_dist_trainer_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    demos_ = (dir_ / "demos.h5").string();
    const std::string cmd = kVtla + " datagen demos --task " + VTLA_SOURCE_DIR +
                            "/configs/tasks/pick_place_gripper.yaml --n 3 --seed 2 --quiet --out " + demos_;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // `vtla train` on the small regression variant: a constant 1e-4 rate, clipping at 0.05 (active:
  // the gradient norm is above it), crop + rotation + colour jitter, validation at steps 10 and 20.
  static std::vector<std::string> command(const std::string& out, int64_t steps, const std::vector<std::string>& more = {},
                                          int64_t batch = 4) {
    std::vector<std::string> c = {kVtla, "train", std::string(VTLA_SOURCE_DIR) + "/configs/variants/dp.yaml", "--data", demos_,
                                  "--out", out, "--random-init", "--seed", "3", "--threads", "1", "--quiet",
                                  "--steps", std::to_string(steps), "--batch", std::to_string(batch), "--log-every", "1", "--checkpoint-every", "10",
                                  "--set", "policy.action_head={type: action_head.regression, horizon: 16, action_dim: 10, cond_dim: 74, hidden: [64, 64]}",
                                  // One observation step keeps the 2 ranks' arithmetic close to one process's:
                                  // on some CPUs bit for bit, on others (BLAS kernels blocked by the batch's
                                  // rows) within 1e-7 (relative). Adam moves a weight whose gradient is near zero
                                  // by up to the rate per step either way, so such a difference grows with the
                                  // rate: at a constant 1e-3 about 3x per step (2e-3 in the loss at step 20 on
                                  // an AMD EPYC), at 1e-4 not at all (2e-7 at step 20, weights within 6e-6).
                                  "--set", "policy.observation.history=1", "--set", "policy.fusion.history=1",
                                  "--set", "train.n_obs_steps=1",
                                  "--set", "train.schedule={type: constant, peak_lr: 1.0e-4, warmup_steps: 0}",
                                  "--set", "train.clip_grad_norm=0.05",
                                  "--set", "train.augment={crop_scale: 0.9, rotate_deg: 5, brightness: 0.3, contrast: 0.4, saturation: 0.5, wrist_cameras: [images/wrist]}",
                                  "--set", "train.validation.every=10", "--set", "train.validation.batches=1"};
    c.insert(c.end(), more.begin(), more.end());
    return c;
  }

  // Runs a command to its end; its stderr. Fails the test on a non-zero exit.
  static std::string run(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env = {},
                         bool expect_ok = true) {
    const fs::path err = dir_ / ("stderr_" + std::to_string(counter_++));
    const int status = wait_for(spawn(argv, env, err), 120);
    const std::string text = read_text(err);
    if (expect_ok) EXPECT_TRUE(exited_ok(status)) << "status " << status << ": " << text;
    else EXPECT_FALSE(exited_ok(status)) << text;
    return text;
  }

  // The 20-step `--nproc 2` run, made once for the tests that compare with it.
  static std::string two_ranks() {
    if (!fs::exists(dir_ / "nproc" / "checkpoints" / "20")) {
      const auto t0 = Clock::now();
      run(command((dir_ / "nproc").string(), 20, {"--nproc", "2"}));
      std::cout << "--nproc 2, 20 steps: " << seconds_since(t0) << " s\n";
    }
    return "nproc";
  }

  static std::vector<MetricsRow> rows(const std::string& run) {
    return MetricsLog((dir_ / run / "metrics.csv").string(), 1 << 30).rows();
  }

  // Same run, another summation order: losses within 1e-5 at every step, validation losses within
  // 1e-5 (relative). A wrong gradient average (a rank's own gradient, a sum, a bucket left out)
  // changes the global gradient norm at step 1 by far more than 1e-5; later gradient norms get 1e-3
  // (a norm sums squares of near-zero gradients too: 3e-4 seen at step 20).
  static void expect_same_losses(const std::string& a, const std::string& b) {
    const auto x = rows(a), y = rows(b);
    ASSERT_EQ(x.size(), 20u) << a;
    ASSERT_EQ(y.size(), 20u) << b;
    double worst = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      EXPECT_EQ(x[i].step, y[i].step);
      EXPECT_NEAR(x[i].loss, y[i].loss, 1e-5) << a << " vs " << b << " at step " << x[i].step;
      EXPECT_NEAR(x[i].grad_norm, y[i].grad_norm, (x[i].step <= 3 ? 1e-5 : 1e-3) * x[i].grad_norm)
          << a << " vs " << b << " at step " << x[i].step;
      EXPECT_EQ(x[i].val_loss >= 0, y[i].val_loss >= 0);
      if (x[i].val_loss >= 0) EXPECT_NEAR(x[i].val_loss, y[i].val_loss, 1e-5 * std::max(1.0, x[i].val_loss));
      worst = std::max(worst, std::abs(x[i].loss - y[i].loss));
    }
    std::cout << a << " vs " << b << ": largest loss difference over 20 steps " << worst << "\n";
  }

  static fs::path dir_;
  static std::string demos_;
  static int counter_;
};
fs::path DistributedTrainer::dir_;
std::string DistributedTrainer::demos_;
int DistributedTrainer::counter_ = 0;

TEST_F(DistributedTrainer, TwoRanksGiveTheLossesOfOneProcess) {
  run(command((dir_ / "one").string(), 20));
  expect_same_losses("one", two_ranks());
  // Clipping is active (so it must see the global gradient, not a rank's).
  const auto one = rows("one");
  EXPECT_GE(std::count_if(one.begin(), one.end(), [](const MetricsRow& r) { return r.grad_norm > 0.05; }), 15);

  // By hand, as torchrun starts them. Rank 1's --out cannot be created: it must not touch it.
  const std::map<std::string, std::string> env = {{"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", std::to_string(free_local_port())},
                                                  {"WORLD_SIZE", "2"}};
  auto r0 = env, r1 = env;
  r0["RANK"] = "0", r1["RANK"] = "1";
  const fs::path e0 = dir_ / "rank0.err", e1 = dir_ / "rank1.err";
  const pid_t p1 = spawn(command("/proc/vtla_nowhere/run", 20), r1, e1);  // the second starts first: it waits
  const pid_t p0 = spawn(command((dir_ / "hand").string(), 20), r0, e0);
  const int s0 = wait_for(p0, 120), s1 = wait_for(p1, 120);
  EXPECT_TRUE(exited_ok(s0)) << read_text(e0);
  EXPECT_TRUE(exited_ok(s1)) << read_text(e1);
  EXPECT_FALSE(fs::exists("/proc/vtla_nowhere"));
  expect_same_losses("one", "hand");

  // The two 2-rank runs are the same computation: bitwise-equal weights. One process sums the
  // gradient in another order: every weight within 1e-4 of its run (6e-6 seen; a wrong gradient
  // average moves most of them by more than 1e-3).
  for (const char* file : {"raw_weights.safetensors", "weights.safetensors"}) {
    const TensorMap a = load_tensors((dir_ / "nproc/checkpoints/20" / file).string());
    const TensorMap b = load_tensors((dir_ / "hand/checkpoints/20" / file).string());
    const TensorMap c = load_tensors((dir_ / "one/checkpoints/20" / file).string());
    ASSERT_EQ(a.size(), b.size());
    double largest = 0;
    for (const auto& [k, v] : a) {
      EXPECT_TRUE(v.equal(b.at(k))) << file << ": " << k;
      if (!v.is_floating_point() || v.numel() == 0) continue;
      const double d = (v - c.at(k)).abs().max().item<double>();
      EXPECT_LT(d, 1e-4) << file << ": " << k;
      largest = std::max(largest, d);
    }
    std::cout << file << ": largest difference from the 1-process run " << largest << "\n";
  }
  // Only rank 0 wrote: the run directory holds one run's files.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_ / two_ranks())) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"checkpoints", "config.yaml", "loss.png", "metrics.csv", "run.yaml"}));
}

TEST_F(DistributedTrainer, TwoRanksResumeExactly) {
  const std::string whole = two_ranks();
  run(command((dir_ / "parts2").string(), 10, {"--nproc", "2"}));
  run(command((dir_ / "parts2").string(), 20, {"--nproc", "2", "--resume"}));
  const auto a = rows(whole), b = rows("parts2");
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(a[i].loss, b[i].loss) << "step " << i + 1;
  const TensorMap x = load_tensors((dir_ / whole / "checkpoints/20/raw_weights.safetensors").string());
  const TensorMap y = load_tensors((dir_ / "parts2/checkpoints/20/raw_weights.safetensors").string());
  for (const auto& [k, v] : x) EXPECT_TRUE(v.equal(y.at(k))) << k;
}

TEST_F(DistributedTrainer, AKilledRankFailsTheJobWithinTheTimeout) {
  const fs::path err = dir_ / "killed.err", out = dir_ / "killed";
  const pid_t launcher = spawn(command(out.string(), 100000, {"--nproc", "2", "--dist-timeout", "5"}), {}, err);
  // Once training runs (rank 0 logs its first rows), SIGKILL rank 1: the child whose RANK is 1.
  const auto t_wait = Clock::now();
  while (!(fs::exists(out / "metrics.csv") && rows("killed").size() >= 2) && seconds_since(t_wait) < 60)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_GE(rows("killed").size(), 2u) << read_text(err);
  pid_t rank1 = -1;
  std::istringstream children(read_text("/proc/" + std::to_string(launcher) + "/task/" + std::to_string(launcher) + "/children"));
  for (pid_t c; children >> c;) {
    const std::string env = read_text("/proc/" + std::to_string(c) + "/environ");
    if (env.find(std::string("\0RANK=1\0", 8)) != std::string::npos) rank1 = c;
  }
  ASSERT_GT(rank1, 0);
  const auto t0 = Clock::now();
  ::kill(rank1, SIGKILL);
  const int status = wait_for(launcher, 60);
  const double took = seconds_since(t0);
  const std::string text = read_text(err);
  std::cout << "the job ended " << took << " s after rank 1 was killed:\n" << text;
  EXPECT_LT(took, 5.0 + 5.0 + 3.0);  // the timeout, the launcher's grace, slack
  ASSERT_GE(status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0);
  EXPECT_NE(text.find("vtla train --nproc 2: rank 1 (pid " + std::to_string(rank1) + ") was killed by signal 9 (SIGKILL)"),
            std::string::npos) << text;
}

TEST_F(DistributedTrainer, BadInputIsOneErrorBeforeAnyStep) {
  auto once = [](const std::string& text, const std::string& what) {
    const size_t at = text.find(what);
    EXPECT_NE(at, std::string::npos) << text;
    if (at != std::string::npos) EXPECT_EQ(text.find(what, at + 1), std::string::npos) << text;
  };
  std::string e = run(command((dir_ / "b1").string(), 2, {"--nproc", "3"}), {}, false);
  once(e, "vtla: error: train.batch: the global batch 4 does not divide over 3 ranks");
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;  // refused before any rank started
  e = run(command((dir_ / "b2").string(), 2, {"--nproc", "8"}), {}, false);
  once(e, "smaller than the 8 ranks");
  // By hand: the same check, and torchrun variables that do not fit together.
  e = run(command((dir_ / "b3").string(), 2, {}, 6),
          {{"WORLD_SIZE", "4"}, {"RANK", "0"}, {"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "1"}}, false);
  once(e, "the global batch 6 does not divide over 4 ranks");
  e = run(command((dir_ / "b4").string(), 2), {{"WORLD_SIZE", "2"}, {"RANK", "2"}, {"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "1"}},
          false);
  once(e, "RANK=2: must be in [0, 2)");
  e = run(command((dir_ / "b5").string(), 2, {"--nproc", "2"}),
          {{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_ADDR", "127.0.0.1"}, {"MASTER_PORT", "1"}}, false);
  once(e, "start ranks either with --nproc or with torchrun's variables");
  // Fewer samples than one global batch: both ranks find it, the launcher prints it once.
  e = run(command((dir_ / "b6").string(), 2, {"--nproc", "2"}, 100000), {}, false);
  once(e, "fewer than one batch of 100000");
  EXPECT_NE(e.find("vtla train --nproc 2: rank "), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir_ / "b6" / "config.yaml"));
}

}  // namespace
}  // namespace vtla::train
