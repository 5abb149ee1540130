#include "pretrain/stage_util.hpp"

#include <torch/torch.h>

#include "train/seed_mix.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/types.hpp"

namespace vtla::pretrain {

BuildOptions stage_build(uint64_t seed, uint64_t module_index) {
  BuildOptions b;
  b.tensor_options = torch::TensorOptions().dtype(torch::kFloat);
  b.random_init = true;
  b.seed = train::detail::mix(seed, module_index, 7);
  return b;
}

uint64_t stage_seed(uint64_t seed, int64_t step, uint64_t purpose) {
  return train::detail::mix(seed, static_cast<uint64_t>(step), 100 + purpose);
}

std::vector<int64_t> sample_without_replacement(const std::vector<int64_t>& pool, int64_t k, std::mt19937_64& rng) {
  std::vector<int64_t> v = pool;
  const size_t n = std::min(v.size(), static_cast<size_t>(std::max<int64_t>(k, 0)));
  for (size_t i = 0; i < n; ++i) std::swap(v[i], v[i + rng() % (v.size() - i)]);
  v.resize(n);
  return v;
}

int64_t count_truncated(PluginRegistry& registry, const ConfigNode& text_block, const std::vector<std::string>& texts) {
  ConfigNode probe = ConfigNode::map();
  for (const char* k : {"type", "tokenizer", "vocab_size", "width"})
    if (const ConfigNode* n = text_block.find(k)) probe.set(k, *n);
  const int64_t length = text_block.at("max_length").as_int() + 1;
  probe.set("max_length", ConfigNode::scalar(std::to_string(length)));
  probe.set("width", ConfigNode::scalar("1"));
  BuildOptions b;
  b.random_init = false;
  auto counter = registry.create_encoder(probe, b);
  torch::NoGradGuard no_grad;
  int64_t truncated = 0;
  for (size_t s = 0; s < texts.size(); s += 512) {
    Observation obs;
    obs.prompt.assign(texts.begin() + s, texts.begin() + std::min(texts.size(), s + 512));
    obs.state = torch::zeros({static_cast<int64_t>(obs.prompt.size()), 1});  // the batch size
    truncated += counter->encode(obs).valid.all(1).sum().item<int64_t>();
  }
  return truncated;
}

}  // namespace vtla::pretrain
