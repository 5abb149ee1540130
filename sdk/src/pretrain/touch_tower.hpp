#pragma once
// The tactile tower as the tactile stages drive it: an encoder.vit (flavour tac) built from a
// config block, fed float images directly with the visible patches (`<key>#keep`) and per-sample
// sensor-token rows (`<key>#sensor`) its README describes. Internal to libvtla.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/build_options.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/pretrain/mae.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::pretrain {

struct TouchSet;

class TouchTower {
 public:
  TouchTower(PluginRegistry& registry, const ConfigNode& block, const BuildOptions& build, const std::string& config_file);
  // Starts from a pretrained tower (vtla/policy/pretrained_weights.hpp: adapters may be fresh).
  void load(const std::string& file);
  std::shared_ptr<Encoder> encoder() const { return encoder_; }
  int64_t width() const { return width_; }
  int64_t image_size() const { return image_size_; }
  int64_t patch() const { return patch_; }
  int64_t grid() const { return image_size_ / patch_; }
  int64_t patches() const { return grid() * grid(); }
  // The MAE decoder for this tower: `pretrain.decoder`'s width, depth and heads.
  MaeDecoderConfig decoder_config(const ConfigNode& decoder) const;
  // images float [B,3,S,S] in [-1,1]; keep [B,K] or undefined (all patches); rows [B] or undefined.
  torch::Tensor encode(const torch::Tensor& images, const torch::Tensor& keep, const torch::Tensor& rows) const;
  // Each frame's sensor row (1 + its index in the block's `sensors`, 0 = universal for a sensor
  // the table has no row for), replaced by 0 with probability `universal` (drawn from `seed`).
  torch::Tensor sensor_rows(const TouchSet& set, const std::vector<int64_t>& idx, double universal, uint64_t seed) const;

 private:
  std::shared_ptr<Encoder> encoder_;
  std::string key_;
  int64_t width_ = 0, image_size_ = 0, patch_ = 0;
  std::vector<std::string> sensors_;
};

}  // namespace vtla::pretrain
