// encoder.vit's loader: translates HF CLIP / HF SigLIP vision and torchvision ViT names into this
// plugin's names (README.md, "Weight names"), splits fused qkv tensors, reshapes the class token
// and position table, and checks every tensor against the module before copying anything, so an
// error names the checkpoint's own tensor name.
#include <map>
#include <regex>
#include <utility>

#include <torch/torch.h>

#include "vit_encoder.hpp"
#include "vit_patch_resample.hpp"
#include "vtla/core/error.hpp"

namespace vtla::vit {

namespace {

struct Rule {
  std::regex from;
  std::string to;
};

// Checkpoint tensors that are not part of a vision encoder: dropped silently.
const std::regex& skipped() {
  static const std::regex re(
      R"(^(text_model\..*|logit_scale|logit_bias|text_projection\..*|heads\..*)$|(^|\.)position_ids$)");
  return re;
}

// Applied to the name after any "...vision_model." prefix is removed; first match wins.
const std::vector<Rule>& rules() {
  static const std::vector<Rule> r = [] {
    std::vector<std::pair<const char*, const char*>> text = {
        // HF CLIPVisionModel / SiglipVisionModel (after vision_model.)
        {R"(^embeddings\.class_embedding$)", "cls_token"},
        {R"(^embeddings\.patch_embedding\.(weight|bias)$)", "patch_embed.$1"},
        {R"(^embeddings\.position_embedding\.weight$)", "pos_embed"},
        {R"(^pre_layrnorm\.(weight|bias)$)", "pre_norm.$1"},
        {R"(^encoder\.layers\.(\d+)\.self_attn\.([qkv])_proj\.(weight|bias)$)", "blocks.$1.attn.$2.$3"},
        {R"(^encoder\.layers\.(\d+)\.self_attn\.out_proj\.(weight|bias)$)", "blocks.$1.attn.proj.$2"},
        {R"(^encoder\.layers\.(\d+)\.layer_norm([12])\.(weight|bias)$)", "blocks.$1.norm$2.$3"},
        {R"(^encoder\.layers\.(\d+)\.mlp\.fc([12])\.(weight|bias)$)", "blocks.$1.mlp.fc$2.$3"},
        {R"(^post_layernorm\.(weight|bias)$)", "post_norm.$1"},
        {R"(^visual_projection\.weight$)", "proj.weight"},
        // torchvision VisionTransformer
        {R"(^class_token$)", "cls_token"},
        {R"(^conv_proj\.(weight|bias)$)", "patch_embed.$1"},
        {R"(^encoder\.pos_embedding$)", "pos_embed"},
        {R"(^encoder\.layers\.encoder_layer_(\d+)\.ln_([12])\.(weight|bias)$)", "blocks.$1.norm$2.$3"},
        {R"(^encoder\.layers\.encoder_layer_(\d+)\.self_attention\.in_proj_(weight|bias)$)", "blocks.$1.attn.qkv.$2"},
        {R"(^encoder\.layers\.encoder_layer_(\d+)\.self_attention\.out_proj\.(weight|bias)$)", "blocks.$1.attn.proj.$2"},
        {R"(^encoder\.layers\.encoder_layer_(\d+)\.mlp\.(0|linear_1)\.(weight|bias)$)", "blocks.$1.mlp.fc1.$3"},
        {R"(^encoder\.layers\.encoder_layer_(\d+)\.mlp\.(3|linear_2)\.(weight|bias)$)", "blocks.$1.mlp.fc2.$3"},
        {R"(^encoder\.ln\.(weight|bias)$)", "post_norm.$1"},
    };
    std::vector<Rule> out;
    for (const auto& [f, t] : text) out.push_back({std::regex(f), t});
    return out;
  }();
  return r;
}

// The SDK name for a checkpoint name (itself when no rule applies: the plugin's own names).
std::string translate(const std::string& name) {
  static const std::regex prefix(R"(^(.*\.)?vision_model\.)");
  const std::string rest = std::regex_replace(name, prefix, "", std::regex_constants::format_first_only);
  for (const auto& rule : rules())
    if (std::regex_match(rest, rule.from)) return std::regex_replace(rest, rule.from, rule.to);
  return rest;
}

struct Entry {
  std::string source;
  torch::Tensor tensor;
};

std::string shapes(const std::string& source, const std::string& target, const torch::Tensor& got,
                   const std::vector<int64_t>& want) {
  return "checkpoint tensor '" + source + "'" + (source == target ? "" : " (-> '" + target + "')") + " has shape " +
         shape_string(shape_of(got)) + ", the model expects " + shape_string(want);
}

std::string first_few(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < 5; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 5) s += " ... (" + std::to_string(names.size()) + " in all)";
  return s;
}

}  // namespace

