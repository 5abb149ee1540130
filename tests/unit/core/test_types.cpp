#include <gtest/gtest.h>
#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

TEST(Observation, BatchSizeAndKeyLookup) {
  vtla::Observation obs;
  obs.images["images/base"] = torch::zeros({2, 8, 8, 3}, torch::kUInt8);
  obs.tactile["tactile/gripper"] = torch::zeros({2, 104, 3});
  obs.state = torch::zeros({2, 10});
  obs.prompt = {"pick up the can", "pick up the can"};
  EXPECT_EQ(obs.batch_size(), 2);
  EXPECT_TRUE(obs.has("tactile/gripper"));
  EXPECT_EQ(obs.tensor("state").size(1), 10);
  try {
    obs.tensor("images/wrist");
    FAIL();
  } catch (const vtla::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no tensor 'images/wrist' (present: images/base, tactile/gripper, state, prompt)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Observation, InconsistentBatchIsAnErrorNamingBothKeys) {
  vtla::Observation obs;
  obs.images["images/base"] = torch::zeros({2, 8, 8, 3});
  obs.state = torch::zeros({3, 10});
  try {
    obs.batch_size();
    FAIL();
  } catch (const vtla::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'state' [3, 10] differs from 'images/base'"), std::string::npos) << e.what();
  }
}

TEST(Tokens, CheckNamesSourceAndShapes) {
  vtla::Tokens t;
  t.source = "encoder.vit(images/base)";
  t.x = torch::zeros({2, 5, 4});
  t.valid = torch::ones({2, 5}, torch::kBool);
  t.ar = torch::zeros({5}, torch::kInt32);
  EXPECT_NO_THROW(t.check());
  t.ar = torch::zeros({4}, torch::kInt32);
  try {
    t.check();
    FAIL();
  } catch (const vtla::Error& e) {
    EXPECT_STREQ(e.what(), "tokens from 'encoder.vit(images/base)': ar must be [N] = [5], got [4]");
  }
}
