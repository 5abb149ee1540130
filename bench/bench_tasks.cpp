// The benchmark environment's throughput (docs/results/benchmarks.md, "Simulation"): control steps
// per second of pick_place_gripper driven by its scripted expert, without rendering and with both
// cameras rendered every step at 96 x 96 (what a camera policy reads), and the worker pool's
// speed-up, 1 vs 2 workers on the same episode plan in the same run.
#include <chrono>
#include <cstdlib>

#include <benchmark/benchmark.h>

#include "expert_cycle.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/pool.hpp"
#include "vtla/core/registry.hpp"

namespace {

using namespace vtla;

// As `vtla rollout` does: one llvmpipe raster thread per context (see apps/cmd_rollout.cpp).
const bool kOneRasterThread = [] { return setenv("LP_NUM_THREADS", "1", /*overwrite=*/0) == 0; }();

tasks::TaskConfig task96(int max_steps) {
  tasks::TaskConfig t = tasks::TaskConfig::load(std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml");
  t.image_width = t.image_height = 96;
  t.max_steps = max_steps;
  return t;
}

// The task's effector plugin; a missing plugin (or any setup error) skips the benchmark with the
// message instead of terminating the program.
std::shared_ptr<const EndEffector> effector_or_skip(benchmark::State& state, const tasks::TaskConfig& task) {
  try {
    return tasks::make_effector(task, bench::registry());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

// One control step (20 physics steps, decode + IK) per iteration; with render, observe() renders
// base and wrist. Episode resets run outside the timing.
void BM_EnvStep(benchmark::State& state) {
  const bool render = state.range(0) != 0;
  const tasks::TaskConfig task = task96(1500);
  const auto effector = effector_or_skip(state, task);
  if (!effector) return;
  bench::ExpertCycle run(task, effector, render);
  tasks::TaskEnv* env = run.env.get();
  int64_t steps = 0;
  for (auto _ : state) {
    if (env->done()) {
      state.PauseTiming();
      run.start();
      state.ResumeTiming();
    }
    if (render) benchmark::DoNotOptimize(env->observe().base_rgb.data());
    env->step(run.expert->act(*env).action);
    ++steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.SetLabel(render ? "base + wrist rendered at 96x96 every step" : "no rendering");
}
// Process CPU time: llvmpipe renders on its own threads, which count against the core budget.
BENCHMARK(BM_EnvStep)->ArgName("render")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(5.0)->MeasureProcessCPUTime();

// The same plan (4 expert episodes of at most 150 steps, scenes built at every reset as in a
// rollout) on 1 then 2 workers; steps/s of each and the ratio as counters.
void BM_PoolSpeedup(benchmark::State& state) {
  const bool render = state.range(0) != 0;
  const tasks::TaskConfig task = task96(150);
  const auto effector = effector_or_skip(state, task);
  if (!effector) return;
  const auto plan = tasks::plan_episodes(task, task.object_names(false), 4, 2);
  tasks::PoolSpec spec;
  spec.make_env = [&](int) { return tasks::make_env(task, effector, render); };
  spec.make_controller = [](int) { return tasks::make_expert({true, 0, 3}); };
  if (render)  // a camera policy's load: both cameras every step
    spec.make_recorder = [](const tasks::EpisodePlan&) -> std::unique_ptr<tasks::EpisodeRecorder> {
      struct Observe : tasks::EpisodeRecorder {
        void step(tasks::TaskEnv& env, const Eigen::VectorXd&) override { benchmark::DoNotOptimize(env.observe().base_rgb.data()); }
        void finish(tasks::TaskEnv&, const eval::EpisodeMetrics&) override {}
      };
      return std::make_unique<Observe>();
    };
  double rate[3] = {0, 0, 0};
  for (auto _ : state) {
    for (int w = 1; w <= 2; ++w) {
      spec.workers = w;
      const auto t0 = std::chrono::steady_clock::now();
      int64_t steps = 0;
      for (const auto& m : tasks::run_pool(plan, spec)) steps += m.completion_steps;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rate[w] = static_cast<double>(steps) / s;
    }
  }
  state.counters["steps_per_s_1_worker"] = rate[1];
  state.counters["steps_per_s_2_workers"] = rate[2];
  state.counters["speedup_2_vs_1"] = rate[2] / rate[1];
  state.SetLabel(render ? "both cameras at 96x96 every step" : "no rendering");
}
BENCHMARK(BM_PoolSpeedup)->ArgName("render")->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
