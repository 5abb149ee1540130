// Data-parallel pieces without a policy: torchrun's environment and its errors, the global batch
// over the ranks, the local launcher (torchrun variables, a failing or killed rank stops the
// others and is named, an error line printed once), and the process group between real ranks:
// this test binary re-launched as 2 ranks (the `Rank.*` cases, skipped outside a job) checks the
// bucketed gradient average, the broadcast, rank 0's I/O wait, and that a rank that dies or
// stalls makes the other's collective fail within the timeout instead of hanging.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <thread>

#include "vtla/core/error.hpp"
#include "vtla/train/batch_sampler.hpp"
#include "vtla/train/contrastive.hpp"
#include "vtla/train/dist_env.hpp"
#include "vtla/train/grad_buckets.hpp"
#include "vtla/train/launcher.hpp"
#include "vtla/train/process_group.hpp"

namespace vtla::train {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

DistributedOptions from(const std::map<std::string, std::string>& env) {
  return distributed_from_environment([&](const std::string& n) -> std::optional<std::string> {
    const auto it = env.find(n);
    return it == env.end() ? std::nullopt : std::optional<std::string>(it->second);
  });
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DistEnv, TorchrunVariablesAndTheirErrors) {
  EXPECT_FALSE(from({}).enabled());
  EXPECT_FALSE(from({{"WORLD_SIZE", "1"}, {"RANK", "0"}}).enabled());
  const DistributedOptions d =
      from({{"WORLD_SIZE", "4"}, {"RANK", "3"}, {"LOCAL_RANK", "1"}, {"MASTER_ADDR", "10.0.0.1"}, {"MASTER_PORT", "29500"}});
  EXPECT_TRUE(d.enabled());
  EXPECT_EQ(d.world, 4);
  EXPECT_EQ(d.rank, 3);
  EXPECT_EQ(d.local_rank, 1);
  EXPECT_EQ(d.master_addr, "10.0.0.1");
  EXPECT_EQ(d.master_port, 29500);
  EXPECT_FALSE(d.agent_store);
  // torchrun's static rendezvous: its agent serves the store, every rank joins it as a client.
  const DistributedOptions a = from({{"WORLD_SIZE", "2"}, {"RANK", "0"}, {"MASTER_ADDR", "h"}, {"MASTER_PORT", "1"},
                                     {"TORCHELASTIC_USE_AGENT_STORE", "True"}, {"TORCHELASTIC_RESTART_COUNT", "2"}});
  EXPECT_TRUE(a.agent_store);
  EXPECT_EQ(a.restart_count, 2);
  const std::map<std::string, std::string> ok = {{"WORLD_SIZE", "2"}, {"RANK", "1"}, {"MASTER_ADDR", "h"}, {"MASTER_PORT", "1234"}};
  auto with = [&](const std::string& k, const std::string& v) {
    auto e = ok;
    if (v.empty()) e.erase(k);
    else e[k] = v;
    return error_of([&] { from(e); });
  };
  EXPECT_NE(with("RANK", "2").find("RANK=2"), std::string::npos);
  EXPECT_NE(with("RANK", "2").find("WORLD_SIZE=2"), std::string::npos);
  EXPECT_NE(with("RANK", "").find("RANK"), std::string::npos);
  EXPECT_NE(with("WORLD_SIZE", "two").find("WORLD_SIZE=two"), std::string::npos);
  EXPECT_NE(with("MASTER_ADDR", "").find("MASTER_ADDR"), std::string::npos);
  EXPECT_NE(with("MASTER_PORT", "70000").find("MASTER_PORT=70000"), std::string::npos);
  EXPECT_NE(with("LOCAL_RANK", "-1").find("LOCAL_RANK=-1"), std::string::npos);
  auto local = ok;
  local["LOCAL_RANK"] = "1", local["LOCAL_WORLD_SIZE"] = "1";
  EXPECT_NE(error_of([&] { from(local); }).find("LOCAL_WORLD_SIZE=1"), std::string::npos);
  // A rank without a world is a launch mistake, not a single process.
  EXPECT_NE(error_of([&] { from({{"RANK", "1"}}); }).find("RANK=1"), std::string::npos);
  EXPECT_NE(error_of([&] { from({{"RANK", "1"}, {"WORLD_SIZE", "1"}}); }).find("WORLD_SIZE is 1"), std::string::npos);
}

TEST(DistEnv, TheGlobalBatchSplitsEvenlyOverTheRanks) {
  EXPECT_NO_THROW(BatchSampler::check_world(5, 1));
  EXPECT_NO_THROW(BatchSampler::check_world(32, 4));
  std::string e = error_of([] { BatchSampler::check_world(6, 4); });
  EXPECT_NE(e.find("6 does not divide over 4 ranks"), std::string::npos) << e;
  EXPECT_NE(e.find("--batch 8"), std::string::npos) << e;
  e = error_of([] { BatchSampler::check_world(2, 4); });
  EXPECT_NE(e.find("smaller than the 4 ranks"), std::string::npos) << e;
}

// --- the launcher, on shell commands ------------------------------------------------------------

std::vector<std::string> sh(const std::string& script) { return {"/bin/sh", "-c", script}; }

TEST(Launcher, RanksGetTorchrunVariables) {
  LaunchOptions o;
  o.nproc = 3;
  int started = 0;
  o.on_start = [&](int, pid_t) { ++started; };
  EXPECT_NO_THROW(launch_local(sh("test \"$WORLD_SIZE\" = 3 && test \"$LOCAL_RANK\" = \"$RANK\" && test \"$LOCAL_WORLD_SIZE\" = 3 && "
                                  "test \"$MASTER_ADDR\" = 127.0.0.1 && test \"$MASTER_PORT\" -gt 0 && test \"$RANK\" -lt 3"),
                               o));
  EXPECT_EQ(started, 3);
}

TEST(Launcher, AFailingRankStopsTheOthersAndIsNamed) {
  LaunchOptions o;
  o.nproc = 3;
  o.grace_s = 0.5;
  o.where = "test launch";
  auto t0 = Clock::now();
  std::string e = error_of([&] { launch_local(sh("if [ \"$RANK\" = 1 ]; then sleep 0.2; exit 3; fi; exec sleep 60"), o); });
  EXPECT_LT(seconds_since(t0), 10.0);
  EXPECT_NE(e.find("test launch: rank 1 (pid"), std::string::npos) << e;
  EXPECT_NE(e.find("exited with status 3"), std::string::npos) << e;
  EXPECT_NE(e.find("stopped ranks 0, 2"), std::string::npos) << e;

  t0 = Clock::now();
  e = error_of([&] { launch_local(sh("if [ \"$RANK\" = 2 ]; then sleep 0.2; kill -9 $$; fi; exec sleep 60"), o); });
  EXPECT_LT(seconds_since(t0), 10.0);
  EXPECT_NE(e.find("rank 2 (pid"), std::string::npos) << e;
  EXPECT_NE(e.find("was killed by signal 9 (SIGKILL)"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { launch_local({"/no/such/program"}, o); }).find("exited with status 127"), std::string::npos);
}

TEST(Launcher, AnErrorLinePrintedByEveryRankShowsOnce) {
  LaunchOptions o;
  o.nproc = 3;
  o.grace_s = 2;
  testing::internal::CaptureStderr();
  const std::string e = error_of([&] {
    launch_local(sh("echo \"note from $RANK\" >&2; echo 'vtla: error: data.h5: the same mistake' >&2; "
                    "if [ \"$RANK\" = 2 ]; then echo 'vtla: error: only rank 2 sees this' >&2; fi; exit 1"),
                 o);
  });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(e.find("exited with status 1"), std::string::npos) << e;
  // Once, tagged with the rank whose copy arrived first (the ranks race).
  const std::string line = "data.h5: the same mistake\n";
  const size_t first = err.find(line);
  ASSERT_NE(first, std::string::npos) << err;
  EXPECT_EQ(err.find("the same mistake", first + line.size()), std::string::npos) << err;
  EXPECT_NE(err.find("vtla: error: rank 2: only rank 2 sees this"), std::string::npos) << err;
  EXPECT_NE(err.find("note from 0"), std::string::npos) << err;
  EXPECT_NE(err.find("[rank 1] note from 1"), std::string::npos) << err;
}

// --- real ranks: this binary, re-launched -------------------------------------------------------

std::string self() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  return std::string(buf, static_cast<size_t>(std::max<ssize_t>(n, 0)));
}

