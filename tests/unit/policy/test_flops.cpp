// analytic_flops (vtla/policy/flops.hpp): a hand count of a small composition, the count a real
// tiny act() dispatches (matmul-class ATen ops seen through a RecordFunction callback), the
// paper-scale pi0 total, and blocks without a FLOP model.
#include <gtest/gtest.h>

#include <ATen/record_function.h>
#include <torch/types.h>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "build_registry.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/policy/flops.hpp"
#include "vtla/policy/policy.hpp"

using namespace vtla;

namespace {

std::string variant(const std::string& name) {
  return std::string(VTLA_SOURCE_DIR) + "/configs/variants/" + name + ".yaml";
}

Composition compose_meta(const ConfigNode& config) {
  ComposeOptions o;
  o.meta = true;
  return Composition::compose(config, test::registry(), o);
}

// ---- Measured FLOPs: every matmul-class ATen op an act() dispatches -------------------------
// Leaf ops only: aten::linear dispatches to addmm or matmul, aten::matmul to mm / bmm, a CPU bmm
// may run addmm_ per batch item and a convolution its own GEMMs; so an op that starts while a
// counted op is running on the same thread is not counted again. VTLA_TRACE_FLOPS=1 prints each
// counted op with its FLOPs and input shapes (stderr).
namespace measured {

std::mutex mutex;
double total = 0;
thread_local int depth = 0;

struct Counted : at::ObserverContext {};

double numel(c10::IntArrayRef sizes) {
  double n = 1;
  for (int64_t s : sizes) n *= static_cast<double>(s);
  return n;
}

// 2 x multiply-adds of the op, or -1 when the op is not matmul-class.
double flops_of(const at::RecordFunction& fn) {
  const char* name = fn.name();
  auto is = [name](const char* n) { return std::strcmp(name, n) == 0; };
  auto in = [&fn](size_t i) { return fn.inputs()[i].toTensor().sizes(); };
  if (is("aten::mm")) return 2 * numel(in(0)) * in(1)[1];                        // [M,K] x [K,N]
  if (is("aten::addmm") || is("aten::addmm_")) return 2 * numel(in(1)) * in(2)[1];
  if (is("aten::bmm")) return 2 * numel(in(0)) * in(1)[2];                       // [B,M,K] x [B,K,N]
  if (is("aten::baddbmm") || is("aten::baddbmm_")) return 2 * numel(in(1)) * in(2)[2];
  if (is("aten::mv") || is("aten::dot")) return 2 * numel(in(0));
  if (is("aten::addmv") || is("aten::addmv_")) return 2 * numel(in(1));
  if (is("aten::convolution")) {
    // (input, weight, bias, stride, padding, dilation, transposed, output_padding, groups)
    const c10::IntArrayRef x = in(0), w = in(1);
    const bool transposed = fn.inputs()[6].toBool();
    const int64_t groups = fn.inputs()[8].toInt();
    const double kernel = numel(w.slice(2));
    if (transposed)  // weight [Cin, Cout/groups, k...]: every input element meets Cout/groups x kernel weights
      return 2 * numel(x) * w[1] * kernel;
    // stride, padding, dilation: one value per spatial dim, or one for all (conv2d's default dilation 1).
    auto param = [&fn](size_t i, size_t d) {
      const std::vector<int64_t> v = fn.inputs()[i].toIntVector();
      return v.size() > d ? v[d] : v.at(0);
    };
    double outputs = static_cast<double>(x[0] * w[0]);  // batch x Cout
    for (size_t d = 0; d + 2 < x.size(); ++d)
      outputs *= static_cast<double>((x[2 + d] + 2 * param(4, d) - param(5, d) * (w[2 + d] - 1) - 1) / param(3, d) + 1);
    return 2 * outputs * (static_cast<double>(x[1] / groups) * kernel);
  }
  return -1;
}

std::unique_ptr<at::ObserverContext> on_start(const at::RecordFunction& fn) {
  const double f = flops_of(fn);
  if (f < 0) return nullptr;
  if (depth++ == 0) {
    std::lock_guard<std::mutex> lock(mutex);
    total += f;
    if (std::getenv("VTLA_TRACE_FLOPS")) {
      std::cerr << fn.name() << " " << f;
      for (const auto& v : fn.inputs()) if (v.isTensor()) std::cerr << " " << v.toTensor().sizes();
      std::cerr << "\n";
    }
  }
  return std::make_unique<Counted>();
}

void on_end(const at::RecordFunction&, at::ObserverContext* ctx) {
  if (ctx) --depth;
}

// The matmul-class FLOPs `run` dispatches (every thread: a global callback).
template <class F>
double count(F&& run) {
  {
    std::lock_guard<std::mutex> lock(mutex);
    total = 0;
  }
  at::CallbackHandle handle = at::addGlobalCallback(
      at::RecordFunctionCallback(on_start, on_end).needsInputs(true).scopes({at::RecordScope::FUNCTION}));
  try {
    run();
  } catch (...) {
    at::removeCallback(handle);
    throw;
  }
  at::removeCallback(handle);
  std::lock_guard<std::mutex> lock(mutex);
  return total;
}

}  // namespace measured

const FlopCount& module(const FlopReport& r, const std::string& name) {
  for (const auto& m : r.modules)
    if (m.module == name) return m;
  throw Error("test", "no module " + name);
}

}  // namespace

