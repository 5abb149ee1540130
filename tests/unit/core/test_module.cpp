// vtla::Module: state dicts, strict loading (shape errors name the key), dtype conversion on load,
// parameter counting on the meta device.
#include <gtest/gtest.h>

#include "error_of.hpp"
#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/module.hpp"

namespace {

struct Block : vtla::Module {
  explicit Block(const torch::TensorOptions& o) : vtla::Module("Block") {
    weight = register_parameter("weight", torch::zeros({3, 2}, o));
    bias = register_parameter("bias", torch::zeros({3}, o), /*requires_grad=*/false);
    register_buffer("scale", torch::ones({1}, o));
  }
  torch::Tensor weight, bias;
};

struct Net : vtla::Module {
  explicit Net(const torch::TensorOptions& o = {}) : vtla::Module("Net") {
    a = register_module("a", std::make_shared<Block>(o));
    b = register_module("b", std::make_shared<Block>(o));
  }
  std::shared_ptr<Block> a, b;
};

}  // namespace

using vtla::test::error_of;

TEST(Module, StateDictHasDottedNamesOfParametersAndBuffers) {
  Net net;
  auto sd = net.state_dict();
  std::vector<std::string> names;
  for (const auto& [k, v] : sd) names.push_back(k);
  EXPECT_EQ(names, (std::vector<std::string>{"a.bias", "a.scale", "a.weight", "b.bias", "b.scale", "b.weight"}));
}

TEST(Module, LoadConvertsDtypeAndCopiesValues) {
  Net net;
  auto sd = net.state_dict();
  vtla::TensorMap src;
  for (const auto& [k, v] : sd) src[k] = torch::full(v.sizes(), 1.5, torch::kFloat64);
  auto report = net.load_state_dict(src);
  EXPECT_EQ(report.loaded.size(), 6u);
  EXPECT_EQ(net.a->weight.scalar_type(), torch::kFloat32);
  EXPECT_FLOAT_EQ(net.b->weight[2][1].item<float>(), 1.5f);
}

TEST(Module, ShapeMismatchNamesKeyAndBothShapesAndLoadsNothing) {
  Net net;
  vtla::TensorMap src = net.state_dict();
  for (auto& [k, v] : src) v = torch::full(v.sizes(), 7.0);
  src["b.weight"] = torch::zeros({2, 3});
  std::string msg = error_of([&] { net.load_state_dict(src); });
  EXPECT_NE(msg.find("'b.weight'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("module has [3, 2], source has [2, 3]"), std::string::npos) << msg;
  EXPECT_FLOAT_EQ(net.a->weight[0][0].item<float>(), 0.0f);  // nothing was copied
}

TEST(Module, StrictListsMissingAndUnexpectedKeys) {
  Net net;
  vtla::TensorMap src = net.state_dict();
  src.erase("a.bias");
  src["c.weight"] = torch::zeros({1});
  std::string msg = error_of([&] { net.load_state_dict(src); });
  EXPECT_NE(msg.find("missing a.bias"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unexpected c.weight"), std::string::npos) << msg;
  auto report = net.load_state_dict(src, /*strict=*/false);
  EXPECT_EQ(report.missing, std::vector<std::string>{"a.bias"});
  EXPECT_EQ(report.unexpected, std::vector<std::string>{"c.weight"});
  EXPECT_EQ(report.loaded.size(), 5u);
}

TEST(Module, CountsParametersOnMetaWithoutAllocating) {
  Net net(torch::TensorOptions().device(torch::kMeta));
  EXPECT_TRUE(net.a->weight.is_meta());
  EXPECT_EQ(net.parameter_count(), 2 * (6 + 3));
  EXPECT_EQ(net.parameter_count(/*trainable_only=*/true), 2 * 6);
}

TEST(Module, TrainEvalIsTorchs) {
  Net net;
  net.eval();
  EXPECT_FALSE(net.is_training());
  EXPECT_FALSE(net.a->is_training());
  net.train();
  EXPECT_TRUE(net.b->is_training());
}
