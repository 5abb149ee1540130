// encoder.dual: children built through the host with their own seeds, tokens concatenated,
// encoders.<i>.* names, widths checked, load_weights delegated by prefix.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "encoder_test_util.hpp"
#include "error_of.hpp"
#include "plugin_fixture.hpp"

using vtla::Encoder;
using vtla::test::error_of;
using vtla::test::make;

namespace {

// The OmniVTLA shape, tiny: [SigLIP, CLIP-arch tactile ViT] on the tactile image.
std::string dual(const std::string& second_extra = "projection: 32\n") {
  auto child = [](const std::string& flavour, const std::string& extra) {
    std::string block = "  - type: encoder.vit\n    flavour: " + flavour +
                        "\n    inputs: [tactile/gripper]\n    image_size: 32\n    patch_size: 8\n    width: 32\n"
                        "    depth: 1\n    heads: 2\n";
    std::string indented;
    for (size_t s = 0, e; s < extra.size(); s = e + 1) {
      e = extra.find('\n', s);
      indented += "    " + extra.substr(s, e - s) + "\n";
    }
    return block + indented;
  };
  return "type: encoder.dual\nencoders:\n" + child("siglip", "") + child("tac", second_extra);
}

}  // namespace

TEST(Dual, ConcatenatesChildTokensAndPrefixesNames) {
  auto enc = make<Encoder>(dual());
  EXPECT_EQ(enc->input_keys(), std::vector<std::string>{"tactile/gripper"});
  EXPECT_EQ(enc->output_width(), 32);
  vtla::Observation obs = vtla::test::tiny_obs();
  vtla::Tokens t = enc->encode(obs);
  t.check();
  EXPECT_EQ(vtla::shape_of(t.x), (std::vector<int64_t>{2, 16 + (1 + 5 + 16), 32}));
  EXPECT_NE(t.source.find("encoder.dual"), std::string::npos);
  auto sd = enc->state_dict();
  EXPECT_TRUE(sd.count("encoders.0.blocks.0.attn.q.weight"));
  EXPECT_TRUE(sd.count("encoders.1.sensor_tokens"));
  EXPECT_TRUE(sd.count("encoders.1.proj.weight"));

  // The first child's tokens are exactly what that child gives alone with the same weights.
  auto siglip = make<Encoder>("type: encoder.vit\nflavour: siglip\ninputs: [tactile/gripper]\nimage_size: 32\n"
                              "patch_size: 8\nwidth: 32\ndepth: 1\nheads: 2\n");
  vtla::TensorMap part;
  for (const auto& [name, v] : sd)
    if (name.rfind("encoders.0.", 0) == 0) part[name.substr(11)] = v;
  siglip->load_weights(part);
  EXPECT_LT(vtla::test::max_abs(siglip->encode(obs).x, t.x.narrow(1, 0, 16)), 1e-6);
}

TEST(Dual, ChildrenGetSeedsOfTheirOwn) {
  auto a = make<Encoder>(dual("projection: 32\n"), vtla::test::cpu_build(3));
  auto sd = a->state_dict();
  EXPECT_FALSE(torch::equal(sd.at("encoders.0.blocks.0.attn.q.weight"), sd.at("encoders.1.blocks.0.attn.q.weight")));
  auto b = make<Encoder>(dual("projection: 32\n"), vtla::test::cpu_build(3));
  EXPECT_TRUE(torch::equal(sd.at("encoders.1.pos_embed"), b->state_dict().at("encoders.1.pos_embed")));
}

TEST(Dual, MismatchedWidthsNameBoth) {
  const std::string e = error_of([&] { make<Encoder>(dual("projection: 48\n")); });
  EXPECT_NE(e.find("48"), std::string::npos) << e;
  EXPECT_NE(e.find("32"), std::string::npos) << e;
  EXPECT_NE(e.find("encoders.1"), std::string::npos) << e;
}

TEST(Dual, LoadWeightsDelegatesByPrefix) {
  auto a = make<Encoder>(dual(), vtla::test::cpu_build(1));
  auto b = make<Encoder>(dual(), vtla::test::cpu_build(2));
  vtla::LoadReport r = b->load_weights(a->state_dict());
  EXPECT_EQ(r.loaded.size(), a->state_dict().size());
  for (const auto& [name, v] : a->state_dict()) EXPECT_TRUE(torch::equal(v, b->state_dict().at(name))) << name;

  vtla::TensorMap bad = a->state_dict();
  bad["encoders.2.pos_embed"] = torch::zeros({1});
  EXPECT_NE(error_of([&] { b->load_weights(bad); }).find("encoders.2.pos_embed"), std::string::npos);
  bad = a->state_dict();
  bad.erase("encoders.1.sensor_tokens");
  const std::string e = error_of([&] { b->load_weights(bad); });
  EXPECT_NE(e.find("encoders.1"), std::string::npos) << e;
  EXPECT_NE(e.find("sensor_tokens"), std::string::npos) << e;
}

TEST(Dual, MetaConstructionCountsBothChildren) {
  auto cpu = make<Encoder>(dual());
  auto meta = make<Encoder>(dual(), vtla::test::cpu_build(0, true));
  EXPECT_EQ(meta->parameter_count(), cpu->parameter_count());
  auto one = make<Encoder>("type: encoder.vit\nflavour: siglip\ninputs: [tactile/gripper]\nimage_size: 32\n"
                           "patch_size: 8\nwidth: 32\ndepth: 1\nheads: 2\n");
  EXPECT_GT(cpu->parameter_count(), one->parameter_count());
}
