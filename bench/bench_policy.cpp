// Policy latency at tiny scale and encoder throughput against SGEMM (docs/results/performance.md).
//   BM_Act           omnivtla act(): 2 cameras + dual tactile + prompt + state, 10 flow steps, KV cache
//   BM_ActNoCache    the same, recomputing the prefix at every flow step
//   BM_Encoder       a CLIP-architecture ViT-B/16 at 224 px (a tactile encoder at a realistic size), GFLOPS
//   BM_Sgemm         torch::mm at the encoder's MLP shape [197x768]x[768x3072], GFLOPS
// Threads: $VTLA_BENCH_THREADS (default 1) for LibTorch and OpenBLAS alike. With
// $VTLA_BENCH_CKPT set, the policy is saved there first (with `example_obs.safetensors`) so the
// Python twin (bench/reference/policy_torch.py) runs the same weights on the same input.
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "vtla/core/config.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/policy/policy.hpp"

namespace {

int bench_threads() {
  const char* t = std::getenv("VTLA_BENCH_THREADS");
  return t ? std::max(1, std::atoi(t)) : 1;
}

void set_threads(int n) {
  torch::set_num_threads(n);
  using SetThreads = void (*)(int);
  if (auto fn = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) fn(n);
}

vtla::PluginRegistry& registry() {
  static vtla::PluginRegistry* r = [] {
    auto* reg = new vtla::PluginRegistry();
    reg->load_default();
    return reg;
  }();
  return *r;
}

struct PolicyFixture {
  vtla::Policy policy;
  vtla::Observation obs;
  static PolicyFixture& get() {
    static PolicyFixture* f = [] {
      vtla::PolicyOptions o;
      o.random_init = true;
      o.overrides = {"runtime.threads=" + std::to_string(bench_threads())};
      auto* fx = new PolicyFixture{vtla::Policy::from_config(VTLA_SOURCE_DIR "/configs/variants/omnivtla.yaml", registry(), o), {}};
      set_threads(bench_threads());
      fx->policy.train(false);
      fx->obs = fx->policy.example_observation(1, 0);
      if (const char* dir = std::getenv("VTLA_BENCH_CKPT")) {
        fx->policy.save(dir);
        vtla::TensorMap t;
        for (auto& [k, v] : fx->obs.images) t[k] = v;
        for (auto& [k, v] : fx->obs.tactile) t[k] = v;
        t["state"] = fx->obs.state;
        // What the encoders see (tactile images rendered by the sensor layout), for the twin.
        vtla::Observation seen = fx->policy.prepare(fx->obs);
        for (auto& [k, v] : seen.tactile) t["prepared/" + k] = v;
        t["prepared/state"] = seen.state;
        vtla::save_tensors(std::string(dir) + "/example_obs.safetensors", t, {{"prompt", fx->obs.prompt[0]}});
        vtla::ActOptions a;
        torch::NoGradGuard ng;
        vtla::save_tensors(std::string(dir) + "/example_actions.safetensors", {{"actions", fx->policy.predict(fx->obs, a)}});
      }
      return fx;
    }();
    return *f;
  }
};

void run_act(benchmark::State& state, bool cache) {
  PolicyFixture& f = PolicyFixture::get();
  vtla::ActOptions o;
  o.use_cache = cache;
  torch::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(f.policy.act(f.obs, {}, o).actions);
  state.counters["threads"] = bench_threads();
}

void BM_Act(benchmark::State& state) { run_act(state, true); }
void BM_ActNoCache(benchmark::State& state) { run_act(state, false); }

// FLOPs of one ViT forward (multiply-add = 2): patch embedding, QKV/out projections, attention
// scores and weighted sums, MLP.
double vit_flops(int64_t S, int64_t P, int64_t W, int64_t L, int64_t M, bool cls) {
  const double n = static_cast<double>((S / P) * (S / P) + (cls ? 1 : 0));
  const double patches = static_cast<double>((S / P) * (S / P));
  double f = 2.0 * patches * (3.0 * P * P) * W;
  f += L * (2.0 * n * W * 3 * W + 2.0 * n * W * W + 2.0 * 2.0 * n * n * W + 2.0 * 2.0 * n * W * M);
  return f;
}

void BM_Encoder(benchmark::State& state) {
  set_threads(bench_threads());
  static std::shared_ptr<vtla::Encoder> enc = [] {
    vtla::ConfigNode block = vtla::parse_yaml(
        "type: encoder.vit\nflavour: clip\ninputs: [tactile/gripper]\nimage_size: 224\npatch_size: 16\n"
        "width: 768\ndepth: 12\nheads: 12\nmlp_dim: 3072\npooling: tokens\n",
        "<bench encoder>");
    auto e = registry().create_encoder(block, vtla::BuildOptions{});
    e->eval();
    return e;
  }();
  vtla::Observation obs;
  obs.tactile["tactile/gripper"] = torch::rand({1, 3, 224, 224}) * 2 - 1;
  torch::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(enc->encode(obs).x);
  state.counters["GFLOPS"] = benchmark::Counter(vit_flops(224, 16, 768, 12, 3072, true) * 1e-9,
                                                benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = bench_threads();
}

void BM_Sgemm(benchmark::State& state) {
  set_threads(bench_threads());
  torch::Tensor a = torch::randn({197, 768}), b = torch::randn({768, 3072}), c = torch::empty({197, 3072});
  for (auto _ : state) {
    torch::mm_out(c, a, b);
    benchmark::DoNotOptimize(c.data_ptr<float>());
  }
  state.counters["GFLOPS"] = benchmark::Counter(2.0 * 197 * 768 * 3072 * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = bench_threads();
}

}  // namespace

// CPU time is the process's (all threads), as the twin's time.process_time(): on this shared machine
// wall time mostly measures the other jobs, and the GFLOPS counters are rates over CPU time.
BENCHMARK(BM_Act)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime();
BENCHMARK(BM_ActNoCache)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime();
BENCHMARK(BM_Encoder)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime();
BENCHMARK(BM_Sgemm)->Unit(benchmark::kMillisecond)->MinTime(1.0)->MeasureProcessCPUTime();
BENCHMARK_MAIN();