// 1. A small composition counted by hand.
TEST(Flops, HandCountOfASmallComposition) {
  const std::string src = VTLA_SOURCE_DIR;
  const ConfigNode cfg = parse_yaml(R"(
name: flops_hand
policy:
  encoders:
    - {type: encoder.vit, flavour: clip, inputs: [images/base], image_size: 32, patch_size: 8, width: 16, depth: 1,
       heads: 2, mlp_dim: 32, projection: 24}
    - {type: encoder.text, tokenizer: )" + src + R"(/configs/tokenizers/tiny.model, vocab_size: 512, width: 24,
       max_length: 8}
  fusion: {type: fusion.prefix_transformer, width: 24, depth: 2, mlp_dim: 48, heads: 2, kv_heads: 1, head_dim: 8}
  action_head: {type: action_head.flow_matching, horizon: 4, action_dim: 3, state_dim: 5, width: 16, depth: 2,
                mlp_dim: 32, heads: 2, kv_heads: 1, head_dim: 8, steps: 3}
  end_effector: {type: end_effector.parallel_gripper, urdf: )" + src + R"(/configs/robots/ur5_gripper.urdf, state: eef}
)");
  const FlopReport r = analytic_flops(compose_meta(cfg));
  std::cout << format_flops(r);

  // ViT (clip: class token, no patch bias): 32/8 = 4x4 = 16 patches + cls = 17 tokens, D 16, mlp 32.
  //   patch embed   2 * 16 patches * 16 out * (3 * 8 * 8)      =  98,304
  //   q, k, v, proj 4 * 2 * 17 * 16 * 16                        =  34,816
  //   QK^T + AV     2 * 2 * 17 * 17 * 16                        =  18,496
  //   fc1 + fc2     2 * 2 * 17 * 16 * 32                        =  34,816   (one block: 88,128)
  //   projection    2 * 17 * 16 * 24                            =  13,056
  const double vit = 98304 + 34816 + 18496 + 34816 + 13056;  // 199,488
  // Text: 8 tokens, an embedding lookup: 0. Prefix N = 17 + 8 = 25.
  // Backbone W 24, 2 layers, mlp 48, 2 heads x 8 (q width 16), 1 kv head (kv width 8).
  //   layer 0: q 2*25*24*16 = 19,200; k + v 2*2*25*24*8 = 19,200; QK^T + AV 2*2*2*25*25*8 = 40,000;
  //            o 2*25*16*24 = 19,200; gate + up + down 3*2*25*24*48 = 172,800           -> 270,400
  //   layer 1 (last): k + v only                                                        ->  19,200
  const double backbone = 270400 + 19200;  // 289,600
  // Expert W 16, 2 layers, mlp 32, 2 heads x 8, 1 kv head; H 4 actions of 3, state 5: S = 5 suffix
  // tokens attending to 25 + 5 = 30 keys; 3 steps.
  //   state_proj once          2*5*16                 =    160
  //   per step: action_in_proj 2*4*3*16 = 384; time MLP in 2*4*32*16 = 4,096, out 2*4*16*16 = 2,048;
  //     per layer: q 2*5*16*16 = 2,560; k + v 2*2*5*16*8 = 2,560; QK^T + AV 2*2*2*5*30*8 = 9,600;
  //                o 2*5*16*16 = 2,560; MLP 3*2*5*16*32 = 15,360                          -> 32,640
  //     action_out_proj 2*4*16*3 = 384;  step = 384 + 4,096 + 2,048 + 2*32,640 + 384  = 72,192
  const double expert = 160 + 3 * 72192;  // 216,736
  EXPECT_EQ(module(r, "policy.encoders.0").flops, vit);
  EXPECT_EQ(module(r, "policy.encoders.0").tokens, 17);
  EXPECT_EQ(module(r, "policy.encoders.1").flops, 0);
  EXPECT_EQ(module(r, "policy.encoders.1").tokens, 8);
  EXPECT_EQ(r.prefix_tokens, 25);
  EXPECT_EQ(module(r, "policy.fusion").flops, backbone);
  EXPECT_EQ(module(r, "policy.action_head").flops, expert);
  EXPECT_EQ(module(r, "policy.action_head").tokens, 5);
  EXPECT_EQ(r.steps, 3);
  EXPECT_EQ(r.total, 705824);
  EXPECT_TRUE(r.unmodelled.empty());

  // Other step counts scale the expert's per-step work only; without the cache the prefix pass
  // and the state token are redone at every step.
  EXPECT_EQ(analytic_flops(compose_meta(cfg), 5).total, vit + backbone + 160 + 5 * 72192);
  const FlopReport nc = analytic_flops(compose_meta(cfg), 0, /*use_cache=*/false);
  EXPECT_EQ(nc.total, vit + 3 * backbone + 3 * 160 + 3 * 72192);
  EXPECT_EQ(module(nc, "policy.fusion").passes, 3);
}

