// Policy latency at tiny scale and encoder throughput against SGEMM (docs/results/performance.md).
//   BM_Act           omnivtla act(): 2 cameras + dual tactile + prompt + state, 10 flow steps, KV cache
//   BM_ActNoCache    the same, recomputing the prefix at every flow step
//   BM_Encoder       a CLIP-architecture ViT-B/16 at 224 px (a tactile encoder at a realistic size), GFLOPS
//   BM_Sgemm         torch::mm at the encoder's MLP shape [197x768]x[768x3072], GFLOPS
//   BM_Elementwise   LayerNorm, RMSNorm, softmax, GELU-tanh, RoPE at paper-scale shapes
//   BM_Sgemm2048     torch::mm at 2048x2048x2048: the BLAS's peak, the FLOP limit of bench/paper_scale.sh
// Threads: $VTLA_BENCH_THREADS (default 1) for LibTorch and OpenBLAS alike. With
// $VTLA_BENCH_CKPT set, the policy is saved there first (with `example_obs.safetensors`) so the
// Python twin (bench/reference/policy_torch.py) runs the same weights on the same input.
#include <cstdlib>
#include <filesystem>
#include <map>

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "vtla/core/config.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/nn/attention_plan.hpp"
#include "vtla/nn/layers.hpp"
#include "vtla/nn/param_factory.hpp"

namespace {

int bench_threads() {
  const char* t = std::getenv("VTLA_BENCH_THREADS");
  return t ? std::max(1, std::atoi(t)) : 1;
}

// Both thread counts as the run saw them (LibTorch intra-op, OpenBLAS).
void count_threads(benchmark::State& state) {
  const vtla::ThreadingInfo t = vtla::threading_info();
  state.counters["threads"] = t.intra_op;
  state.counters["blas_threads"] = t.blas;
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
      vtla::set_threads(bench_threads());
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
  std::vector<vtla::StageTime> stages;
  o.timings = &stages;
  torch::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(f.policy.act(f.obs, {}, o).actions);
  // Mean wall ms per act() of each stage group: prepare, encoders, fusion (prefix pass), head, decode.
  std::map<std::string, double> group;
  for (const vtla::StageTime& t : stages) group["ms_" + t.stage.substr(0, t.stage.find_first_of(". "))] += t.ms;
  for (const auto& [name, ms] : group) state.counters[name] = ms / static_cast<double>(state.iterations());
  count_threads(state);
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
  vtla::set_threads(bench_threads());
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
  state.counters["GFLOP"] = vit_flops(224, 16, 768, 12, 3072, true) * 1e-9;  // per call
  count_threads(state);
}

// torch::mm_out [MxK]x[KxN] into a kept output, GFLOPS over wall time.
void run_sgemm(benchmark::State& state, int64_t M, int64_t K, int64_t N) {
  vtla::set_threads(bench_threads());
  torch::Tensor a = torch::randn({M, K}), b = torch::randn({K, N}), c = torch::empty({M, N});
  for (auto _ : state) {
    torch::mm_out(c, a, b);
    benchmark::DoNotOptimize(c.data_ptr<float>());
  }
  const double gflop = 2.0 * static_cast<double>(M * K * N) * 1e-9;
  state.counters["GFLOPS"] = benchmark::Counter(gflop, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP"] = gflop;  // per call
  count_threads(state);
}

void BM_Sgemm(benchmark::State& state) { run_sgemm(state, 197, 768, 3072); }

// Element-wise and reduction kernels at paper-scale shapes, the work LibTorch's own threads do
// (GEMMs aside): 0 LayerNorm [512,1152] (SigLIP, 2 images), 1 RMSNorm [560,2048] (Gemma prefix),
// 2 softmax [8,560,560] (prefix attention), 3 GELU-tanh [560,16384] (Gemma MLP, into a kept
// buffer: a fresh 37 MB output costs more in page faults than the GELU itself), 4 RoPE
// [1,8,560,256] (prefix queries).
void BM_Elementwise(benchmark::State& state) {
  vtla::set_threads(bench_threads());
  static const char* kNames[] = {"layer_norm", "rms_norm", "softmax", "gelu_tanh", "rope"};
  const int64_t op = state.range(0);
  vtla::BuildOptions build;
  vtla::nn::ParamFactory pf(build);
  vtla::nn::LayerNorm layer_norm(pf, 1152);
  vtla::nn::RMSNorm rms_norm(pf, 2048);
  const vtla::nn::RopeTable rope =
      vtla::nn::RopeTable::make(torch::arange(560).unsqueeze(0), 256, 10000.0, torch::kCPU);
  const std::vector<std::vector<int64_t>> shapes = {{512, 1152}, {560, 2048}, {8, 560, 560}, {560, 16384}, {1, 8, 560, 256}};
  torch::Tensor x = torch::randn(shapes[static_cast<size_t>(op)]);
  torch::Tensor out = torch::empty_like(x);  // GELU writes into a kept buffer, as the blocked MLP does
  torch::NoGradGuard no_grad;
  for (auto _ : state) {
    torch::Tensor y;
    switch (op) {
      case 0: y = layer_norm.forward(x); break;
      case 1: y = rms_norm.forward(x); break;
      case 2: y = torch::softmax(x, -1); break;
      case 3: y = at::gelu_out(out, x, "tanh"); break;
      default: y = rope.apply(x); break;
    }
    benchmark::DoNotOptimize(y.data_ptr<float>());
  }
  state.SetLabel(kNames[op]);
  state.SetBytesProcessed(state.iterations() * x.nbytes());
  count_threads(state);
}

// The FLOP limit's reference: a square SGEMM large enough to run at the BLAS's peak
// (bench/paper_scale.sh divides analytic FLOPs by it).
void BM_Sgemm2048(benchmark::State& state) { run_sgemm(state, 2048, 2048, 2048); }

}  // namespace

// Wall time is what a user feels (bench/compare_policy.sh compares wall medians on a quiet machine);
// the CPU column is the process's (all threads), and the GFLOPS counters are rates over wall time.
BENCHMARK(BM_Act)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_ActNoCache)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Encoder)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Sgemm)->Unit(benchmark::kMillisecond)->MinTime(1.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Elementwise)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond)->MinTime(0.5)->UseRealTime();
BENCHMARK(BM_Sgemm2048)->Unit(benchmark::kMillisecond)->MinTime(1.0)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK_MAIN();