// Runs the `Rank.<name>` case as 2 ranks; the error of launch_local ("" when both passed).
std::string run_as_ranks(const std::string& name, double grace_s = 5) {
  LaunchOptions o;
  o.nproc = 2;
  o.grace_s = grace_s;
  return error_of([&] { launch_local({self(), "--gtest_filter=Rank." + name, "--gtest_color=no"}, o); });
}

bool in_a_job() { return distributed_from_environment().enabled(); }

DistributedOptions job(double timeout_s) {
  DistributedOptions d = distributed_from_environment();
  d.timeout_s = timeout_s;
  return d;
}

TEST(Rank, Collectives) {
  if (!in_a_job()) GTEST_SKIP() << "runs as a rank of ProcessGroup.Collectives";
  ProcessGroup g(job(20));
  const int r = g.rank();
  ASSERT_EQ(g.world(), 2);
  EXPECT_EQ(g.allreduce_sum(r + 1.0, "the sum"), 3.0);

  // Gradients: a cap of 64 bytes packs the two 4-element tensors together; the 40-element one
  // gets a bucket of its own. Parameter 3 has a gradient on rank 0 only, parameter 4 on none.
  std::vector<torch::Tensor> params = {torch::zeros({2, 2}), torch::zeros({4}), torch::zeros({40}), torch::zeros({3}),
                                       torch::zeros({2})};
  for (auto& p : params) p.set_requires_grad(true);
  for (size_t i = 0; i < 3; ++i) params[i].mutable_grad() = torch::full(params[i].sizes(), (r + 1.0) * (i + 1));
  params[2].mutable_grad()[7] = r == 0 ? 100.0 : -50.0;
  if (r == 0) params[3].mutable_grad() = torch::full({3}, 8.0);
  GradientBuckets buckets(params, 64.0 / (1024 * 1024));
  EXPECT_EQ(buckets.buckets(), 3u);  // [0, 1], [2], [3, 4]
  buckets.average(g, "the gradient average");
  for (size_t i = 0; i < 2; ++i) EXPECT_TRUE(params[i].grad().allclose(torch::full(params[i].sizes(), 1.5 * (i + 1)))) << i;
  EXPECT_EQ(params[2].grad()[0].item<float>(), 4.5f);
  EXPECT_EQ(params[2].grad()[7].item<float>(), 25.0f);
  EXPECT_TRUE(params[3].grad().defined());
  EXPECT_TRUE(params[3].grad().equal(torch::full({3}, 4.0)));
  EXPECT_FALSE(params[4].grad().defined());

  // Rank 0's tensors of any dtype reach every rank.
  std::vector<torch::Tensor> state = {torch::full({3}, r == 0 ? 1.5 : 9.0), torch::full({2, 2}, r == 0 ? 7 : 0, torch::kInt64),
                                      torch::full({5}, r == 0, torch::kBool), torch::full({}, r == 0 ? 2.0 : 0.0),
                                      torch::arange(6, torch::kFloat32).view({2, 3}).t() * (r == 0 ? 1 : -1)};  // not contiguous
  ASSERT_FALSE(state[4].is_contiguous());
  g.broadcast_from_rank0(state, "the broadcast");
  EXPECT_TRUE(state[4].equal(torch::arange(6, torch::kFloat32).view({2, 3}).t()));
  EXPECT_TRUE(state[0].equal(torch::full({3}, 1.5)));
  EXPECT_TRUE(state[1].equal(torch::full({2, 2}, 7, torch::kInt64)));
  EXPECT_TRUE(state[2].all().item<bool>());
  EXPECT_EQ(state[3].item<double>(), 2.0);

  // The others wait while rank 0 alone does something slow.
  const auto t0 = Clock::now();
  if (r == 0) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  g.rank0_done("a checkpoint");
  if (r == 1) EXPECT_GE(seconds_since(t0), 0.4);
  g.barrier("the last barrier");
}

