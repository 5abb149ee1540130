#pragma once
// A random-access training view of an episode file (episodes.hpp), as diffusion_policy's
// SequenceSampler and lerobot's delta timestamps build it. A sample is an (episode, t) pair for
// every t in [0, T) of every episode; it holds
//   - an observation history of n_obs_steps frames t-n_obs_steps+1 .. t; indices before the start
//     of the episode repeat frame 0 and are flagged in obs_is_pad,
//   - an action chunk of `horizon` steps t .. t+horizon-1; indices past the end repeat the last
//     action and are flagged in action_is_pad (a loss should mask them out). With an effector the
//     chunk is re-based into its decoding frame (the padded steps then hold the last target).
// The file is read once at construction and kept in memory (images too, unless load_images is
// false); get()/get_batch() then copy out of memory and are safe to call from several threads.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vtla/core/end_effector.hpp"
#include "vtla/data/arrays.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/export.hpp"
#include "vtla/data/norm_stats.hpp"

namespace vtla {

struct VTLA_API EpisodeDatasetOptions {
  int64_t n_obs_steps = 1;      // >= 1
  int64_t horizon = 16;         // >= 1
  bool load_images = true;
  std::vector<std::string> demos;  // restrict to these demos (e.g. a split); empty = all
  // When set, every action chunk is re-based into the frame this effector decodes it in
  // (chunk_frames.hpp: relative_to chunk_start / previous), from the recorded joints obs/robot_q,
  // which every demo must then hold (an Error naming the demo otherwise). Unset: chunks are the
  // recorded actions as they are (right for absolute actions only).
  std::shared_ptr<const EndEffector> effector;
};

// One sample; leading axes are n_obs_steps (observations) or horizon (actions).
struct VTLA_API EpisodeSample {
  int64_t episode = 0;  // index into EpisodeDataset::demos()
  int64_t t = 0;
  ByteArray base_rgb;                         // [n_obs, H, W, 3] (empty when not loaded/absent)
  ByteArray wrist_rgb;                        // [n_obs, H, W, 3]
  std::map<std::string, FloatArray> tactile;  // [n_obs, n_taxels, 3]
  FloatArray state;                           // [n_obs, S]
  std::vector<uint8_t> obs_is_pad;            // [n_obs], 1 = repeated first frame
  FloatArray actions;                         // [horizon, A]
  std::vector<uint8_t> action_is_pad;         // [horizon], 1 = repeated last action
  std::string prompt;
};

// Samples stacked along a new leading batch axis B.
struct VTLA_API EpisodeBatch {
  std::vector<size_t> indices;
  ByteArray base_rgb;                         // [B, n_obs, H, W, 3]
  ByteArray wrist_rgb;                        // [B, n_obs, H, W, 3]
  std::map<std::string, FloatArray> tactile;  // [B, n_obs, n_taxels, 3]
  FloatArray state;                           // [B, n_obs, S]
  ByteArray obs_is_pad;                       // [B, n_obs]
  FloatArray actions;                         // [B, horizon, A]
  ByteArray action_is_pad;                    // [B, horizon]
  std::vector<std::string> prompts;           // [B]
};

class VTLA_API EpisodeDataset {
 public:
  // Loads `path`. Episodes must agree on state/action dims, image sizes and tactile groups
  // (an Error names the first demo that differs).
  EpisodeDataset(const std::string& path, EpisodeDatasetOptions options = {});

  size_t size() const noexcept { return index_.size(); }
  std::pair<int64_t, int64_t> locate(size_t i) const;  // (episode, t); Error when out of range
  const std::vector<std::string>& demos() const noexcept { return names_; }
  const Episode& episode(size_t e) const { return episodes_.at(e); }
  const EpisodeDatasetOptions& options() const noexcept { return options_; }

  EpisodeSample get(size_t i) const;
  EpisodeBatch get_batch(const std::vector<size_t>& indices) const;  // an Error when empty

  // Statistics of state over every time step of the loaded episodes, and of the actions a policy
  // is trained on: the recorded actions, or, with an effector, every non-padded step of every
  // re-based chunk (a chunk_start step k holds k steps of motion, so its range is wider).
  NormStats compute_stats() const;

 private:
  void check_rebase(const Episode& ep, const std::string& name) const;
  void rebase(const Episode& ep, const std::vector<int64_t>& steps, FloatArray& actions) const;

  std::string path_;
  EpisodeDatasetOptions options_;
  bool rebase_ = false;
  std::vector<std::string> names_;
  std::vector<Episode> episodes_;
  std::vector<std::pair<int64_t, int64_t>> index_;
};

}  // namespace vtla