// 2. The analytic count against what a real tiny act() dispatches.
TEST(Flops, MatchesTheMatmulsOfARealAct) {
  // pi0 family (ViT, dual ViT with tac sensor tokens, text, prefix transformer, flow expert), the
  // DP family (ResNet, state, concat, diffusion UNet) and DP's encoders with the regression MLP.
  struct Case {
    std::string name;
    std::vector<std::string> overrides;
  };
  const std::vector<Case> cases = {
      {"omnivtla", {}}, {"vla_pi0", {}}, {"dp", {}}, {"vta", {}},
      {"dp", {"policy.action_head={type: action_head.regression, horizon: 16, action_dim: 10, cond_dim: 148}"}}};
  for (const Case& v : cases) {
    for (const bool cache : {true, false}) {
      const std::string name = v.name + (v.overrides.empty() ? "" : " + regression");
      SCOPED_TRACE(name + (cache ? " (KV cache)" : " (no cache, 4 steps)"));
      PolicyOptions po;
      po.random_init = true;
      po.overrides = v.overrides;
      Policy p = Policy::from_config(variant(v.name), test::registry(), po);
      p.train(false);
      const Observation obs = p.example_observation(1, 3);
      ActOptions ao;
      ao.use_cache = cache;
      ao.steps = cache ? 0 : 4;  // the head's default, and a given step count
      ao.solve_ik = false;
      const double seen = measured::count([&] { p.act(obs, {}, ao); });
      const FlopReport r = analytic_flops(p.composition(), ao.steps, cache);
      std::cout << name << (cache ? "" : " (no cache, 4 steps)") << ": measured " << seen << ", analytic " << r.total
                << " FLOP (gap " << (seen - r.total) / r.total * 100 << "%)\n";
      ASSERT_GT(seen, 0) << "the RecordFunction callback saw no matmul";
      // The model mirrors the plugins op for op, so the counts agree exactly in practice; 2% is
      // the stated tolerance, not an expected gap.
      EXPECT_NEAR(seen, r.total, 0.02 * r.total);
      EXPECT_TRUE(r.unmodelled.empty());
    }
  }
}

