#pragma once
// The `policy.observation` block: which cameras (uint8 [B,S,S,3] or float [B,3,S,S]), which
// tactile groups (raw taxel forces [B,n,3] in newtons, handed to each encoder in the form it reads:
// rendered here into tactile images, or checked and passed on as forces), the default prompt, and
// the observation history (how many consecutive steps one sample holds; Diffusion Policy: 2).
// Internal to libvtla.
#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/config.hpp"
#include "vtla/core/types.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::detail {

struct TactileGroup {
  std::string key;  // "tactile/gripper"
  std::string layout_path;
  tactile::TactileLayout layout;
  tactile::ImageOptions image;
  bool as_image = true;    // some encoder reads the rendered tactile image
  bool as_forces = false;  // some encoder reads the raw forces
};

// One observation key an encoder reads; `form` matters for tactile keys only.
struct KeyRead {
  std::string key;
  TactileForm form = TactileForm::Image;
};

// A checked observation holding each tactile group in every form some encoder reads.
struct PreparedObservation {
  // Cameras, state, prompt; tactile[key] is the image of a group some encoder reads as an image,
  // otherwise its checked forces.
  Observation obs;
  std::map<std::string, torch::Tensor> forces;  // checked raw forces [B,n,3] float32 of groups read as forces
  // What one encoder sees: obs with each of `forces_keys` holding its raw forces.
  Observation view(const std::vector<std::string>& forces_keys) const;
};

class ObservationSpec {
 public:
  ObservationSpec() = default;
  // `block` is policy.observation (may be empty: then nothing is checked or rendered).
  static ObservationSpec from_config(const ConfigNode& block);

  // Keeps only the cameras and tactile groups some encoder reads (a variant without touch neither
  // asks for nor renders the tactile group its family declares) and notes in which forms each
  // group is read (a group only raw-force encoders read is never rendered).
  void restrict_to(const std::vector<KeyRead>& reads);
  const TactileGroup* find_tactile(const std::string& key) const;
  const ConfigNode& tactile_block() const { return tactile_block_; }  // policy.observation.tactile, for errors

  const std::vector<std::string>& cameras() const { return cameras_; }
  const std::vector<TactileGroup>& tactile() const { return tactile_; }
  int64_t image_size() const { return image_size_; }
  const std::string& default_prompt() const { return prompt_; }
  int64_t history() const { return history_; }

  // Checks every expected key is present with a batch-consistent shape; a group read as forces
  // must be finite forces [B,n,3] (n = its layout's taxels); for a group read as an image, raw
  // forces are rendered into float tactile images [B,3,S,S] in [-1,1] (a 4-D image passes through).
  PreparedObservation prepare(const Observation& obs) const;
  std::vector<ObservationKey> keys(int64_t state_dim) const;
  // Random images and forces; state/prompt are filled by the Policy.
  Observation example(int64_t batch, uint64_t seed) const;

 private:
  std::vector<std::string> cameras_;
  int64_t image_size_ = 0;
  std::vector<TactileGroup> tactile_;
  ConfigNode tactile_block_;
  std::string prompt_;
  int64_t history_ = 1;
};

// Raw forces [B,n,3] -> tactile images [B,3,S,S] float in [-1,1] (the paper's recipe, per element).
torch::Tensor render_tactile(const TactileGroup& group, const torch::Tensor& forces);
// Error unless `forces` is [B,n,3] with n the group layout's taxel count and every entry finite.
void check_forces(const TactileGroup& group, const torch::Tensor& forces);

}  // namespace vtla::detail
