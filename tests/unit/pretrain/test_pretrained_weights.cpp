// Loading a pretrained tower into a block (vtla/policy/pretrained_weights.hpp): adapters the file
// lacks stay fresh, adapters the block lacks are left out, anything else is a wrong architecture
// named tensor by tensor; the same rule nested in encoder.dual.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "error_of.hpp"
#include "plugin_fixture.hpp"
#include "vtla/policy/pretrained_weights.hpp"

using vtla::test::error_of;
using vtla::test::make;

namespace {

std::string vit(const std::string& extra, int64_t depth = 2) {
  return "type: encoder.vit\nflavour: tac\ninputs: [tactile/gripper]\nimage_size: 32\npatch_size: 8\nwidth: 32\ndepth: " +
         std::to_string(depth) + "\nheads: 2\nmlp_dim: 64\n" + extra;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

}  // namespace

TEST(PretrainedWeights, AdaptersTheFileLacksStayFreshAndTheTrunkLoads) {
  // A tower without projection or sensor tokens (a CLIP tower) into a tac block with a projection.
  auto tower = make<vtla::Encoder>("type: encoder.vit\nflavour: clip\ninputs: [image]\nimage_size: 32\npatch_size: 8\nwidth: 32\n"
                                   "depth: 2\nheads: 2\nmlp_dim: 64\npooling: cls\n",
                                   vtla::test::cpu_build(7));
  auto block = make<vtla::Encoder>(vit("projection: 16\n"));
  const torch::Tensor proj_before = block->state_dict().at("proj.weight").clone();
  const vtla::PretrainedLoad r = vtla::load_pretrained_encoder(*block, tower->state_dict(), "tower.safetensors");
  EXPECT_TRUE(contains(r.fresh_adapters, "proj.weight"));
  EXPECT_TRUE(contains(r.fresh_adapters, "sensor_tokens"));
  EXPECT_TRUE(r.left_out.empty());
  EXPECT_TRUE(torch::equal(block->state_dict().at("blocks.1.mlp.fc2.weight"), tower->state_dict().at("blocks.1.mlp.fc2.weight")));
  EXPECT_TRUE(torch::equal(block->state_dict().at("proj.weight"), proj_before));
}

TEST(PretrainedWeights, AdaptersTheBlockLacksOrShapesOtherwiseAreLeftOut) {
  auto tower = make<vtla::Encoder>(vit("pooling: map\nprojection: 24\n"), vtla::test::cpu_build(3));
  auto block = make<vtla::Encoder>(vit("projection: 16\n"));
  const vtla::PretrainedLoad r = vtla::load_pretrained_encoder(*block, tower->state_dict(), "tower.safetensors");
  EXPECT_TRUE(contains(r.left_out, "head.probe"));
  EXPECT_TRUE(contains(r.left_out, "proj.weight"));  // [24, 32] for a [16, 32] projection
  EXPECT_TRUE(torch::equal(block->state_dict().at("sensor_tokens"), tower->state_dict().at("sensor_tokens")));
}

TEST(PretrainedWeights, AWrongArchitectureNamesMissingAndUnexpectedTensors) {
  auto shallow = make<vtla::Encoder>(vit("", 1));
  auto block = make<vtla::Encoder>(vit(""));
  vtla::TensorMap t = shallow->state_dict();
  t["blocks.0.extra.weight"] = torch::zeros({2});
  const std::string e = error_of([&] { vtla::load_pretrained_encoder(*block, t, "shallow.safetensors"); });
  EXPECT_NE(e.find("shallow.safetensors"), std::string::npos) << e;
  EXPECT_NE(e.find("wrong architecture"), std::string::npos) << e;
  EXPECT_NE(e.find("missing blocks.1."), std::string::npos) << e;
  EXPECT_NE(e.find("unexpected blocks.0.extra.weight"), std::string::npos) << e;
  // A trunk tensor of another shape is an error naming it (not an adapter to leave out).
  auto wide = make<vtla::Encoder>("type: encoder.vit\nflavour: tac\ninputs: [tactile/gripper]\nimage_size: 32\npatch_size: 8\n"
                                  "width: 64\ndepth: 2\nheads: 2\nmlp_dim: 64\n");
  EXPECT_NE(error_of([&] { vtla::load_pretrained_encoder(*block, wide->state_dict(), "wide.safetensors"); }).find("wide.safetensors"),
            std::string::npos);
}

TEST(PretrainedWeights, NestedInADualEncoderOnlyTheChildIsChecked) {
  auto dual = make<vtla::Encoder>("type: encoder.dual\nencoders:\n  - " + std::string("{type: encoder.vit, flavour: siglip, inputs: [tactile/gripper], "
                                  "image_size: 32, patch_size: 8, width: 32, depth: 1, heads: 2, mlp_dim: 64, projection: 16}\n") +
                                  "  - {type: encoder.vit, flavour: tac, inputs: [tactile/gripper], image_size: 32, patch_size: 8, "
                                  "width: 32, depth: 2, heads: 2, mlp_dim: 64, projection: 16}\n");
  auto tower = make<vtla::Encoder>(vit(""), vtla::test::cpu_build(9));
  vtla::TensorMap prefixed;
  for (auto& [k, v] : tower->state_dict()) prefixed["encoders.1." + k] = v;
  const vtla::PretrainedLoad r = vtla::load_pretrained_encoder(*dual, prefixed, "sa_vit.safetensors", "encoders.1.");
  EXPECT_TRUE(contains(r.fresh_adapters, "encoders.1.proj.weight"));
  EXPECT_TRUE(torch::equal(dual->state_dict().at("encoders.1.pos_embed"), tower->state_dict().at("pos_embed")));
}