// A CLIP step on a global batch of 8 through a linear "encoder" W and the temperature s': the
// 1-process loss and gradients, and (as each of 2 ranks holding 4 rows) gather_features, the loss
// on every rank and the trainer's gradient average. Both in float64, so 1e-5 measures the method.
struct ContrastiveStep {
  torch::Tensor loss, grad_w, grad_s, gathered;
};

ContrastiveStep contrastive_step(int rank, int world, ProcessGroup* group) {
  torch::manual_seed(5);
  const torch::Tensor a = torch::randn({8, 6}, torch::kDouble), b = a + 0.5 * torch::randn({8, 6}, torch::kDouble);
  torch::Tensor w = (torch::eye(6, torch::kDouble) + 0.1 * torch::randn({6, 6}, torch::kDouble)).requires_grad_(true);
  torch::Tensor s = torch::tensor(kClipLogitScaleInit, torch::kDouble).requires_grad_(true);
  const int64_t n = 8 / world;
  torch::Tensor fa = torch::matmul(a.narrow(0, rank * n, n), w), fb = torch::matmul(b.narrow(0, rank * n, n), w);
  if (group) fa = gather_features(fa, *group, "the image features"), fb = gather_features(fb, *group, "the text features");
  ContrastiveStep out;
  out.gathered = fa.detach().clone();
  out.loss = clip_loss(fa, fb, s);
  out.loss.backward();
  std::vector<torch::Tensor> grads = {w.grad(), s.grad()};
  if (group) {
    group->allreduce_sum(grads, "the gradient average");
    for (auto& g : grads) g /= world;
  }
  out.grad_w = grads[0], out.grad_s = grads[1];
  return out;
}

