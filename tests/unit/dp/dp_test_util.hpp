#pragma once
// Helpers shared by the Diffusion Policy plugin tests.
#include <gtest/gtest.h>

#include <string>

#include <torch/nn/module.h>
#include <torch/types.h>

namespace vtla::test {

// Every trainable parameter got a defined, finite, non-zero gradient.
inline void expect_grad_everywhere(const torch::nn::Module& m) {
  size_t n = 0;
  for (const auto& p : m.named_parameters()) {
    if (!p.value().requires_grad()) continue;
    ++n;
    const torch::Tensor& g = p.value().grad();
    ASSERT_TRUE(g.defined()) << p.key() << " has no gradient";
    EXPECT_TRUE(torch::isfinite(g).all().item<bool>()) << p.key();
    EXPECT_GT(g.abs().sum().item<double>(), 0.0) << p.key() << " has an all-zero gradient";
  }
  EXPECT_GT(n, 0u);
}

inline void expect_all_frozen(const torch::nn::Module& m) {
  for (const auto& p : m.named_parameters()) EXPECT_FALSE(p.value().requires_grad()) << p.key();
}

}  // namespace vtla::test