LoadReport ViTEncoder::load_weights(const TensorMap& tensors, bool strict) {
  const TensorMap own = state_dict();
  const std::string ctx = type_ + " load_weights";
  std::map<std::string, Entry> mapped;  // SDK name -> checkpoint tensor
  std::vector<std::string> unexpected;
  auto put = [&](const std::string& target, const std::string& source, torch::Tensor t) {
    auto [it, fresh] = mapped.emplace(target, Entry{source, std::move(t)});
    if (!fresh)
      throw Error(ctx, "checkpoint tensors '" + it->second.source + "' and '" + source + "' both map to '" + target + "'");
  };
  for (const auto& [source, tensor] : tensors) {
    if (std::regex_search(source, skipped())) continue;
    const std::string target = translate(source);
    static const std::regex qkv(R"(^blocks\.(\d+)\.attn\.qkv\.(weight|bias)$)");
    std::smatch m;
    if (std::regex_match(target, m, qkv)) {
      // Fused [3D, ...] in q, k, v order (torch.nn.MultiheadAttention's in_proj).
      const std::string base = "blocks." + m[1].str() + ".attn.";
      auto q = own.find(base + "q." + m[2].str());
      if (q == own.end()) {
        unexpected.push_back(source);
        continue;
      }
      std::vector<int64_t> want = shape_of(q->second);
      want[0] *= 3;
      if (shape_of(tensor) != want) throw Error(ctx, shapes(source, target, tensor, want));
      std::vector<torch::Tensor> parts = tensor.chunk(3, 0);
      const char* names[] = {"q.", "k.", "v."};
      for (int i = 0; i < 3; ++i) put(base + names[i] + m[2].str(), source, parts[i]);
      continue;
    }
    auto it = own.find(target);
    if (it == own.end()) {
      unexpected.push_back(source);
      continue;
    }
    torch::Tensor t = tensor;
    // torchvision's class_token [1,1,D] / pos_embedding [1,N,D], SigLIP's probe: same numbers.
    const bool reshapeable = target == "cls_token" || target == "pos_embed" || target == "head.probe";
    if (reshapeable && t.numel() == it->second.numel()) t = t.reshape(it->second.sizes());
    // A kernel of another patch size (same width and channels): PI-resized (vit_patch_resample.hpp).
    if (target == "patch_embed.weight" && t.dim() == 4 && t.size(0) == it->second.size(0) &&
        t.size(1) == it->second.size(1) && t.size(2) == t.size(3) && t.size(2) != it->second.size(2))
      t = resample_patch_kernel(t, it->second.size(2));
    if (t.sizes() != it->second.sizes()) throw Error(ctx, shapes(source, target, tensor, shape_of(it->second)));
    put(target, source, t);
  }
  std::vector<std::string> missing;
  for (const auto& [name, t] : own)
    if (!mapped.count(name)) missing.push_back(name);
  if (strict && (!missing.empty() || !unexpected.empty())) {
    std::string msg;
    if (!missing.empty()) msg += "missing " + first_few(missing);
    if (!unexpected.empty())
      msg += std::string(msg.empty() ? "" : "; ") + "unexpected (no such tensor in " + type_ + ") " +
             first_few(unexpected);
    throw Error(ctx + " (strict)", msg);
  }
  TensorMap renamed;
  for (auto& [name, e] : mapped) renamed.emplace(name, e.tensor);
  LoadReport report = load_state_dict(renamed, /*strict=*/false);
  report.unexpected = unexpected;
  return report;
}

}  // namespace vtla::vit