TEST(Rank, ContrastiveGather) {
  if (!in_a_job()) GTEST_SKIP() << "runs as a rank of ProcessGroup.ContrastiveGatherStepIsTheOneProcessStep";
  ProcessGroup g(job(20));
  const ContrastiveStep one = contrastive_step(0, 1, nullptr), two = contrastive_step(g.rank(), 2, &g);
  EXPECT_TRUE(two.gathered.allclose(one.gathered, 0, 1e-12)) << "the gathered features are the global batch's";
  EXPECT_NEAR(two.loss.item<double>(), one.loss.item<double>(), 1e-5);
  EXPECT_LE((two.grad_w - one.grad_w).abs().max().item<double>(), 1e-5) << "the encoder's gradient";
  EXPECT_LE((two.grad_s - one.grad_s).abs().max().item<double>(), 1e-5) << "the temperature's gradient";
  // Ranks that disagree on N are named, not mixed.
  const std::string e = error_of([&] { gather_features(torch::zeros({g.rank() + 2, 6}), g, "uneven features"); });
  EXPECT_NE(e.find("uneven features: ranks hold features of different shapes"), std::string::npos) << e;
}

TEST(ProcessGroup, ContrastiveGatherStepIsTheOneProcessStep) {
  const std::string e = run_as_ranks("ContrastiveGather");
  EXPECT_EQ(e, "") << e;
}