// 3. The paper-scale pi0: 2 SigLIP So400m/14 images, Gemma-2B over 560 prefix tokens, 10 steps
// of the 300M expert over 51 suffix tokens.
TEST(Flops, PaperScalePi0) {
  const Composition c = compose_meta(load_variant(variant("vla_pi0"), "paper"));
  const FlopReport r = analytic_flops(c);
  std::cout << format_flops(r);

  // SigLIP So400m/14 at 224 px: 16 x 16 = 256 tokens (no class token), D 1152, mlp 4304, 27 blocks.
  const double T = 256, D = 1152, M = 4304;
  const double patch = 2 * T * D * (3 * 14 * 14);                                  //   0.35 G
  const double block = 4 * 2 * T * D * D + 2 * 2 * T * T * D + 2 * 2 * T * D * M;  //   8.10 G
  const double proj = 2 * T * D * 2048;                                            //   1.21 G
  const double vision = 2 * (patch + 27 * block + proj);                           // 440.35 G
  // Gemma-2B: W 2048, mlp 16384, 8 heads x 256, 1 kv head; N = 2 x 256 + 48 prompt tokens = 560.
  const double N = 560, W = 2048, Q = 8 * 256, KV = 256, MG = 16384;
  const double kv = 2 * 2 * N * W * KV;
  const double full_layer =
      kv + 2 * N * W * Q + 2 * 2 * 8 * N * N * 256 + 2 * N * Q * W + 3 * 2 * N * W * MG;  // 125.91 G
  const double backbone = 17 * full_layer + kv;                                    // 2141.16 G (last layer: K/V only)
  // Expert: W 1024, mlp 4096, 8 heads x 256, 1 kv head; S = 50 actions + 1 state = 51 tokens seeing
  // 560 + 51 keys; actions and state 32-D.
  const double S = 51, H = 50, WE = 1024, ME = 4096;
  const double expert_layer = 2 * S * WE * Q + 2 * 2 * S * WE * KV + 2 * 2 * 8 * S * (N + S) * 256 + 2 * S * Q * WE +
                              3 * 2 * S * WE * ME;                                 //   2.02 G
  const double step = 2 * H * 32 * WE + 2 * H * 2 * WE * WE + 2 * H * WE * WE + 18 * expert_layer + 2 * H * WE * 32;
  const double expert = 2 * 32 * WE + 10 * step;                                   // 366.82 G
  const double hand = vision + backbone + expert;                                  // 2.948 T
  EXPECT_NEAR(r.total, hand, 0.03 * hand);
  EXPECT_NEAR(r.total, 2.948e12, 0.001e12);
  EXPECT_EQ(r.prefix_tokens, 560);
  EXPECT_EQ(module(r, "policy.action_head").tokens, 51);
  EXPECT_EQ(r.steps, 10);
  EXPECT_NEAR(module(r, "policy.encoders.0").flops, vision, 1e-9 * vision);
  EXPECT_NEAR(module(r, "policy.fusion").flops, backbone, 1e-9 * backbone);
  EXPECT_NEAR(module(r, "policy.action_head").flops, expert, 1e-9 * expert);
  // The often-quoted ~3.07e12 counts all 18 backbone layers in full; fusion.prefix_transformer skips
  // the last layer's query, attention, o_proj and MLP (only its K/V reach the expert).
  EXPECT_NEAR(vision + 18 * full_layer + expert, 3.073e12, 0.001e12);
}

// 4. Blocks without a FLOP model are listed, never silently counted as 0; missing keys are errors.
TEST(Flops, UnmodelledTypesAreListed) {
  const Composition c = compose_meta(load_variant(variant("omnivtla")));
  ConfigNode cfg = c.checked_config();
  cfg.at("policy").at("encoders")[2].at("encoders")[1].set("type", ConfigNode::scalar("encoder.taxel_mlp"));
  cfg.at("policy").at("action_head").set("type", ConfigNode::scalar("action_head.custom"));
  const FlopReport r = analytic_flops(cfg);
  EXPECT_EQ(r.unmodelled, (std::vector<std::string>{"encoder.taxel_mlp", "action_head.custom"}));
  EXPECT_NE(module(r, "policy.encoders.2").detail.find("no FLOP model for encoder.taxel_mlp"), std::string::npos);
  EXPECT_EQ(module(r, "policy.action_head").flops, 0);
  EXPECT_NE(format_flops(r).find("lower bound: no FLOP model for encoder.taxel_mlp, action_head.custom"),
            std::string::npos);
  // The known blocks are still counted (the prefix is then a lower bound: 86 - 22 tac tokens).
  EXPECT_EQ(r.prefix_tokens, analytic_flops(c).prefix_tokens - 22);
  EXPECT_GT(module(r, "policy.fusion").flops, 0);

  ConfigNode broken = c.checked_config();
  broken.at("policy").at("fusion").erase("depth");
  try {
    analytic_flops(broken);
    ADD_FAILURE() << "no error for a fusion without depth";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("depth"), std::string::npos) << e.what();
  }
}
