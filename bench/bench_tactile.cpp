// The tactile pipeline and the touch process: one gripper frame (2 Paxini pads, 108 taxels) to a
// 224 x 224 tactile image; the synthetic-ObjTac touch process in simulation steps per second,
// without and with the 30 FPS camera; and the cost of building one object's scene.
#include <random>

#include <benchmark/benchmark.h>

#include "vtla/synth/objtac.hpp"
#include "vtla/tactile/tactile.hpp"

namespace {

using namespace vtla;

const tactile::TactileLayout& gripper() {
  static const tactile::TactileLayout layout =
      tactile::TactileLayout::load(std::string(VTLA_SOURCE_DIR) + "/configs/sensors/paxini_gripper.yaml");
  return layout;
}

tactile::TactileFrame random_frame(const tactile::TactileLayout& layout, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> shear(-3.0, 3.0), normal(0.0, 8.0);
  tactile::TactileFrame f = layout.zero_frame();
  for (auto& pad : f.pads)
    for (auto& t : pad) t = {shear(rng), shear(rng), normal(rng)};
  return f;
}

// Sensor model (quantisation) + max-min normalisation + stitching + INTER_AREA resize to 224.
void BM_GripperFrameToImage224(benchmark::State& state) {
  const auto& layout = gripper();
  tactile::SensorModel sensor(layout.sensor);
  const tactile::TactileFrame forces = random_frame(layout, 1);
  const tactile::ImageOptions opt{tactile::NormMode::Fixed, 224, tactile::Interp::Area};
  for (auto _ : state) {
    tactile::Image img = tactile::tactile_image(layout, sensor.measure(forces), opt);
    benchmark::DoNotOptimize(img.data.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GripperFrameToImage224)->Unit(benchmark::kMicrosecond);

const std::vector<synth::ObjectSpec>& objects() {
  static const auto table = synth::load_object_table(std::string(VTLA_SOURCE_DIR) + "/configs/datasets/objtac_objects.yaml");
  return table;
}

// Object 0 = a smooth rigid sphere; arg 3 = the rough remote control (a field of bumps under the pad).
void touch(benchmark::State& state, bool video) {
  const synth::ObjectSpec& spec = objects()[static_cast<size_t>(state.range(0))];
  synth::TouchOptions opt;
  opt.scale = 0.1;
  opt.video = video;
  synth::TouchProcess tp(spec, opt, 7);
  const synth::TrialPlan plan = tp.plan(11);
  int64_t steps = 0;
  for (auto _ : state) {
    ObjTacTrial trial;
    steps += tp.run(plan, trial).steps;
    benchmark::DoNotOptimize(trial.tactile.forces.data.data());
  }
  state.SetItemsProcessed(steps);  // items/s = simulation steps per second (1 step = 1/600 s)
  state.counters["bumps"] = static_cast<double>(tp.scene().geom_count() - 4);
}
void BM_TouchStepsNoRender(benchmark::State& state) { touch(state, false); }
void BM_TouchStepsRender224(benchmark::State& state) { touch(state, true); }
// Process CPU time: llvmpipe renders on worker threads of its own. Rates are per CPU second, which
// on a shared machine is steadier than wall time.
BENCHMARK(BM_TouchStepsNoRender)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_TouchStepsRender224)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_TouchSceneSetup(benchmark::State& state) {
  synth::TouchOptions opt;
  opt.scale = 0.02;
  opt.video = state.range(0) != 0;
  for (auto _ : state) {
    synth::TouchProcess tp(objects()[3], opt, 7);
    benchmark::DoNotOptimize(&tp);
  }
}
BENCHMARK(BM_TouchSceneSetup)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
