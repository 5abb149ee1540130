#pragma once
// The `policy.observation` block: which cameras (uint8 [B,S,S,3] or float [B,3,S,S]), which
// tactile groups (raw taxel forces [B,n,3] in newtons, rendered here into tactile images the
// encoders read), the default prompt. Internal to libvtla.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/config.hpp"
#include "vtla/core/types.hpp"
#include "vtla/policy.hpp"
#include "vtla/tactile.hpp"

namespace vtla::detail {

struct TactileGroup {
  std::string key;  // "tactile/gripper"
  std::string layout_path;
  tactile::TactileLayout layout;
  tactile::ImageOptions image;
};

class ObservationSpec {
 public:
  ObservationSpec() = default;
  // `block` is policy.observation (may be empty: then nothing is checked or rendered).
  static ObservationSpec from_config(const ConfigNode& block);

  // Keeps only the cameras and tactile groups some encoder reads (a variant without touch neither
  // asks for nor renders the tactile group its family declares).
  void restrict_to(const std::vector<std::string>& keys_read);

  const std::vector<std::string>& cameras() const { return cameras_; }
  const std::vector<TactileGroup>& tactile() const { return tactile_; }
  int64_t image_size() const { return image_size_; }
  const std::string& default_prompt() const { return prompt_; }

  // Checks every expected key is present with a batch-consistent shape and renders raw tactile
  // forces into float tactile images [B,3,S,S] in [-1,1]; images pass through unchanged.
  Observation prepare(const Observation& obs) const;
  std::vector<ObservationKey> keys(int64_t state_dim) const;
  // Random images and forces; state/prompt are filled by the Policy.
  Observation example(int64_t batch, uint64_t seed) const;

 private:
  std::vector<std::string> cameras_;
  int64_t image_size_ = 0;
  std::vector<TactileGroup> tactile_;
  std::string prompt_;
};

// Raw forces [B,n,3] -> tactile images [B,3,S,S] float in [-1,1] (the paper's recipe, per element).
torch::Tensor render_tactile(const TactileGroup& group, const torch::Tensor& forces);

}  // namespace vtla::detail
