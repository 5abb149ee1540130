// WeightMap::from_yaml (weight_map_yaml.cpp) over vtla::ConfigNode: the shipped example files,
// and errors that carry the YAML file:line. Built only once core/src/config.cpp exists.
#include <gtest/gtest.h>

#include "st_test_util.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/weight_map.hpp"

namespace vtla::test {
namespace {

const std::string kMaps = std::string(VTLA_SOURCE_DIR) + "/configs/weight_maps/";

TEST(WeightMapYaml, ExampleFilesLoad) {
  WeightMap clip = WeightMap::from_yaml_file(kMaps + "hf_clip_vision.yaml");
  EXPECT_TRUE(clip.require_all());
  EXPECT_EQ(clip.apply(std::string("vision_model.encoder.layers.2.self_attn.k_proj.weight")), "blocks.2.attn.k.weight");
  EXPECT_EQ(clip.apply(std::string("text_model.embeddings.token_embedding.weight")), std::nullopt);
  WeightMap pi0 = WeightMap::from_yaml_file(kMaps + "lerobot_pi0.yaml");
  EXPECT_EQ(pi0.strip_prefixes(), std::vector<std::string>{"model."});
  EXPECT_EQ(pi0.apply(std::string("model.state_proj.weight")), "state_proj.weight");
}

TEST(WeightMapYaml, ScalarOrListAndAllKeys) {
  WeightMap m = WeightMap::from_yaml(parse_yaml(
      "strip_prefix: a.\n"
      "skip: '^tmp'\n"
      "rename:\n"
      "  - {from: '^l(\\d+)\\.', to: 'layers.$1.'}\n"
      "require_all: yes\n",
      "inline.yaml"));
  EXPECT_EQ(m.apply(std::string("a.l3.w")), "layers.3.w");
  EXPECT_EQ(m.apply(std::string("tmp.x")), std::nullopt);
  EXPECT_TRUE(m.require_all());
}

TEST(WeightMapYaml, ErrorsCarryTheLocation) {
  expect_error([] { WeightMap::from_yaml(parse_yaml("strip_prefix: [a.]\nrenames: []\n", "m.yaml")); },
               {"m.yaml:2", "unknown weight map key 'renames'", "allowed:"});
  expect_error([] { WeightMap::from_yaml(parse_yaml("rename:\n  - {from: x}\n", "m.yaml")); },
               {"m.yaml:2", "exactly the keys 'from' and 'to'"});
  expect_error([] { WeightMap::from_yaml(parse_yaml("rename:\n  - {from: '(', to: x}\n", "m.yaml")); },
               {"m.yaml", "not a valid regex"});
  expect_error([] { WeightMap::from_yaml(parse_yaml("skip: {a: 1}\n", "m.yaml")); },
               {"m.yaml:1", "'skip' must be a string or a list"});
  expect_error([] { WeightMap::from_yaml(parse_yaml("- a\n", "m.yaml")); }, {"m.yaml", "must be a YAML map"});
}

}  // namespace
}  // namespace vtla::test
