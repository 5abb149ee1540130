// The real-time control loop on the simulated task (vtla/tasks/task_robot.hpp,
// vtla/tasks/loop_controller.hpp, `vtla rollout --control-loop`): episodes paced in wall-clock time,
// every tick one environment step, the watchdog's held ticks with a slowed policy, the statistics
// per episode, and the CLI's outputs. Tiny OmniVTLA at random init; skipped without EGL (it reads
// cameras). Wall-clock assertions are lower bounds only (pacing can only make a run slower).
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "build_registry.hpp"
#include "skip_without_egl.hpp"
#include "error_of.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/serve/control_loop.hpp"
#include "vtla/sim/sim.hpp"
#include "vtla/tasks/loop_controller.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/task_robot.hpp"

namespace vtla::tasks {
namespace {

namespace fs = std::filesystem;
using test::registry;

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml";
const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";
const std::string kVariant = std::string(VTLA_SOURCE_DIR) + "/configs/variants/omnivtla.yaml";

TaskConfig short_task(int steps) {
  TaskConfig t = TaskConfig::load(kTask);
  t.max_steps = steps;
  return t;
}

std::shared_ptr<Policy> tiny_policy() {
  PolicyOptions o;
  o.random_init = true;
  return std::make_shared<Policy>(Policy::from_config(kVariant, registry(), o));
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

TEST(ControlLoopTask, LoopControllerPacesEpisodesInRealTime) {
  const TaskConfig t = short_task(30);
  SKIP_WITHOUT_EGL();
  auto env = make_env(t, make_effector(t, registry()), true);
  int flushed = 0;
  int64_t flushed_ticks = 0;
  LoopControllerOptions o;
  o.flow_steps = 2;
  o.loop.execute_horizon = 5;
  o.on_episode = [&](const ControlStats& s) {
    ++flushed;
    flushed_ticks += s.ticks;
  };
  {
    LoopController c(tiny_policy(), o);
    const auto t0 = std::chrono::steady_clock::now();
    const eval::EpisodeMetrics m = run_episode(*env, c, "can", 5, 0);
    const double wall = seconds_since(t0);
    // Random weights may drive the arm out of reach (a recorded IK failure) before the limit.
    ASSERT_GT(env->steps(), 8) << m.failure;
    const ControlStats& s = c.stats();
    EXPECT_EQ(s.ticks, env->steps());
    EXPECT_EQ(s.rate_hz, 30);
    EXPECT_GE(wall, (env->steps() - 1) / 30.0 - 0.005) << "ticks are paced at 30 Hz";
    EXPECT_GE(s.chunks_predicted, env->steps() / 5);  // 5 of each chunk at most
    EXPECT_EQ(s.inference_ms.size(), static_cast<size_t>(s.chunks_predicted));
    EXPECT_EQ(s.jitter_ms.size(), static_cast<size_t>(s.ticks - 1));
    EXPECT_TRUE(std::isfinite(m.eef_smoothness));
    EXPECT_EQ(flushed, 0);
    const int64_t first = s.ticks;
    run_episode(*env, c, "gum_tin", 6, 1);  // the first episode's statistics are handed on at this reset
    EXPECT_EQ(flushed, 1);
    EXPECT_EQ(flushed_ticks, first);
  }
  EXPECT_EQ(flushed, 2);  // and the last one's when the controller goes
  const std::string e = test::error_of([&] {
    LoopControllerOptions bad;
    bad.loop.execute_horizon = 11;
    LoopController c(tiny_policy(), bad);
  });
  EXPECT_NE(e.find("0..10"), std::string::npos) << e;
}

TEST(ControlLoopTask, SlowPolicyHoldsTheLastCommandUntilTheEpisodeEnds) {
  const TaskConfig t = short_task(40);
  SKIP_WITHOUT_EGL();
  auto env = make_env(t, make_effector(t, registry()), true);
  auto policy = tiny_policy();
  env->reset("can", 3, 0);
  TaskRobot robot(*env, *policy);
  ControlLoopOptions o;
  o.rate_hz = t.control_hz;
  o.mode = InferenceMode::Sync;
  o.inference_delay_ms = 100;  // 3 ticks: every sync request leaves the queue dry
  ControlLoop loop(policy_predictor(policy, {2, 0}), o);
  const ControlStats s = loop.run(robot);  // until env.done()
  ASSERT_TRUE(env->done());
  ASSERT_GT(env->steps(), 12) << env->failure();
  EXPECT_EQ(s.ticks, env->steps());
  EXPECT_GT(s.late_chunks, 0) << s.summary();
  EXPECT_GE(s.held_ticks, 2 * s.late_chunks) << s.summary();
  EXPECT_GT(s.dropped_steps, 0);
  EXPECT_GE(s.inference().p50, 100.0);
}

TEST(ControlLoopTask, RolloutCommandRunsTheControlLoop) {
  const TaskConfig t = short_task(5);
  SKIP_WITHOUT_EGL();
  const fs::path dir = fs::temp_directory_path() / ("vtla_rollout_loop_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string base = kVtla + " rollout --task " + kTask + " --policy " + kVariant +
                           " --episodes 2 --max-steps 20 --flow-steps 2 --random-init --threads 1 --quiet --out " + (dir / "run").string();
  const std::string cmd = base + " --control-loop --loop-mode sync --inference-delay-ms 80 > " + (dir / "log.txt").string() + " 2>&1";
  fs::create_directories(dir);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << read(dir / "log.txt");
  const std::string md = read(dir / "run" / "control_loop.md");
  EXPECT_NE(md.find("control loop at 30 Hz (sync, +80 ms per inference)"), std::string::npos) << md;
  EXPECT_NE(md.find("| late chunks |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| late chunks | 0 |"), std::string::npos) << md;  // 80 ms = 2.4 ticks: sync goes late
  EXPECT_NE(read(dir / "run" / "summary.md").find("executing 10 of 10 actions per chunk"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "run" / "metrics.csv"));
  // The loop's options need the loop.
  const std::string bad = base + " --threshold 0.2 > " + (dir / "bad.txt").string() + " 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(read(dir / "bad.txt").find("apply to --control-loop"), std::string::npos) << read(dir / "bad.txt");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vtla::tasks
