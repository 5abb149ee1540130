#pragma once
// Analytic FLOP count of one act() of a composed policy, from its resolved config alone (no
// forward pass, no tensors: works on a meta-device composition). `vtla inspect` prints it.
//
// What is counted (batch 1, one act(): predict() with the head's sampling loop):
//   - matmul-class work only, a multiply-add = 2 FLOPs: linear layers (2 * tokens * in * out),
//     attention scores Q K^T and the weighted sum A V (2 * heads * queries * keys * head_dim each),
//     convolutions and the ViT patch embedding (2 * outputs * in_channels/groups * kernel area;
//     a transposed conv 2 * inputs * out_channels * kernel);
//   - not counted: element-wise ops, norms, softmax, activations, RoPE, the time/step sinusoids,
//     embedding lookups, masking, the end-effector's decoding (IK runs in Eigen).
// Every token a block computes is counted, padding and masked tokens included (the prompt always
// has max_length tokens). Per block type, exactly as the plugins implement it:
//   encoder.vit     per input: patch embedding, `depth` blocks over (S/P)^2 patches + class token +
//                   tac sensor tokens (q, k, v, proj, attention, fc1, fc2), the MAP head when
//                   pooling is map, the projection over the pooled tokens (tokens | 1);
//   encoder.text    0 (embedding lookup x sqrt(width)), max_length tokens;
//   encoder.state   Linear(state_dim, width), 1 token;
//   encoder.dual    the sum of its child encoders, their tokens concatenated;
//   encoder.resnet  per input: ResNet-18 trunk convs (+ 1x1 downsamples), spatial-softmax 1x1 conv,
//                   Linear(2K, out_width), 1 token;
//   fusion.prefix_transformer  one prefix pass over N = the encoders' tokens: depth - 1 Gemma layers
//                   (q, k, v, o, attention N x N, GeGLU gate/up/down), the last layer K/V only (no
//                   prefix output is read);
//   fusion.concat   0;
//   action_head.flow_matching  state_proj once (per step without the cache); per Euler step:
//                   action_in_proj, the action-time MLP (2W->W, W->W) over H tokens, `depth` Gemma
//                   layers over the S = H (+1 state) suffix tokens attending to N + S keys (the
//                   prefix K/V cache plus the suffix itself), action_out_proj over H tokens;
//   action_head.diffusion  per DDIM step one ConditionalUnet1D forward (step-embedding MLP, FiLM
//                   linears, Conv1d / ConvTranspose1d at each level's length);
//   action_head.regression  its MLP once.
// With the KV cache (use_cache, act()'s default) the encoders and the fusion run once and the head
// `steps` times; without it (ActOptions::use_cache = false) the fusion runs once per step (the
// encoders still once), as Policy::predict does. Any other block type is listed in `unmodelled`
// and contributes 0 (the total is then a lower bound; its tokens are unknown, so the prefix
// length is a lower bound too).
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla {

class Composition;
class ConfigNode;

struct VTLA_API FlopCount {
  std::string module;   // config path: "policy.encoders.0", "policy.fusion", "policy.action_head"
  std::string type;     // dotted plugin type
  double flops = 0;     // over one act(), all passes
  int64_t tokens = 0;   // encoder: tokens it adds to the prefix; fusion: the prefix length N;
                        // flow head: the suffix length S; diffusion head: the horizon
  int64_t passes = 1;   // times the block runs per act() (head: steps; fusion without the cache: steps)
  std::string detail;   // one line: the shapes behind the count
};

struct VTLA_API FlopReport {
  std::vector<FlopCount> modules;  // encoders in order, then fusion, then action head
  double total = 0;
  int steps = 0;                   // head steps counted (the head's default when asked for 0); 1 for one-shot heads
  bool use_cache = true;
  int64_t prefix_tokens = 0;       // sum of the encoders' tokens
  std::vector<std::string> unmodelled;  // block types without a FLOP model (each once, in order met)
};

// steps <= 0: the head's configured default (flow `steps`, diffusion `sample_steps`).
VTLA_API FlopReport analytic_flops(const Composition& composition, int steps = 0, bool use_cache = true);
// The same from a checked config (Composition::checked_config(): presets expanded, defaults
// filled); a key a model needs that is missing is an Error naming it.
VTLA_API FlopReport analytic_flops(const ConfigNode& checked_config, int steps = 0, bool use_cache = true);

// "3.07 TFLOP", "440.35 GFLOP", "12.3 MFLOP", "0 FLOP".
VTLA_API std::string human_flops(double flops);
// The summary line and one line per module, as `vtla inspect` prints them.
VTLA_API std::string format_flops(const FlopReport& report);
// {"total", "steps", "use_cache", "prefix_tokens", "unmodelled":[...], "modules":[{module, type,
// flops, tokens, passes, detail}]} as JSON text.
VTLA_API std::string flops_json(const FlopReport& report);

}  // namespace vtla
