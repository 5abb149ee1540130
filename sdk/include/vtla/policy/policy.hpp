#pragma once
// Policy: a composed variant (encoders -> fusion -> action head -> end-effector) plus what turns
// robot data into model inputs and back: the observation spec (cameras, tactile groups handed to
// each encoder as raw forces or rendered tactile images, as it declares; prompt, state), z-score normalisation of state and actions, padding to the
// head's action/state width (pi0 pads to 32), and decoding of a chunk into robot commands.
//
//   PluginRegistry reg; reg.load_default();
//   Policy p = Policy::from_config("configs/variants/omnivtla.yaml", reg, {.random_init = true});
//   Observation obs = p.example_observation(1, /*seed=*/0);
//   ActionChunk chunk = p.act(obs);             // [1,H,10] normalised + decoded commands
//   p.save("ckpt/");                            // config.yaml, weights.safetensors, norm_stats.safetensors
//   Policy q = Policy::load("ckpt/", reg);
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <torch/types.h>

#include "vtla/policy/composition.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/robot_types.hpp"
#include "vtla/core/tensor_map.hpp"
#include "vtla/core/types.hpp"
#include "vtla/export.hpp"
#include "vtla/data/norm_stats.hpp"

namespace vtla {

class PluginRegistry;
namespace tactile {
struct TactileLayout;
}

struct VTLA_API PolicyOptions {
  std::string scale;                    // "" = the scale the variant file names; else tiny|paper|...
  std::vector<std::string> overrides;   // --set a.b=v, applied after the scale
  bool random_init = false;             // fresh weights instead of the blocks' `init:` sources
  bool meta = false;                    // build on `meta`: inspection only (act/loss refuse)
  std::string weights_dir;              // where named init sources live (see weight_sources.hpp)
};

// Wall-clock time of one stage of predict()/act(), in milliseconds: "prepare" (key checks, tactile
// rendering, state normalisation), "encoder.N <type>", "fusion <type>" (for a prefix transformer:
// the prefix pass that fills the KV cache), "action_head <type>" (all flow/diffusion steps) and, for act(),
// "decode" (the end-effector, IK included).
struct VTLA_API StageTime {
  std::string stage;
  double ms = 0;
};

struct VTLA_API ActOptions {
  int steps = 0;          // flow/diffusion steps; 0 = the head's default
  bool use_cache = true;  // false: the fusion is recomputed before every step (benchmarks, tests)
  uint64_t seed = 0;      // noise seed
  // false: act() decodes without IK (EndEffector::decode_poses): the commands hold the tool poses,
  // effector joints and clamp flags, arm_q stays empty. For callers that want actions or poses only.
  bool solve_ik = true;
  // When set, one StageTime per stage is appended, in order, each call (profiling: `vtla act
  // --profile`, bench_policy). Timing adds a clock read per stage and changes no result.
  std::vector<StageTime>* timings = nullptr;
};

// One camera, tactile group or the state, as the policy expects it.
struct VTLA_API ObservationKey {
  std::string key;                 // "images/base", "tactile/gripper", "state"
  // One step, without the batch dim (nor the history dim, see Policy::history()): [H,W,3] uint8,
  // [n_taxels,3] N, [S]. Tactile groups are always fed as raw forces, whatever form the encoders
  // read them in (the doc says which).
  std::vector<int64_t> shape;
  std::string dtype;               // "uint8" | "float32"
  std::string doc;
};

class VTLA_API Policy {
 public:
  // Loads the variant (scale swap, overrides), expands presets and composes it. Unless
  // random_init, every block's `init:` source is loaded (an Error naming the missing file and the
  // command that produces it when it does not exist yet).
  static Policy from_config(const std::string& path, PluginRegistry& registry, const PolicyOptions& options = {});
  static Policy from_node(const ConfigNode& config, PluginRegistry& registry, const PolicyOptions& options = {});
  // A directory written by save(): config.yaml + weights.safetensors (+ norm_stats.safetensors).
  static Policy load(const std::string& dir, PluginRegistry& registry);

