// linear_probe: per-target linear layers on frozen features, AdamW, scored per row (vtla/objtac/linear_probe.hpp).
#include "vtla/objtac/linear_probe.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <random>

#include "vtla/core/error.hpp"

namespace vtla {

namespace {

constexpr const char* kWhere = "linear probe";

torch::Tensor rows_of(const torch::Tensor& t, const std::vector<size_t>& idx) {
  std::vector<int64_t> i(idx.begin(), idx.end());
  return t.index_select(0, torch::tensor(i, torch::kLong));
}

int majority(const std::vector<int>& labels, const std::vector<size_t>& rows, int classes) {
  std::vector<size_t> count(static_cast<size_t>(classes), 0);
  for (size_t r : rows) ++count[static_cast<size_t>(labels[r])];
  return static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());  // ties: the lower class
}

}  // namespace

std::vector<LinearProbeResult> linear_probe(const FloatArray& x, const std::vector<ProbeTarget>& targets,
                                            const std::vector<size_t>& train, const std::vector<size_t>& test,
                                            const LinearProbeOptions& o) {
  if (x.shape.size() != 2 || x.shape[0] < 1 || x.shape[1] < 1 || static_cast<int64_t>(x.data.size()) != x.numel())
    throw Error(kWhere, "features must be [N, D] with N, D > 0, got " + shape_string(x.shape));
  const int64_t n = x.shape[0], d = x.shape[1];
  if (targets.empty()) throw Error(kWhere, "no targets");
  if (train.empty() || test.empty())
    throw Error(kWhere, "the train and test rows must both be non-empty (got " + std::to_string(train.size()) + " and " +
                            std::to_string(test.size()) + ")");
  for (const auto* rows : {&train, &test})
    for (size_t r : *rows)
      if (r >= static_cast<size_t>(n))
        throw Error(kWhere, "row " + std::to_string(r) + " is out of range for " + std::to_string(n) + " features");
  for (const ProbeTarget& t : targets) {
    if (t.classes < 2) throw Error(kWhere, "target '" + t.name + "' needs at least 2 classes, got " + std::to_string(t.classes));
    if (static_cast<int64_t>(t.labels.size()) != n)
      throw Error(kWhere, "target '" + t.name + "' has " + std::to_string(t.labels.size()) + " labels for " +
                              std::to_string(n) + " feature rows");
    for (int y : t.labels)
      if (y < 0 || y >= t.classes)
        throw Error(kWhere, "target '" + t.name + "' has label " + std::to_string(y) + " outside [0, " +
                                std::to_string(t.classes) + ")");
  }
  if (o.epochs < 1 || o.batch < 1 || !(o.lr > 0) || !(o.weight_decay >= 0))
    throw Error(kWhere, "epochs and batch must be >= 1, lr > 0 and weight decay >= 0");

  torch::NoGradGuard outer;  // the features are constants; only the probe parameters need gradients
  torch::Tensor all = torch::from_blob(const_cast<float*>(x.data.data()), {n, d}, torch::kFloat).to(torch::kDouble);
  if (o.standardize) {
    // In float64: features that vary by 1e-4 around 1 keep their digits.
    const torch::Tensor rows = rows_of(all, train);
    const torch::Tensor mean = rows.mean(0);
    torch::Tensor std = rows.std(0, /*unbiased=*/false);
    std = torch::where(std > 1e-12, std, torch::ones_like(std));  // a constant feature stays 0
    all = (all - mean) / std;
  }
  all = all.to(torch::kFloat);
  const torch::Tensor x_train = rows_of(all, train), x_test = rows_of(all, test);
  std::vector<torch::Tensor> y_train, weights, biases;
  std::vector<torch::Tensor> params;
  for (const ProbeTarget& t : targets) {
    std::vector<int64_t> y;
    for (size_t r : train) y.push_back(t.labels[r]);
    y_train.push_back(torch::tensor(y, torch::kLong));
    const int64_t out = t.classes == 2 ? 1 : t.classes;
    weights.push_back(torch::zeros({out, d}).set_requires_grad(true));
    biases.push_back(torch::zeros({out}).set_requires_grad(true));
    params.push_back(weights.back());
    params.push_back(biases.back());
  }
  torch::optim::AdamWOptions ao(o.lr);
  ao.betas({o.beta1, o.beta2}).eps(o.eps).weight_decay(o.weight_decay);
  torch::optim::AdamW opt(params, ao);

  const size_t m = train.size(), batch = static_cast<size_t>(o.batch);
  std::vector<int64_t> order(m);
  for (size_t i = 0; i < m; ++i) order[i] = static_cast<int64_t>(i);
  std::mt19937_64 rng(o.seed);
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    // Fisher-Yates with raw draws: the same order on every standard library.
    for (size_t i = m; i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng() % i)]);
    const torch::Tensor perm = torch::tensor(order, torch::kLong);
    for (size_t b = 0; b < m; b += batch) {
      const int64_t len = static_cast<int64_t>(std::min(batch, m - b));
      const torch::Tensor idx = perm.narrow(0, static_cast<int64_t>(b), len);
      const torch::Tensor xb = x_train.index_select(0, idx);
      torch::AutoGradMode grad(true);
      torch::Tensor loss;
      for (size_t k = 0; k < targets.size(); ++k) {
        const torch::Tensor logits = torch::addmm(biases[k], xb, weights[k].t());
        const torch::Tensor yb = y_train[k].index_select(0, idx);
        const torch::Tensor l =
            targets[k].classes == 2
                ? torch::binary_cross_entropy_with_logits(logits.squeeze(1), yb.to(torch::kFloat))
                : torch::cross_entropy_loss(logits, yb);
        loss = loss.defined() ? loss + l : l;
      }
      opt.zero_grad();
      loss.backward();
      opt.step();
    }
  }

  std::vector<LinearProbeResult> out;
  for (size_t k = 0; k < targets.size(); ++k) {
    const ProbeTarget& t = targets[k];
    const torch::Tensor logits = torch::addmm(biases[k], x_test, weights[k].t());
    const torch::Tensor pred = t.classes == 2 ? (logits.squeeze(1) > 0).to(torch::kLong) : logits.argmax(1);
    std::vector<int64_t> y;
    for (size_t r : test) y.push_back(t.labels[r]);
    const torch::Tensor truth = torch::tensor(y, torch::kLong);
    LinearProbeResult r;
    r.target = t.name;
    r.accuracy = pred.eq(truth).to(torch::kDouble).mean().item<double>();
    const int maj = majority(t.labels, train, t.classes);
    size_t hit = 0;
    for (size_t row : test) hit += t.labels[row] == maj;
    r.chance = static_cast<double>(hit) / static_cast<double>(test.size());
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace vtla
