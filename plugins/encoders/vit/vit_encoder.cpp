#include "vit_encoder.hpp"

#include <torch/torch.h>

#include "vtla/core/error.hpp"

namespace vtla::vit {

ViTEncoder::ViTEncoder(const PluginArgs& args)
    : Encoder(args.type.empty() ? "encoder.vit" : args.type),
      cfg_(VitConfig::from_block(args.config)),
      type_(args.type.empty() ? "encoder.vit" : args.type) {
  nn::ParamFactory pf(args.build);
  const int64_t D = cfg_.width;
  if (cfg_.class_token) cls_token = register_parameter("cls_token", pf.trunc_normal({D}, 0.02));
  patch_embed = register_module(
      "patch_embed", std::make_shared<nn::Conv2d>(pf, cfg_.channels, D, cfg_.patch_size, cfg_.patch_size, 0,
                                                  cfg_.patch_bias));
  pos_embed = register_parameter("pos_embed", pf.trunc_normal({cfg_.positions(), D}, 0.02));
  if (cfg_.tokens_per_sensor > 0)
    sensor_tokens = register_parameter(
        "sensor_tokens",
        pf.trunc_normal({static_cast<int64_t>(cfg_.sensors.size()) + 1, cfg_.tokens_per_sensor, D}, 0.02));
  if (cfg_.pre_norm) pre_norm = register_module("pre_norm", std::make_shared<nn::LayerNorm>(pf, D, cfg_.layer_norm_eps));
  auto list = register_module("blocks", torch::nn::ModuleList());
  for (int64_t i = 0; i < cfg_.depth; ++i) {
    blocks.push_back(std::make_shared<Block>(pf, D, cfg_.heads, cfg_.mlp_dim, cfg_.activation, cfg_.layer_norm_eps));
    list->push_back(blocks.back());
  }
  post_norm = register_module("post_norm", std::make_shared<nn::LayerNorm>(pf, D, cfg_.layer_norm_eps));
  if (cfg_.pooling == "map")
    head = register_module("head", std::make_shared<MapHead>(pf, D, cfg_.heads, cfg_.mlp_dim, cfg_.activation,
                                                             cfg_.layer_norm_eps));
  if (cfg_.projection > 0)
    proj = register_module("proj", std::make_shared<nn::Linear>(pf, D, cfg_.projection, cfg_.projection_bias));
  if (cfg_.freeze) nn::freeze(*this);
}

torch::Tensor ViTEncoder::sensor_prefix(int64_t batch, const torch::Tensor& given) const {
  // Per-sample rows when the observation names them, else the configured sensor's; training with
  // universal_prob: each sample uses the universal row (0) with that probability.
  torch::Tensor rows = given.defined() ? given.cpu() : torch::full({batch}, cfg_.sensor_row(), torch::kLong);
  if (is_training() && cfg_.universal_prob > 0.0 && (given.defined() || cfg_.sensor_row() != 0))
    rows = torch::where(torch::rand({batch}) < cfg_.universal_prob, torch::zeros_like(rows), rows);
  return sensor_tokens.index_select(0, rows.to(sensor_tokens.device()));
}

torch::Tensor ViTEncoder::forward_images(const torch::Tensor& images, const torch::Tensor& keep,
                                         const torch::Tensor& sensor_rows) {
  const int64_t B = images.size(0), D = cfg_.width;
  const int64_t c = cfg_.class_token ? 1 : 0;
  torch::Tensor x = patch_embed->forward(images).flatten(2).transpose(1, 2);  // [B,patches,D]
  x = x + pos_embed.narrow(0, c, cfg_.patches()).unsqueeze(0);
  if (keep.defined()) x = x.gather(1, keep.unsqueeze(-1).expand({B, keep.size(1), D}));
  if (cfg_.class_token) x = torch::cat({(cls_token + pos_embed[0]).reshape({1, 1, D}).expand({B, 1, D}), x}, 1);
  // AnyTouch: sensor tokens go right after CLS, after the position embedding (they have none).
  if (sensor_tokens.defined())
    x = torch::cat({x.narrow(1, 0, c), sensor_prefix(B, sensor_rows), x.narrow(1, c, x.size(1) - c)}, 1);
  if (pre_norm) x = pre_norm->forward(x);
  for (const auto& block : blocks) x = block->forward(x);
  x = post_norm->forward(x);
  if (cfg_.pooling == "cls") x = x.narrow(1, 0, 1);
  else if (cfg_.pooling == "mean") x = x.narrow(1, cfg_.prefix(), x.size(1) - cfg_.prefix()).mean(1, /*keepdim=*/true);
  else if (cfg_.pooling == "map") x = head->forward(x);
  if (proj) x = proj->forward(x);
  return x;
}

torch::Tensor ViTEncoder::keep_of(const Observation& obs, const std::string& key, int64_t batch) const {
  auto it = obs.image_masks.find(key + "#keep");
  if (it == obs.image_masks.end()) return {};
  const torch::Tensor& k = it->second;
  const int64_t n = cfg_.patches();
  if (k.scalar_type() != torch::kLong || k.dim() != 2 || k.size(0) != batch || k.size(1) < 1 || k.size(1) > n)
    throw Error(type_, "image_masks['" + key + "#keep'] has shape " + shape_string(shape_of(k)) + " (" +
                           std::string(c10::toString(k.scalar_type())) + "), expected int64 [" + std::to_string(batch) +
                           ", K] patch indices with 1 <= K <= " + std::to_string(n));
  if (k.min().item<int64_t>() < 0 || k.max().item<int64_t>() >= n)
    throw Error(type_, "image_masks['" + key + "#keep'] holds a patch index outside [0, " + std::to_string(n) + ")");
  return k.to(pos_embed.device());
}

torch::Tensor ViTEncoder::sensor_rows_of(const Observation& obs, const std::string& key, int64_t batch) const {
  auto it = obs.image_masks.find(key + "#sensor");
  if (it == obs.image_masks.end()) return {};
  const torch::Tensor& r = it->second;
  const int64_t rows = static_cast<int64_t>(cfg_.sensors.size()) + 1;
  if (!sensor_tokens.defined())
    throw Error(type_, "image_masks['" + key + "#sensor'] names sensor-token rows, but flavour " + cfg_.flavour + " has none");
  if (r.scalar_type() != torch::kLong || r.dim() != 1 || r.size(0) != batch ||
      (batch > 0 && (r.min().item<int64_t>() < 0 || r.max().item<int64_t>() >= rows)))
    throw Error(type_, "image_masks['" + key + "#sensor'] must be int64 [" + std::to_string(batch) +
                           "] sensor-token rows in [0, " + std::to_string(rows) + "), got " + shape_string(shape_of(r)) +
                           " (" + std::string(c10::toString(r.scalar_type())) + ")");
  return r;
}

torch::Tensor ViTEncoder::image_of(const Observation& obs, const std::string& key) const {
  if (!obs.has(key)) {
    std::string present;
    for (const auto& k : obs.keys()) present += (present.empty() ? "" : ", ") + k;
    throw Error(type_, "observation has no key '" + key + "'; present: " + (present.empty() ? "(none)" : present));
  }
  const torch::Tensor& raw = obs.tensor(key);
  const int64_t S = cfg_.image_size, C = cfg_.channels;
  const std::string expected = "uint8 [B," + std::to_string(S) + "," + std::to_string(S) + "," + std::to_string(C) +
                               "] or float [B," + std::to_string(C) + "," + std::to_string(S) + "," +
                               std::to_string(S) + "]";
  auto fail = [&](const std::string& what) {
    throw Error(type_, "'" + key + "': " + what + " " + shape_string(shape_of(raw)) + " (" +
                           std::string(c10::toString(raw.scalar_type())) + "), expected " + expected);
  };
  torch::Tensor img;
  if (raw.scalar_type() == torch::kByte) {
    if (raw.dim() != 4 || raw.size(1) != S || raw.size(2) != S || raw.size(3) != C) fail("image of shape");
    img = raw.permute({0, 3, 1, 2}).to(pos_embed.scalar_type()) / 255.0 * 2.0 - 1.0;
  } else if (c10::isFloatingType(raw.scalar_type())) {
    if (raw.dim() != 4 || raw.size(1) != C || raw.size(2) != S || raw.size(3) != S) fail("image of shape");
    img = raw.to(pos_embed.scalar_type());
    if (torch::isnan(img).any().item<bool>()) fail("NaN in image");
  } else {
    fail("unsupported dtype for an image of shape");
  }
  return img.to(pos_embed.device());
}

Tokens ViTEncoder::encode(const Observation& obs) {
  std::vector<torch::Tensor> images;
  int64_t B = -1;
  for (const auto& key : cfg_.inputs) {
    images.push_back(image_of(obs, key));
    if (B >= 0 && images.back().size(0) != B)
      throw Error(type_, "'" + key + "' has batch " + std::to_string(images.back().size(0)) + ", '" +
                             cfg_.inputs.front() + "' has " + std::to_string(B));
    B = images.back().size(0);
  }
  // One pass over all inputs stacked on the batch axis, then each input's tokens side by side.
  // Visible patches (MAE): every input names the same number of kept patches, or none does.
  std::vector<torch::Tensor> keeps;
  for (const auto& key : cfg_.inputs)
    if (torch::Tensor k = keep_of(obs, key, B); k.defined()) keeps.push_back(k);
  if (!keeps.empty() && keeps.size() != cfg_.inputs.size())
    throw Error(type_, "image_masks names '#keep' patches for " + std::to_string(keeps.size()) + " of its " +
                           std::to_string(cfg_.inputs.size()) + " inputs; give them for all or none");
  for (const auto& k : keeps)
    if (k.size(1) != keeps.front().size(1))
      throw Error(type_, "image_masks '#keep' entries keep different patch counts; they must agree");
  const torch::Tensor keep = keeps.empty() ? torch::Tensor() : torch::cat(keeps, 0);
  // Per-sample sensor rows (flavour tac): for every input or none.
  std::vector<torch::Tensor> rows;
  for (const auto& key : cfg_.inputs)
    if (torch::Tensor r = sensor_rows_of(obs, key, B); r.defined()) rows.push_back(r);
  if (!rows.empty() && rows.size() != cfg_.inputs.size())
    throw Error(type_, "image_masks names '#sensor' rows for " + std::to_string(rows.size()) + " of its " +
                           std::to_string(cfg_.inputs.size()) + " inputs; give them for all or none");
  const torch::Tensor sensor_rows = rows.empty() ? torch::Tensor() : torch::cat(rows, 0);
  const int64_t n = static_cast<int64_t>(images.size());
  torch::Tensor out = forward_images(torch::cat(images, 0), keep, sensor_rows);  // [n*B, T, W]
  const int64_t T = out.size(1);
  Tokens tokens;
  tokens.x = out.reshape({n, B, T, out.size(2)}).permute({1, 0, 2, 3}).reshape({B, n * T, out.size(2)});
  std::vector<torch::Tensor> valid;
  for (const auto& key : cfg_.inputs) {
    torch::Tensor v = torch::ones({B}, torch::kBool);
    auto it = obs.image_masks.find(key);
    if (it != obs.image_masks.end()) {
      if (it->second.numel() != B)
        throw Error(type_, "image_masks['" + key + "'] has shape " + shape_string(shape_of(it->second)) +
                               ", expected [" + std::to_string(B) + "]");
      v = it->second.reshape({B}).to(torch::kBool).cpu();
    }
    valid.push_back(v.unsqueeze(1).expand({B, T}));
  }
  tokens.valid = torch::cat(valid, 1).to(out.device());
  tokens.ar = torch::zeros({n * T}, torch::TensorOptions().dtype(torch::kInt).device(out.device()));
  std::string keys;
  for (const auto& key : cfg_.inputs) keys += (keys.empty() ? "" : ",") + key;
  tokens.source = type_ + "(" + keys + ")";
  return tokens;
}

}  // namespace vtla::vit
