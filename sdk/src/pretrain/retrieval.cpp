#include "vtla/pretrain/retrieval.hpp"

#include <algorithm>
#include <map>
#include <tuple>

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

namespace vtla::pretrain {

RetrievalScore zero_shot_retrieval(const torch::Tensor& image_features, const torch::Tensor& text_features,
                                   const std::vector<std::string>& captions) {
  const int64_t n = image_features.size(0);
  if (image_features.dim() != 2 || text_features.sizes() != image_features.sizes() ||
      static_cast<int64_t>(captions.size()) != n || n == 0)
    throw Error("zero_shot_retrieval", "expected two [N, D] feature batches and N captions, got " +
                                           shape_string(shape_of(image_features)) + ", " +
                                           shape_string(shape_of(text_features)) + " and " + std::to_string(captions.size()));
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::nn::functional::normalize(image_features.to(torch::kFloat64),
                                                           torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor b = torch::nn::functional::normalize(text_features.to(torch::kFloat64),
                                                           torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor sim = torch::matmul(a, b.t());  // [images, texts]
  const torch::Tensor i2t_t = sim.argmax(1), t2i_t = sim.argmax(0);
  const auto i2t = i2t_t.accessor<int64_t, 1>(), t2i = t2i_t.accessor<int64_t, 1>();
  // Caption classes: pairs with the same text are interchangeable.
  std::map<std::string, int64_t> ids;
  std::vector<int64_t> cls(n);
  for (int64_t i = 0; i < n; ++i) cls[i] = ids.emplace(captions[i], static_cast<int64_t>(ids.size())).first->second;
  std::vector<int64_t> count(ids.size(), 0);
  for (int64_t c : cls) ++count[c];
  RetrievalScore s;
  s.pairs = n;
  int64_t hits_it = 0, hits_ti = 0;
  for (int64_t i = 0; i < n; ++i) {
    hits_it += cls[i2t[i]] == cls[i];
    hits_ti += cls[t2i[i]] == cls[i];
    s.chance += static_cast<double>(count[cls[i]]) / static_cast<double>(n);
  }
  s.image_to_text = static_cast<double>(hits_it) / static_cast<double>(n);
  s.text_to_image = static_cast<double>(hits_ti) / static_cast<double>(n);
  s.chance /= static_cast<double>(n);
  // Top-5: a hit when any of the 5 nearest captions has the image's caption text.
  const int64_t k = std::min<int64_t>(5, n);
  const torch::Tensor top_t = std::get<1>(sim.topk(k, 1));
  const auto top = top_t.accessor<int64_t, 2>();
  int64_t hits5 = 0;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < k; ++j)
      if (cls[top[i][j]] == cls[i]) {
        ++hits5;
        break;
      }
  s.image_to_text_top5 = static_cast<double>(hits5) / static_cast<double>(n);
  s.chance_top5 = std::min(1.0, s.chance * static_cast<double>(k));  // at most k draws of the own class
  // Groups of 100 consecutive pairs (the last, shorter group included).
  double hit_sum = 0, chance_sum = 0;
  int64_t groups = 0;
  for (int64_t g = 0; g < n; g += 100, ++groups) {
    const int64_t m = std::min<int64_t>(100, n - g);
    const torch::Tensor best_t = sim.narrow(0, g, m).narrow(1, g, m).argmax(1);
    const auto best = best_t.accessor<int64_t, 1>();
    std::map<int64_t, int64_t> in_group;
    for (int64_t i = g; i < g + m; ++i) ++in_group[cls[i]];
    int64_t hits = 0;
    double ch = 0;
    for (int64_t i = 0; i < m; ++i) {
      hits += cls[g + best[i]] == cls[g + i];
      ch += static_cast<double>(in_group[cls[g + i]]) / static_cast<double>(m);
    }
    hit_sum += static_cast<double>(hits) / static_cast<double>(m);
    chance_sum += ch / static_cast<double>(m);
  }
  s.image_to_text_100 = hit_sum / static_cast<double>(groups);
  s.chance_100 = chance_sum / static_cast<double>(groups);
  return s;
}

}  // namespace vtla::pretrain
