#include "pretrain/touch_tower.hpp"

#include <algorithm>
#include <random>

#include <torch/torch.h>

#include "pretrain/touch_data.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/policy/pretrained_weights.hpp"

namespace vtla::pretrain {

TouchTower::TouchTower(PluginRegistry& registry, const ConfigNode& block, const BuildOptions& build,
                       const std::string& config_file) {
  const ConfigNode checked = registry.check_block("encoder", block);
  if (checked.at("type").as_string() != "encoder.vit")
    throw Error(config_file, "the tactile tower must be an encoder.vit, got " + checked.at("type").as_string());
  encoder_ = registry.create_encoder(block, build);
  if (encoder_->input_keys().size() != 1)
    throw Error(config_file, "the tactile tower must read one key, reads " + std::to_string(encoder_->input_keys().size()));
  key_ = encoder_->input_keys().front();
  width_ = checked.at("width").as_int();
  image_size_ = checked.at("image_size").as_int();
  patch_ = checked.at("patch_size").as_int();
  if (checked.at("flavour").as_string() == "tac") sensors_ = checked.at("sensors").as_string_list();
}

MaeDecoderConfig TouchTower::decoder_config(const ConfigNode& decoder) const {
  MaeDecoderConfig c;
  c.encoder_width = width_, c.grid = grid(), c.patch = patch_;
  c.width = decoder.at("width").as_int(), c.depth = decoder.at("depth").as_int(), c.heads = decoder.at("heads").as_int();
  return c;
}

void TouchTower::load(const std::string& file) { load_pretrained_encoder(*encoder_, load_tensors(file), file); }

torch::Tensor TouchTower::encode(const torch::Tensor& images, const torch::Tensor& keep, const torch::Tensor& rows) const {
  Observation obs;
  (key_.rfind("tactile/", 0) == 0 ? obs.tactile : obs.images)[key_] = images;
  if (keep.defined()) obs.image_masks[key_ + "#keep"] = keep;
  if (rows.defined() && !sensors_.empty()) obs.image_masks[key_ + "#sensor"] = rows;
  return encoder_->encode(obs).x;
}

torch::Tensor TouchTower::sensor_rows(const TouchSet& set, const std::vector<int64_t>& idx, double universal,
                                      uint64_t seed) const {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<int64_t> rows;
  for (int64_t i : idx) {
    const auto it = std::find(sensors_.begin(), sensors_.end(), set.sensor[static_cast<size_t>(i)]);
    const int64_t row = it == sensors_.end() ? 0 : 1 + (it - sensors_.begin());
    rows.push_back(u(rng) < universal ? 0 : row);
  }
  return torch::tensor(rows, torch::kLong);
}

}  // namespace vtla::pretrain