TEST(ProcessGroup, Collectives) {
  if (in_a_job()) GTEST_SKIP();
  const std::string e = run_as_ranks("Collectives");
  EXPECT_EQ(e, "");
}

TEST(Rank, PeerDies) {
  if (!in_a_job()) GTEST_SKIP() << "runs as a rank of ProcessGroup.ADeadRankFailsTheCollectiveAtOnce";
  ProcessGroup g(job(30));
  g.allreduce_sum(1.0, "the first all-reduce");
  if (g.rank() == 1) ::raise(SIGKILL);
  const auto t0 = Clock::now();
  const std::string e = error_of([&] { g.allreduce_sum(1.0, "the second all-reduce"); });
  std::cout << "rank 0 after its peer died (" << seconds_since(t0) << " s): " << e << "\n";
  EXPECT_LT(seconds_since(t0), 30.0);
  EXPECT_NE(e.find("rank 0 of 2: the second all-reduce failed"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { g.barrier("after"); }).find("not usable"), std::string::npos);
}

TEST(ProcessGroup, ADeadRankFailsTheCollectiveAtOnce) {
  if (in_a_job()) GTEST_SKIP();
  const auto t0 = Clock::now();
  const std::string e = run_as_ranks("PeerDies", 40);  // rank 0 has time to see it itself
  EXPECT_LT(seconds_since(t0), 30.0);
  EXPECT_NE(e.find("rank 1 (pid"), std::string::npos) << e;
  EXPECT_NE(e.find("killed by signal 9 (SIGKILL)"), std::string::npos) << e;
  EXPECT_EQ(e.find("rank 0"), std::string::npos) << e;  // rank 0 passed: it got its error
}

TEST(Rank, PeerStalls) {
  if (!in_a_job()) GTEST_SKIP() << "runs as a rank of ProcessGroup.AStalledRankFailsTheCollectiveWithinTheTimeout";
  const double timeout = 2;
  ProcessGroup g(job(timeout));
  g.allreduce_sum(1.0, "the first all-reduce");
  if (g.rank() == 1) {
    std::this_thread::sleep_for(std::chrono::seconds(4));  // alive, but not calling
    std::_Exit(0);
  }
  const auto t0 = Clock::now();
  const std::string e = error_of([&] { g.allreduce_sum(1.0, "the second all-reduce"); });
  const double waited = seconds_since(t0);
  std::cout << "rank 0 with a stalled peer (" << waited << " s): " << e << "\n";
  EXPECT_GE(waited, timeout - 0.5);
  EXPECT_LT(waited, timeout + 3);
  EXPECT_NE(e.find("rank 0 of 2: the second all-reduce failed"), std::string::npos) << e;
  EXPECT_NE(e.find("--dist-timeout"), std::string::npos) << e;
}

TEST(ProcessGroup, AStalledRankFailsTheCollectiveWithinTheTimeout) {
  if (in_a_job()) GTEST_SKIP();
  EXPECT_EQ(run_as_ranks("PeerStalls", 10), "");
}

TEST(Rank, NobodyAtTheRendezvous) {
  if (!in_a_job()) GTEST_SKIP();
  if (distributed_from_environment().rank == 1) return;  // rank 1 never joins
  const auto t0 = Clock::now();
  const std::string e = error_of([&] { ProcessGroup g(job(2)); });
  EXPECT_LT(seconds_since(t0), 10.0);
  EXPECT_NE(e.find("rank 0 of 2: the rendezvous at 127.0.0.1:"), std::string::npos) << e;
  EXPECT_NE(e.find("did every rank start?"), std::string::npos) << e;
}

TEST(ProcessGroup, ARankThatNeverJoinsFailsTheRendezvous) {
  if (in_a_job()) GTEST_SKIP();
  EXPECT_EQ(run_as_ranks("NobodyAtTheRendezvous", 10), "");
}

}  // namespace
}  // namespace vtla::train
