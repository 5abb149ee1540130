// WeightMap rules (strip_prefix, rename with groups, skip, require_all, collisions), and the
// example rule files in configs/weight_maps/ — read here with yaml-cpp directly so the rule engine
// is tested without config.cpp; test_weight_map_yaml.cpp covers WeightMap::from_yaml itself.
#include <yaml-cpp/yaml.h>

#include <torch/types.h>

#include "st_test_util.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/core/weight_map.hpp"

namespace vtla::test {
namespace {

TensorMap tensors(const std::vector<std::string>& names) {
  TensorMap m;
  float v = 0;
  for (const auto& n : names) m[n] = torch::full({1}, v++);
  return m;
}

TEST(WeightMap, IdentityByDefault) {
  WeightMap m;
  EXPECT_EQ(m.apply(std::string("a.b")), "a.b");
  TensorMap in = tensors({"x", "y.z"});
  TensorMap out = m.apply(in);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out.at("y.z").is_same(in.at("y.z"))) << "tensors are shared, not copied";
}

TEST(WeightMap, StripsTheFirstMatchingPrefixOnly) {
  WeightMap m = WeightMap::from_rules({"model.", "model.model.", "policy."}, {});
  EXPECT_EQ(m.apply(std::string("model.layers.0.w")), "layers.0.w");
  EXPECT_EQ(m.apply(std::string("model.model.x")), "model.x") << "first listed prefix wins, once";
  EXPECT_EQ(m.apply(std::string("policy.model.x")), "model.x");
  EXPECT_EQ(m.apply(std::string("other.model.x")), "other.model.x") << "prefix, not substring";
}

TEST(WeightMap, RenamesWithGroupsInOrder) {
  WeightMap m = WeightMap::from_rules(
      {"vision_model."},
      {{R"(^encoder\.layers\.(\d+)\.self_attn\.(q|k|v)_proj\.)", "blocks.$1.attn.$2."},
       {R"(^encoder\.layers\.(\d+)\.layer_norm(\d)\.)", "blocks.$1.norm$2."},
       {R"(\.attn\.q\.)", ".attn.query."},  // applied to the result of the earlier rules
       {R"(_)", "-"}});                     // every match is replaced, like re.sub
  EXPECT_EQ(m.apply(std::string("vision_model.encoder.layers.11.self_attn.q_proj.weight")), "blocks.11.attn.query.weight");
  EXPECT_EQ(m.apply(std::string("vision_model.encoder.layers.3.self_attn.v_proj.bias")), "blocks.3.attn.v.bias");
  EXPECT_EQ(m.apply(std::string("vision_model.encoder.layers.0.layer_norm2.weight")), "blocks.0.norm2.weight");
  EXPECT_EQ(m.apply(std::string("a_b_c")), "a-b-c");
}

TEST(WeightMap, SkipsMatchSourceNames) {
  WeightMap m = WeightMap::from_rules({"model."}, {}, {R"(^model\.text_)", R"(\.num_batches_tracked$)"});
  EXPECT_EQ(m.apply(std::string("model.text_model.w")), std::nullopt);
  EXPECT_EQ(m.apply(std::string("model.bn.num_batches_tracked")), std::nullopt);
  EXPECT_EQ(m.apply(std::string("model.vision.w")), "vision.w");
  TensorMap out = m.apply(tensors({"model.text_a", "model.vision.w", "model.bn.num_batches_tracked"}));
  EXPECT_EQ(out.size(), 1u);
  EXPECT_TRUE(out.count("vision.w"));
}

TEST(WeightMap, CollisionsNameBothSources) {
  WeightMap m = WeightMap::from_rules({"a.", "b."}, {});
  expect_error([&] { m.apply(tensors({"a.w", "b.w"})); }, {"'a.w'", "'b.w'", "both map to 'w'"});
  WeightMap r = WeightMap::from_rules({}, {{R"(^(enc|encoder)\.)", "e."}});
  expect_error([&] { r.apply(tensors({"enc.x", "encoder.x"})); }, {"'enc.x'", "'encoder.x'", "'e.x'"});
}

TEST(WeightMap, RequireAllListsUnmatchedNames) {
  WeightMap m = WeightMap::from_rules({"model."}, {{"^head\\.", "action_head."}}, {"^ema\\."}, true);
  EXPECT_EQ(m.apply(std::string("head.w")), "action_head.w");
  EXPECT_EQ(m.apply(std::string("ema.w")), std::nullopt) << "skipped names need no rule";
  expect_error([&] { m.apply(std::string("stray.w")); }, {"'stray.w'", "require_all"});
  expect_error([&] { m.apply(tensors({"model.a", "stray.w", "other", "ema.x"})); },
               {"2 tensor(s) not matched", "'other'", "'stray.w'"});
  EXPECT_EQ(m.apply(tensors({"model.a", "head.b", "ema.c"})).size(), 2u);
  // A rename whose pattern matches but leaves the name as it was does not count as a match.
  WeightMap same = WeightMap::from_rules({}, {{"^x$", "x"}}, {}, true);
  expect_error([&] { same.apply(std::string("x")); }, {"require_all"});
}

TEST(WeightMap, BadRulesAreErrors) {
  expect_error([] { WeightMap::from_rules({}, {{"(unclosed", "x"}}); }, {"'(unclosed'", "not a valid regex"});
  expect_error([] { WeightMap::from_rules({}, {}, {"[z-a]"}); }, {"skip pattern '[z-a]'"});
  expect_error([] { WeightMap::from_rules({""}, {}); }, {"strip_prefix", "empty"});
  WeightMap m = WeightMap::from_rules({"w"}, {});
  expect_error([&] { m.apply(std::string("w")); }, {"tensor 'w' maps to an empty name"});
}

TEST(WeightMap, MapsALoadedCheckpoint) {
  TensorMap m = WeightMap::from_rules({"model."}, {{R"(^layers\.(\d+)\.)", "blocks.$1."}})
                    .apply(load_tensors(std::string(VTLA_FIXTURES_DIR) + "/safetensors/numpy_written.safetensors"));
  EXPECT_TRUE(m.count("blocks.0.weight"));
  EXPECT_EQ(m.at("blocks.0.weight").sizes(), (std::vector<int64_t>{2, 3, 4}));
  EXPECT_TRUE(m.count("f16"));
}

// The shipped example rule files, read with yaml-cpp into from_rules (the same keys from_yaml takes).
WeightMap example(const std::string& file) {
  YAML::Node n = YAML::LoadFile(std::string(VTLA_SOURCE_DIR) + "/configs/weight_maps/" + file);
  auto list = [&](const char* key) {
    std::vector<std::string> out;
    if (!n[key]) return out;
    if (n[key].IsScalar()) return std::vector<std::string>{n[key].as<std::string>()};
    for (const auto& e : n[key]) out.push_back(e.as<std::string>());
    return out;
  };
  std::vector<RenameRule> rename;
  for (const auto& r : n["rename"]) rename.push_back({r["from"].as<std::string>(), r["to"].as<std::string>()});
  for (const auto& kv : n) {
    const auto k = kv.first.as<std::string>();
    EXPECT_TRUE(k == "description" || k == "strip_prefix" || k == "rename" || k == "skip" || k == "require_all")
        << file << ": " << k;
  }
  return WeightMap::from_rules(list("strip_prefix"), rename, list("skip"), n["require_all"] && n["require_all"].as<bool>());
}

TEST(WeightMapExamples, HfClipVision) {
  WeightMap m = example("hf_clip_vision.yaml");
  EXPECT_EQ(m.apply(std::string("vision_model.encoder.layers.7.self_attn.q_proj.weight")), "blocks.7.attn.q.weight");
  EXPECT_EQ(m.apply(std::string("vision_model.encoder.layers.7.self_attn.out_proj.bias")), "blocks.7.attn.proj.bias");
  EXPECT_EQ(m.apply(std::string("vision_model.encoder.layers.0.mlp.fc1.weight")), "blocks.0.mlp.fc1.weight");
  EXPECT_EQ(m.apply(std::string("vision_model.encoder.layers.0.layer_norm1.weight")), "blocks.0.norm1.weight");
  EXPECT_EQ(m.apply(std::string("vision_model.embeddings.patch_embedding.weight")), "patch_embed.weight");
  EXPECT_EQ(m.apply(std::string("vision_model.pre_layrnorm.bias")), "pre_norm.bias");
  EXPECT_EQ(m.apply(std::string("vision_model.embeddings.position_embedding.weight")), "pos_embed");
  EXPECT_EQ(m.apply(std::string("vision_model.embeddings.class_embedding")), "cls_token");
  EXPECT_EQ(m.apply(std::string("visual_projection.weight")), "proj.weight");
  EXPECT_EQ(m.apply(std::string("text_model.encoder.layers.0.mlp.fc1.weight")), std::nullopt);
  EXPECT_EQ(m.apply(std::string("vision_model.embeddings.position_ids")), std::nullopt);
  expect_error([&] { m.apply(std::string("unknown.weight")); }, {"require_all"});
  expect_error([&] { m.apply(std::string("vision_model.new_thing.weight")); }, {"require_all"});
}

TEST(WeightMapExamples, LerobotPi0) {
  WeightMap m = example("lerobot_pi0.yaml");
  EXPECT_EQ(m.apply(std::string("model.action_in_proj.weight")), "action_in_proj.weight");
  EXPECT_EQ(m.apply(std::string("model.paligemma_with_expert.gemma_expert.model.layers.0.mlp.up_proj.weight")),
            "paligemma_with_expert.gemma_expert.model.layers.0.mlp.up_proj.weight");
  EXPECT_EQ(m.apply(std::string("normalize_inputs.buffer_observation_state.mean")), std::nullopt);
  expect_error([&] { m.apply(std::string("stray.weight")); }, {"require_all"});
}

}  // namespace
}  // namespace vtla::test
