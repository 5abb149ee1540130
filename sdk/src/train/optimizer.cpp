// Parameter groups, the recipe's optimiser, per-step learning rates and global-norm clipping
// (optimizer.hpp).
#include "vtla/train/optimizer.hpp"

#include <torch/optim/adam.h>
#include <torch/optim/adamw.h>

#include <cmath>
#include <set>

#include "vtla/core/error.hpp"

namespace vtla::train {

std::vector<torch::Tensor> ParamGroups::trainable() const {
  std::vector<torch::Tensor> out;
  for (const auto& [n, t] : decay) out.push_back(t);
  for (const auto& [n, t] : no_decay) out.push_back(t);
  return out;
}

ParamGroups group_parameters(const NamedTensors& params, const TrainRecipe& recipe) {
  ParamGroups g;
  std::vector<bool> used(recipe.freeze.size(), false);
  for (const auto& [name, t] : params) {
    bool frozen = false;
    for (size_t i = 0; i < recipe.freeze.size(); ++i) {
      const std::string& p = recipe.freeze[i];
      // "encoders.0" freezes "encoders.0.x" but not "encoders.01.x".
      if (name == p || (name.rfind(p, 0) == 0 && (p.back() == '.' || name[p.size()] == '.'))) frozen = used[i] = true;
    }
    if (frozen || !t.requires_grad()) {
      t.requires_grad_(false);
      g.frozen.emplace_back(name, t);
      continue;
    }
    bool no_decay = false;
    for (const auto& f : recipe.optimizer.no_decay) no_decay = no_decay || name.find(f) != std::string::npos;
    (no_decay ? g.no_decay : g.decay).emplace_back(name, t);
  }
  for (size_t i = 0; i < recipe.freeze.size(); ++i)
    if (!used[i]) {
      std::set<std::string> tops;
      for (const auto& [name, t] : params) {
        const size_t a = name.find('.');
        const size_t b = name.rfind("encoders.", 0) == 0 ? name.find('.', a + 1) : a;
        tops.insert(name.substr(0, b));
      }
      std::string list;
      for (const auto& t : tops) list += (list.empty() ? "" : ", ") + t;
      throw Error("train.freeze", "'" + recipe.freeze[i] + "' matches no parameter (prefixes: " + list + ")");
    }
  if (g.decay.empty() && g.no_decay.empty()) throw Error("train.freeze", "every parameter is frozen: nothing to train");
  return g;
}

namespace {

std::vector<torch::Tensor> tensors(const NamedTensors& n) {
  std::vector<torch::Tensor> out;
  for (const auto& [k, t] : n) out.push_back(t);
  return out;
}

}  // namespace

std::unique_ptr<torch::optim::Optimizer> make_optimizer(const ParamGroups& groups, const OptimizerSpec& spec, double lr) {
  std::vector<torch::optim::OptimizerParamGroup> param_groups;
  const std::pair<const NamedTensors*, double> parts[] = {{&groups.decay, spec.weight_decay}, {&groups.no_decay, 0.0}};
  for (const auto& [part, wd] : parts) {
    if (part->empty()) continue;
    if (spec.type == "adam") {
      auto o = std::make_unique<torch::optim::AdamOptions>(lr);
      o->betas({spec.beta1, spec.beta2}).eps(spec.eps).weight_decay(wd);
      param_groups.emplace_back(tensors(*part), std::move(o));
    } else {
      auto o = std::make_unique<torch::optim::AdamWOptions>(lr);
      o->betas({spec.beta1, spec.beta2}).eps(spec.eps).weight_decay(wd);
      param_groups.emplace_back(tensors(*part), std::move(o));
    }
  }
  if (spec.type == "adam") {
    torch::optim::AdamOptions d(lr);
    d.betas({spec.beta1, spec.beta2}).eps(spec.eps).weight_decay(spec.weight_decay);
    return std::make_unique<torch::optim::Adam>(std::move(param_groups), d);
  }
  torch::optim::AdamWOptions d(lr);
  d.betas({spec.beta1, spec.beta2}).eps(spec.eps).weight_decay(spec.weight_decay);
  return std::make_unique<torch::optim::AdamW>(std::move(param_groups), d);
}

void set_learning_rate(torch::optim::Optimizer& optimizer, double lr) {
  for (auto& group : optimizer.param_groups()) group.options().set_lr(lr);
}

double clip_grad_norm(const std::vector<torch::Tensor>& params, double max_norm) {
  torch::NoGradGuard no_grad;
  double sq = 0.0;
  for (const auto& p : params)
    if (p.grad().defined()) sq += p.grad().to(torch::kFloat64).pow(2).sum().item<double>();
  const double norm = std::sqrt(sq);
  if (!std::isfinite(norm)) return std::nan("");
  if (max_norm > 0 && norm > max_norm) {
    const double scale = max_norm / (norm + 1e-6);  // torch.nn.utils.clip_grad_norm_'s epsilon
    for (const auto& p : params)
      if (p.grad().defined()) p.grad().mul_(scale);
  }
  return norm;
}

}  // namespace vtla::train
