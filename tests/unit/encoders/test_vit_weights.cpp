// encoder.vit load_weights: its own names round-trip; HF CLIP, HF SigLIP and torchvision layouts
// (the parity fixtures) load directly and through configs/weight_maps/*.yaml to the same weights;
// a missing, extra or wrong-shape tensor is an Error naming the checkpoint tensor (and shapes).
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "encoder_test_util.hpp"
#include "error_of.hpp"
#include "plugin_fixture.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/core/weight_map.hpp"

using vtla::Encoder;
using vtla::TensorMap;
using vtla::test::error_of;
using vtla::test::make;
using vtla::test::tiny_vit;

namespace {

TensorMap fixture(const std::string& name) {
  return vtla::load_tensors(std::string(VTLA_FIXTURES_DIR) + "/parity/vit/" + name + "_weights.safetensors");
}
vtla::WeightMap weight_map(const std::string& file) {
  return vtla::WeightMap::from_yaml_file(std::string(VTLA_SOURCE_DIR) + "/configs/weight_maps/" + file);
}

struct Layout {
  std::string fixture, block, map, some_tensor, its_sdk_name;
};

const Layout kLayouts[] = {
    {"clip", tiny_vit("clip", "projection: 16\n"), "hf_clip_vision.yaml",
     "vision_model.encoder.layers.1.mlp.fc1.weight", "blocks.1.mlp.fc1.weight"},
    {"siglip_map", tiny_vit("siglip", "pooling: map\nprojection: 48\n"), "hf_siglip_vision.yaml",
     "vision_model.head.attention.in_proj_weight", "head.attention.in_proj_weight"},
    {"torchvision", tiny_vit("clip", "activation: gelu\npre_norm: false\nlayer_norm_eps: 1e-6\npatch_bias: true\n"),
     "torchvision_vit.yaml", "encoder.pos_embedding", "pos_embed"},
};

void expect_same_weights(Encoder& a, Encoder& b) {
  TensorMap sa = a.state_dict(), sb = b.state_dict();
  ASSERT_EQ(sa.size(), sb.size());
  for (const auto& [name, t] : sa) EXPECT_TRUE(torch::equal(t, sb.at(name))) << name;
}

}  // namespace

TEST(VitWeights, OwnNamesRoundTrip) {
  auto a = make<Encoder>(tiny_vit("tac", "pooling: map\nprojection: 8\n"), vtla::test::cpu_build(1));
  auto b = make<Encoder>(tiny_vit("tac", "pooling: map\nprojection: 8\n"), vtla::test::cpu_build(2));
  EXPECT_FALSE(torch::equal(a->state_dict().at("pos_embed"), b->state_dict().at("pos_embed")));  // seeds differ
  vtla::LoadReport r = b->load_weights(a->state_dict());
  EXPECT_EQ(r.loaded.size(), a->state_dict().size());
  expect_same_weights(*a, *b);
  vtla::Observation obs = vtla::test::tiny_obs();
  EXPECT_TRUE(torch::equal(a->encode(obs).x, b->encode(obs).x));
}

TEST(VitWeights, ForeignLayoutsLoadDirectlyAndThroughTheirWeightMaps) {
  for (const Layout& l : kLayouts) {
    SCOPED_TRACE(l.fixture);
    TensorMap file = fixture(l.fixture);
    ASSERT_TRUE(file.count(l.some_tensor));
    auto direct = make<Encoder>(l.block, vtla::test::cpu_build(1));
    vtla::LoadReport r = direct->load_weights(file);
    EXPECT_TRUE(r.missing.empty());
    EXPECT_TRUE(torch::equal(direct->state_dict().at(l.its_sdk_name), file.at(l.some_tensor).reshape(
                                                                          direct->state_dict().at(l.its_sdk_name).sizes())));
    auto mapped = make<Encoder>(l.block, vtla::test::cpu_build(2));
    mapped->load_weights(weight_map(l.map).apply(file));
    expect_same_weights(*direct, *mapped);
  }
}

TEST(VitWeights, MissingExtraAndWrongShapeTensorsAreNamed) {
  for (const Layout& l : kLayouts) {
    SCOPED_TRACE(l.fixture);
    auto enc = make<Encoder>(l.block);
    TensorMap file = fixture(l.fixture);

    TensorMap missing = file;
    missing.erase(l.some_tensor);
    std::string e = error_of([&] { enc->load_weights(missing); });
    EXPECT_NE(e.find("missing"), std::string::npos) << e;
    EXPECT_NE(e.find(l.its_sdk_name), std::string::npos) << e;
    vtla::LoadReport r = enc->load_weights(missing, /*strict=*/false);
    EXPECT_EQ(r.missing, std::vector<std::string>{l.its_sdk_name});

    TensorMap extra = file;
    extra["vision_model.encoder.layers.9.mlp.fc1.weight"] = torch::zeros({64, 32});
    e = error_of([&] { enc->load_weights(extra); });
    EXPECT_NE(e.find("unexpected"), std::string::npos) << e;
    EXPECT_NE(e.find("vision_model.encoder.layers.9.mlp.fc1.weight"), std::string::npos) << e;

    TensorMap wrong = file;
    wrong[l.some_tensor] = torch::zeros({7, 5});
    e = error_of([&] { enc->load_weights(wrong); });
    EXPECT_NE(e.find("'" + l.some_tensor + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("[7, 5]"), std::string::npos) << e;
    EXPECT_NE(e.find(vtla::shape_string(vtla::shape_of(enc->state_dict().at(l.its_sdk_name)))), std::string::npos) << e;
  }
}

TEST(VitWeights, FusedQkvIsSplitAndCheckedBeforeCopying) {
  auto enc = make<Encoder>(tiny_vit("clip", "activation: gelu\npre_norm: false\nlayer_norm_eps: 1e-6\npatch_bias: true\n"));
  TensorMap file = fixture("torchvision");
  const std::string fused = "encoder.layers.encoder_layer_1.self_attention.in_proj_weight";
  enc->load_weights(file);
  EXPECT_TRUE(torch::equal(enc->state_dict().at("blocks.1.attn.k.weight"), file.at(fused).chunk(3, 0)[1]));
  TensorMap wrong = file;
  wrong[fused] = torch::zeros({64, 32});
  const torch::Tensor before = enc->state_dict().at("blocks.0.attn.q.weight").clone();
  const std::string e = error_of([&] { enc->load_weights(wrong); });
  EXPECT_NE(e.find(fused), std::string::npos) << e;
  EXPECT_NE(e.find("[96, 32]"), std::string::npos) << e;
  EXPECT_TRUE(torch::equal(before, enc->state_dict().at("blocks.0.attn.q.weight")));  // nothing copied
}
