// jit_state: the TorchScript module's tensors as torch::nn::Module parameters and buffers.
#include "jit_state.hpp"

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace vtla::torchscript {

namespace {

std::vector<std::string> split_dots(const std::string& name) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t dot; (dot = name.find('.', start)) != std::string::npos; start = dot + 1)
    parts.push_back(name.substr(start, dot - start));
  parts.push_back(name.substr(start));
  return parts;
}

// The submodule of `root` at parts[0..n-2] (created on first use); the last part is the tensor's name.
torch::nn::Module& owner_of(torch::nn::Module& root, const std::vector<std::string>& parts) {
  torch::nn::Module* m = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    std::shared_ptr<torch::nn::Module> child;
    for (const auto& item : m->named_children())
      if (item.key() == parts[i]) child = item.value();
    if (!child) child = m->register_module(parts[i], std::make_shared<torch::nn::Module>());
    m = child.get();
  }
  return *m;
}

torch::Tensor shared_or_meta(const torch::Tensor& t, const torch::TensorOptions& options) {
  if (!options.device().is_meta()) return t;
  return torch::empty(t.sizes(), t.options().device(torch::kMeta).dtype(t.is_floating_point() ? options.dtype()
                                                                                                : t.dtype()));
}

}  // namespace

void move_floating_state(torch::jit::Module& jit, const torch::TensorOptions& options) {
  torch::NoGradGuard no_grad;
  auto move = [&](torch::Tensor t) {
    if (!t.is_floating_point()) return;
    if (t.device() == options.device() && t.scalar_type() == options.dtype().toScalarType()) return;
    t.set_data(t.to(options.device(), options.dtype().toScalarType()));
  };
  for (const auto& p : jit.parameters(/*recurse=*/true)) move(p);
  for (const auto& b : jit.buffers(/*recurse=*/true)) move(b);
}

void register_jit_state(torch::nn::Module& root, const torch::jit::Module& jit, const torch::TensorOptions& options) {
  std::set<const void*> seen;
  for (const auto& p : jit.named_parameters(/*recurse=*/true)) {
    if (!seen.insert(p.value.unsafeGetTensorImpl()).second) continue;
    const auto parts = split_dots(p.name);
    const bool grad = p.value.requires_grad();
    owner_of(root, parts).register_parameter(parts.back(), shared_or_meta(p.value, options), grad);
  }
  for (const auto& b : jit.named_buffers(/*recurse=*/true)) {
    if (!seen.insert(b.value.unsafeGetTensorImpl()).second) continue;
    const auto parts = split_dots(b.name);
    owner_of(root, parts).register_buffer(parts.back(), shared_or_meta(b.value, options));
  }
}

}  // namespace vtla::torchscript
