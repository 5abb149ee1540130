#include <gtest/gtest.h>

#include "vtla/core/error.hpp"

TEST(Error, RendersContextOutermostFirst) {
  vtla::Error e("weights.safetensors", "tensor 'w' has shape [2, 3]");
  EXPECT_STREQ(e.what(), "weights.safetensors: tensor 'w' has shape [2, 3]");
  vtla::Error outer = e.with_context("loading policy");
  EXPECT_STREQ(outer.what(), "loading policy: weights.safetensors: tensor 'w' has shape [2, 3]");
  ASSERT_EQ(outer.context().size(), 2u);
  EXPECT_EQ(outer.context()[0], "loading policy");
  EXPECT_EQ(outer.message(), "tensor 'w' has shape [2, 3]");
}

TEST(Error, ShapeString) {
  EXPECT_EQ(vtla::shape_string({}), "[]");
  EXPECT_EQ(vtla::shape_string({2, 3, 4}), "[2, 3, 4]");
}
