// The tactile step against the simulation step (docs/results/benchmarks.md, "Tactile step"): per
// control step of a scripted-expert episode, the time of env.step() (20 physics steps, decode, IK)
// and of env.observe() without cameras (the tactile frame from every pad, plus the state vector),
// for the geometric pressure model and the earlier contact-point model in the same run, on the
// gripper (2 pads, 108 taxels) and the hand (824 taxels). `tactile_share` is observe / step over
// the steps where a pad is pressed; the target is <= 0.25.
#include <chrono>

#include <benchmark/benchmark.h>

#include "expert_cycle.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/tasks/task.hpp"

namespace {

using namespace vtla;
using Clock = std::chrono::steady_clock;

const char* kTasks[] = {"pick_place_gripper", "pick_place_hand"};
const char* kModels[] = {"geometry", "contact_points"};

void BM_TactileStep(benchmark::State& state) {
  tasks::TaskConfig task;
  std::shared_ptr<const EndEffector> effector;
  try {
    task = tasks::TaskConfig::load(std::string(VTLA_SOURCE_DIR) + "/configs/tasks/" + kTasks[state.range(0)] + ".yaml");
    task.tactile_model = kModels[state.range(1)];
    effector = tasks::make_effector(task, bench::registry());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  bench::ExpertCycle run(task, effector, false);
  tasks::TaskEnv* env = run.env.get();
  double sim_s = 0, obs_s = 0, sim_pressed_s = 0, obs_pressed_s = 0;
  int64_t steps = 0, pressed = 0;
  for (auto _ : state) {
    if (env->done()) {
      state.PauseTiming();
      run.start();
      state.ResumeTiming();
    }
    const auto action = run.expert->act(*env).action;
    const auto t0 = Clock::now();
    env->step(action);
    const auto t1 = Clock::now();
    const tasks::TaskObservation o = env->observe();
    const auto t2 = Clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count(), b = std::chrono::duration<double>(t2 - t1).count();
    sim_s += s, obs_s += b, ++steps;
    bool touch = false;
    for (const auto& pad : o.tactile.pads)
      for (const auto& f : pad) touch = touch || f.fz > 0;
    if (touch) sim_pressed_s += s, obs_pressed_s += b, ++pressed;
  }
  const double n = static_cast<double>(std::max<int64_t>(1, steps)), np = static_cast<double>(std::max<int64_t>(1, pressed));
  state.counters["step_ms"] = 1e3 * sim_s / n;
  state.counters["observe_ms"] = 1e3 * obs_s / n;
  state.counters["pressed_observe_ms"] = 1e3 * obs_pressed_s / np;
  state.counters["pressed_fraction"] = static_cast<double>(pressed) / n;
  state.counters["tactile_share"] = pressed > 0 ? obs_pressed_s / sim_pressed_s : 0.0;
  state.counters["steps_per_s"] = n / (sim_s + obs_s);
  state.SetLabel(std::string(kTasks[state.range(0)]) + ", " + kModels[state.range(1)]);
}
BENCHMARK(BM_TactileStep)
    ->ArgNames({"task", "model"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(4.0);

}  // namespace

BENCHMARK_MAIN();
