#pragma once
// The data that flows between plugins (docs/architecture.md, "Layers and data flow"). Tensors are
// torch::Tensor so gradients flow across plugin boundaries during end-to-end training; geometry
// (end-effector commands) is Eigen.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/export.hpp"
#include "vtla/core/robot_types.hpp"

namespace vtla {

// One (batched) observation, keyed by observation name:
//   images["images/base"], images["images/wrist"]: uint8 [B,H,W,3] or float [B,3,H,W] in [-1,1]
//   tactile["tactile/<group>"]: raw taxel forces [B,n_taxels,3] in newtons, or tactile images
//     [B,3,S,S] in [-1,1]; an encoder sees the form its tactile_form(key) names (TactileForm)
//   state: [B,S] proprioception;  prompt: one string per batch element.
struct VTLA_CORE_API Observation {
  std::map<std::string, torch::Tensor> images;
  std::map<std::string, torch::Tensor> tactile;
  std::map<std::string, torch::Tensor> image_masks;  // optional [B] bool per image key
  torch::Tensor state;
  std::vector<std::string> prompt;

  int64_t batch_size() const;  // from the first tensor present; throws if inconsistent
  // Looks up any key ("images/base", "tactile/gripper", "state"); throws Error listing the keys.
  const torch::Tensor& tensor(const std::string& key) const;
  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;
};

// How an encoder reads a tactile group `tactile/<group>`. Users always feed raw forces; the Policy
// hands each encoder the form it names:
//   Image:  the tactile image [B,3,S,S] float in [-1,1], rendered through the group's sensor layout
//           (the paper's recipe, docs/tactile.md);
//   Forces: the raw taxel forces [B,n,3] in newtons, pads in the layout's order, checked (shape,
//           finite) but otherwise untouched.
enum class TactileForm { Image, Forces };
inline const char* tactile_form_name(TactileForm f) { return f == TactileForm::Forces ? "forces" : "image"; }

// A group of tokens produced by one encoder. `ar` are pi0's causal-block marks: a key k is visible
// to query q iff cumsum(ar)[k] <= cumsum(ar)[q] (and both are valid).
struct VTLA_CORE_API Tokens {
  torch::Tensor x;      // [B,N,D]
  torch::Tensor valid;  // [B,N] bool
  torch::Tensor ar;     // [N] int (0/1)
  std::string source;   // which encoder/key made them, for inspection and errors

  int64_t batch() const { return x.size(0); }
  int64_t length() const { return x.size(1); }
  int64_t width() const { return x.size(2); }
  // Throws Error naming `source` and the shapes when x/valid/ar disagree.
  void check() const;
};

// What a Fusion hands an ActionHead. Prefix-transformer fusions fill the KV cache; DP-style fusions
// fill `global`. Extra named tensors let new fusions pass what their heads need.
struct VTLA_CORE_API Context {
  // Per-layer prefix key/value cache (RoPE already applied): [B, kv_heads, N, head_dim].
  std::vector<torch::Tensor> keys;
  std::vector<torch::Tensor> values;
  torch::Tensor prefix_valid;  // [B,N] bool
  torch::Tensor prefix_ar;     // [N]
  torch::Tensor global;        // [B,C] pooled conditioning (DP)
  // Conventions heads honour: "noise" [B,H,A] replaces the sampled noise in sample()/loss(), "time"
  // [B] replaces the sampled flow/diffusion time in loss() (parity tests, reproducible benchmarks).
  std::map<std::string, torch::Tensor> extra;
  // Set by the Policy for the "no KV cache" path (benchmarks, the cache-equivalence test): heads
  // that sample iteratively call it before every step and use the fresh Context instead of
  // reusing this one. Unset in normal use.
  std::function<Context()> recompute;
};

// A chunk of actions: normalised actions [B,H,A] and their decoding into robot commands
// (commands[b][h]) by the end-effector: tool poses, effector joints and, unless IK was skipped
// (ActOptions::solve_ik, or an effector configured without IK), the IK joint targets arm_q.
struct VTLA_CORE_API ActionChunk {
  torch::Tensor actions;                          // [B,H,A], normalised
  std::vector<std::vector<EffectorCommand>> commands;  // [B][H]

  int64_t batch() const { return actions.defined() ? actions.size(0) : 0; }
  int64_t horizon() const { return actions.defined() ? actions.size(1) : 0; }
  int64_t dim() const { return actions.defined() ? actions.size(2) : 0; }
};

// Shape of a tensor as a vector (for error messages without torch formatting).
VTLA_CORE_API std::vector<int64_t> shape_of(const torch::Tensor& t);

}  // namespace vtla
