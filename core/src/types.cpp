#include "vtla/core/types.hpp"

#include "vtla/core/error.hpp"

namespace vtla {

std::vector<int64_t> shape_of(const torch::Tensor& t) {
  if (!t.defined()) return {};
  auto s = t.sizes();
  return std::vector<int64_t>(s.begin(), s.end());
}

int64_t Observation::batch_size() const {
  int64_t batch = -1;
  std::string first;
  auto visit = [&](const std::string& key, const torch::Tensor& t) {
    if (!t.defined() || t.dim() == 0) return;
    if (batch < 0) {
      batch = t.size(0);
      first = key;
    } else if (t.size(0) != batch) {
      throw Error("observation", "batch size of '" + key + "' " + shape_string(shape_of(t)) + " differs from '" +
                                     first + "' (batch " + std::to_string(batch) + ")");
    }
  };
  for (const auto& [k, t] : images) visit(k, t);
  for (const auto& [k, t] : tactile) visit(k, t);
  visit("state", state);
  if (!prompt.empty()) {
    if (batch < 0) return static_cast<int64_t>(prompt.size());
    if (static_cast<int64_t>(prompt.size()) != batch)
      throw Error("observation", std::to_string(prompt.size()) + " prompts for batch " + std::to_string(batch));
  }
  return batch < 0 ? 0 : batch;
}

bool Observation::has(const std::string& key) const {
  if (key == "state") return state.defined();
  if (key == "prompt") return !prompt.empty();
  return images.count(key) > 0 || tactile.count(key) > 0;
}

const torch::Tensor& Observation::tensor(const std::string& key) const {
  if (key == "state" && state.defined()) return state;
  if (auto it = images.find(key); it != images.end()) return it->second;
  if (auto it = tactile.find(key); it != tactile.end()) return it->second;
  std::string known;
  for (const auto& k : keys()) known += (known.empty() ? "" : ", ") + k;
  throw Error("observation", "no tensor '" + key + "' (present: " + (known.empty() ? "none" : known) + ")");
}

std::vector<std::string> Observation::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, t] : images) out.push_back(k);
  for (const auto& [k, t] : tactile) out.push_back(k);
  if (state.defined()) out.push_back("state");
  if (!prompt.empty()) out.push_back("prompt");
  return out;
}

void Tokens::check() const {
  const std::string where = "tokens from '" + source + "'";
  if (!x.defined() || x.dim() != 3) throw Error(where, "x must be [B,N,D], got " + shape_string(shape_of(x)));
  if (valid.defined() && (valid.dim() != 2 || valid.size(0) != x.size(0) || valid.size(1) != x.size(1)))
    throw Error(where, "valid must be [B,N] = " + shape_string({x.size(0), x.size(1)}) + ", got " +
                           shape_string(shape_of(valid)));
  if (ar.defined() && (ar.dim() != 1 || ar.size(0) != x.size(1)))
    throw Error(where, "ar must be [N] = [" + std::to_string(x.size(1)) + "], got " + shape_string(shape_of(ar)));
}

}  // namespace vtla
