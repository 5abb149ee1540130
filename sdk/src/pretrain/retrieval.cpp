#include "vtla/pretrain/retrieval.hpp"

#include <map>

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
  const torch::Tensor i2t = sim.argmax(1), t2i = sim.argmax(0);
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
    hits_it += cls[i2t[i].item<int64_t>()] == cls[i];
    hits_ti += cls[t2i[i].item<int64_t>()] == cls[i];
    s.chance += static_cast<double>(count[cls[i]]) / static_cast<double>(n);
  }
  s.image_to_text = static_cast<double>(hits_it) / static_cast<double>(n);
  s.text_to_image = static_cast<double>(hits_ti) / static_cast<double>(n);
  s.chance /= static_cast<double>(n);
  return s;
}

}  // namespace vtla::pretrain