  Policy(Policy&&) noexcept;
  Policy& operator=(Policy&&) noexcept;
  ~Policy();

  // Writes dir atomically: a sibling temp directory, then a rename (an existing dir is replaced
  // only once everything is written).
  void save(const std::string& dir) const;

  // Observation steps per sample (policy.observation.history; Diffusion Policy: 2). Above 1, every
  // camera, tactile and state tensor of an observation carries them after the batch dim,
  // [B,T,...], oldest first (stack_history() builds that from T single-step observations); the
  // encoders see each step, the fusion all of them, the head the newest step's state.
  int64_t history() const;

  // One chunk for a (batched) observation: normalised actions [B,H,A] and, decoded through the
  // end-effector from `current` (one RobotState per batch element; empty = the URDF's zero pose),
  // the commands. IK chains from `current`: step h is seeded with step h-1's solution, so the
  // chunk's joint targets stay on one IK branch and are meant to be executed from that state.
  ActionChunk act(const Observation& obs, const std::vector<RobotState>& current = {}, const ActOptions& options = {});
  // The normalised chunk alone [B,H,A] (A = the end-effector's action dim).
  torch::Tensor predict(const Observation& obs, const ActOptions& options = {});
  // A normalised chunk [B,H,A] in the robot's units: the inverse of the action z-score (the
  // identity without norm stats), float64. What act() decodes and `vtla serve` replies.
  torch::Tensor raw_actions(const torch::Tensor& normalised) const;
  // The observation as the encoders see it: keys checked, the state z-scored (not padded), each
  // tactile group in the form the encoders read it: raw forces rendered into float tactile images
  // [B,3,S,S] in [-1,1], or, for a group only raw-force encoders read, the checked forces [B,n,3].
  Observation prepare(const Observation& obs) const;
  // What encoder `encoder` (its index in policy.encoders) sees: as above, with the tactile groups
  // it reads as forces holding the raw forces (one group may reach two encoders in two forms).
  Observation prepare(const Observation& obs, size_t encoder) const;
  // Training loss on raw (unnormalised) actions [B,H,A].
  torch::Tensor loss(const Observation& obs, const torch::Tensor& actions, torch::Generator& rng);

  // What act() reads, in order; and a valid random observation with those keys (images uint8,
  // forces in newtons within the sensor range, a prompt, the state of a random reachable pose).
  // `robot_states`, when given, receives the RobotState each element's `state` was encoded from.
  std::vector<ObservationKey> observation_keys() const;
  Observation example_observation(int64_t batch, uint64_t seed, std::vector<RobotState>* robot_states = nullptr) const;

  void set_norm_stats(const NormStats& stats);  // checks dims against state/action dims
  const std::optional<NormStats>& norm_stats() const;

  const Composition& composition() const;
  const ConfigNode& config() const;  // resolved, presets expanded (what save() writes)
  int64_t action_dim() const;        // the end-effector's
  int64_t state_dim() const;
  int64_t horizon() const;

  // Every module's tensors under "encoders.N.", "fusion.", "action_head." prefixes.
  TensorMap state_dict() const;
  void load_state_dict(const TensorMap& tensors, bool strict = true);
  std::vector<torch::Tensor> parameters(bool trainable_only = true) const;
  // The same with their state-dict names ("encoders.0.blocks.0.attn.q.weight"), in that order.
  std::vector<std::pair<std::string, torch::Tensor>> named_parameters(bool trainable_only = true) const;
  void train(bool on = true);

  struct Impl;

 private:
  explicit Policy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// T single-step observations (oldest first, each [B,...]) -> one observation of [B,T,...] tensors,
// the prompts of the newest. Every step must hold the same keys and shapes.
VTLA_API Observation stack_history(const std::vector<Observation>& steps);

// Loads a variant file for a scale with overrides and expands its presets: what from_config
// composes and `vtla config resolve --scale` prints.
VTLA_API ConfigNode load_variant(const std::string& path, const std::string& scale = "",
                                 const std::vector<std::string>& overrides = {});

}  // namespace vtla
