#include "vtla/core/module.hpp"

#include <set>

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

namespace vtla {

Module::Module(std::string name) : torch::nn::Module(std::move(name)) {}
Module::~Module() = default;

TensorMap Module::state_dict() const {
  TensorMap out;
  for (const auto& item : named_parameters(/*recurse=*/true)) out[item.key()] = item.value();
  for (const auto& item : named_buffers(/*recurse=*/true)) out[item.key()] = item.value();
  return out;
}

namespace {
std::string first_few(const std::vector<std::string>& names, size_t n = 5) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < n; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > n) s += ", ... (" + std::to_string(names.size()) + " in all)";
  return s;
}
}  // namespace

LoadReport Module::load_state_dict(const TensorMap& tensors, bool strict) {
  LoadReport report;
  TensorMap own = state_dict();
  for (const auto& [name, target] : own) {
    auto it = tensors.find(name);
    if (it == tensors.end()) {
      report.missing.push_back(name);
      continue;
    }
    const torch::Tensor& src = it->second;
    if (!src.defined()) throw Error("load_state_dict", "tensor '" + name + "' is undefined");
    if (src.sizes() != target.sizes())
      throw Error("load_state_dict", "shape mismatch for '" + name + "': module has " +
                                         shape_string(shape_of(target)) + ", source has " + shape_string(shape_of(src)));
    report.loaded.push_back(name);
  }
  for (const auto& [name, t] : tensors)
    if (!own.count(name)) report.unexpected.push_back(name);
  if (strict && (!report.missing.empty() || !report.unexpected.empty())) {
    std::string msg;
    if (!report.missing.empty()) msg += "missing " + first_few(report.missing);
    if (!report.unexpected.empty()) msg += std::string(msg.empty() ? "" : "; ") + "unexpected " + first_few(report.unexpected);
    throw Error("load_state_dict (strict)", msg);
  }
  torch::NoGradGuard no_grad;
  for (const auto& name : report.loaded) {
    torch::Tensor& target = own[name];
    target.copy_(tensors.at(name).to(target.device(), target.scalar_type()));
  }
  return report;
}

int64_t Module::parameter_count(bool trainable_only) const {
  int64_t n = 0;
  for (const auto& p : parameters(/*recurse=*/true))
    if (!trainable_only || p.requires_grad()) n += p.numel();
  return n;
}

}  // namespace vtla
