#pragma once
// The resolved settings of one encoder.vit: the YAML block with the flavour's defaults applied to
// every override left unset (see README.md for the keys).
#include <cstdint>
#include <string>
#include <vector>

namespace vtla {
class ConfigNode;
}

namespace vtla::vit {

struct VitConfig {
  std::string flavour;              // clip | siglip | tac
  std::vector<std::string> inputs;  // observation keys, all encoded by the same weights
  int64_t image_size = 224, patch_size = 14, channels = 3;
  int64_t width = 768, depth = 12, heads = 12, mlp_dim = 3072;
  std::string activation;  // quick_gelu | gelu | gelu_tanh
  bool pre_norm = true;
  bool class_token = true;
  bool patch_bias = false;
  double layer_norm_eps = 1e-5;
  std::string pooling = "tokens";  // tokens | cls | mean | map
  int64_t projection = 0;          // 0 = no projection
  bool projection_bias = false;
  bool freeze = false;
  std::string init = "scratch";
  // tac flavour: AnyTouch-style sensor tokens; row 0 of the table is "universal".
  int64_t tokens_per_sensor = 0;  // 0 unless flavour tac
  std::vector<std::string> sensors;
  std::string sensor = "universal";
  double universal_prob = 0.0;

  int64_t grid() const { return image_size / patch_size; }
  int64_t patches() const { return grid() * grid(); }
  int64_t positions() const { return patches() + (class_token ? 1 : 0); }  // rows of pos_embed
  int64_t prefix() const { return (class_token ? 1 : 0) + tokens_per_sensor; }  // tokens before patches
  int64_t sequence() const { return patches() + prefix(); }
  int64_t output_width() const { return projection > 0 ? projection : width; }
  int64_t tokens_per_input() const { return pooling == "tokens" ? sequence() : 1; }
  int64_t sensor_row() const;  // the table row `sensor` selects (0 = universal)

  // Reads a checked block (defaults filled) and validates the combination; errors name the key.
  static VitConfig from_block(const ConfigNode& block);
};

}  // namespace vtla::vit
