#pragma once
// encoder.vit: one ViT (CLIP, SigLIP or AnyTouch-style tactile flavour) shared by every listed
// observation key; each key's token sequence is appended in list order (pi0 shares one SigLIP over
// its cameras). README.md documents the keys, the computation and the weight names.
#include <memory>
#include <string>
#include <vector>

#include "vit_config.hpp"
#include "vit_layers.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/plugin.hpp"

namespace vtla::vit {

class ViTEncoder : public Encoder {
 public:
  explicit ViTEncoder(const PluginArgs& args);

  std::vector<std::string> input_keys() const override { return cfg_.inputs; }
  int64_t output_width() const override { return cfg_.output_width(); }
  Tokens encode(const Observation& obs) override;
  // Accepts this plugin's names, HF CLIP / SigLIP vision names and torchvision ViT names
  // (vit_weights.cpp); errors name the checkpoint tensor.
  LoadReport load_weights(const TensorMap& tensors, bool strict = true) override;

  const VitConfig& config() const { return cfg_; }
  // [B,3,S,S] float images in [-1,1] -> [B, tokens_per_input, output_width]. With `keep` (int64
  // [B,K] patch indices), only those patch tokens enter the transformer (MAE's visible patches):
  // [B, prefix + K, output_width] for pooling tokens.
  // `sensor_rows` (int64 [B]) picks each sample's sensor-token row (flavour tac).
  torch::Tensor forward_images(const torch::Tensor& images, const torch::Tensor& keep = {},
                               const torch::Tensor& sensor_rows = {});

 private:
  torch::Tensor image_of(const Observation& obs, const std::string& key) const;
  // The `<key>#keep` patch indices of an observation (README.md, "Visible patches"), or undefined.
  torch::Tensor keep_of(const Observation& obs, const std::string& key, int64_t batch) const;
  // The `<key>#sensor` rows of an observation, or undefined.
  torch::Tensor sensor_rows_of(const Observation& obs, const std::string& key, int64_t batch) const;
  torch::Tensor sensor_prefix(int64_t batch, const torch::Tensor& rows) const;  // [B, tokens_per_sensor, D]

  VitConfig cfg_;
  std::string type_;
  torch::Tensor cls_token;      // [D]
  torch::Tensor pos_embed;      // [positions, D]
  torch::Tensor sensor_tokens;  // [1 + n_sensors, tokens_per_sensor, D]; row 0 = universal
  std::shared_ptr<nn::Conv2d> patch_embed;
  std::shared_ptr<nn::LayerNorm> pre_norm, post_norm;
  std::vector<std::shared_ptr<Block>> blocks;
  std::shared_ptr<MapHead> head;
  std::shared_ptr<nn::Linear> proj;
};

}  // namespace vtla::vit
