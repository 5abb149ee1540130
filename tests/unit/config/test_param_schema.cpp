// check_params: unknown keys, types, ranges, choices, required keys, defaults, nested components.
#include "config_test_util.hpp"
#include "vtla/core/param_schema.hpp"

namespace vtla {
namespace {

using test::error_of;
using test::fixture;

constexpr VtlaParamSpec kEncoderParams[] = {
    Param("width", "int").def("64").min(1).max(1024).doc("token width"),
    Param("depth", "int").required().doc("transformer layers"),
    Param("init", "choice").choices("scratch|pretrained-siglip|sa-vit").def("scratch"),
    Param("dropout", "float").def("0.0").min(0).max(1),
    Param("patch", "int_list").def("[14, 14]").min(1),
    Param("mean", "float_list"),
    Param("cameras", "string_list"),
    Param("name", "string"),
    Param("weights", "path"),
    Param("frozen", "bool").def("false"),
    Param("weight_map", "map"),
    Param("extra", "any"),
};
constexpr VtlaParamSpec kFusionParams[] = {
    Param("tactile", "component").required(),
    Param("others", "component_list").def("[]"),
    Param("gain", "float").def("1.0"),
};

ParamSchema encoder_schema() { return {"encoder.test", kEncoderParams, std::size(kEncoderParams)}; }
ParamSchema fusion_schema() { return {"fusion.test", kFusionParams, std::size(kFusionParams)}; }

std::optional<ParamSchema> lookup(const std::string& type) {
  if (type == "encoder.test") return encoder_schema();
  if (type == "fusion.test") return fusion_schema();
  return std::nullopt;
}

ConfigNode block(const std::string& text) { return parse_yaml(text, "p.yaml"); }

TEST(ParamSchema, FindAndNames) {
  const ParamSchema s = encoder_schema();
  ASSERT_NE(s.find("depth"), nullptr);
  EXPECT_STREQ(s.find("depth")->type, "int");
  EXPECT_EQ(s.find("nope"), nullptr);
  EXPECT_EQ(s.names().size(), std::size(kEncoderParams));
  EXPECT_EQ(s.names()[0], "width");
}

TEST(CheckParams, UnknownKeyPointsAtItsLineAndListsAllowedKeys) {
  const std::string path = fixture("schema_unknown_key.yaml");
  const ConfigNode enc = parse_yaml_file(path).at("encoder");
  EXPECT_EQ(error_of([&] { check_params(enc, encoder_schema()); }),
            path + ":5:3: unknown key 'widht' for encoder.test (did you mean 'width'?); allowed keys: width, depth, init, "
                   "dropout, patch, mean, cameras, name, weights, frozen, weight_map, extra");
}

TEST(CheckParams, UnknownKeyWithoutCloseMatchHasNoSuggestion) {
  const std::string msg = error_of([] { check_params(block("depth: 2\nzzzzzzzz: 1\n"), encoder_schema()); });
  EXPECT_EQ(msg.rfind("p.yaml:2:1: unknown key 'zzzzzzzz' for encoder.test; allowed keys: width,", 0), 0u) << msg;
}

TEST(CheckParams, WrongTypePointsAtTheValue) {
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\nwidth: wide\n"), encoder_schema()); }),
            "p.yaml:2:8: key 'width': expected int, got \"wide\"");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\nfrozen: 2\n"), encoder_schema()); }),
            "p.yaml:2:9: key 'frozen': expected bool (true/false/yes/no/on/off), got \"2\"");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\nmean: [0.5, x]\n"), encoder_schema()); }),
            "p.yaml:2:13: key 'mean[1]': expected float, got \"x\"");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\ncameras: front\n"), encoder_schema()); }),
            "p.yaml:2:10: key 'cameras': expected a list of strings, got \"front\"");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\nweight_map: [a]\n"), encoder_schema()); }),
            "p.yaml:2:13: key 'weight_map': expected a map, got a list of 1");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\nname: {a: 1}\n"), encoder_schema()); }),
            "p.yaml:2:7: key 'name': expected a string, got a map");
  EXPECT_EQ(error_of([] { check_params(block("- 1\n"), encoder_schema()); }),
            "p.yaml:1:1: expected a map of parameters for encoder.test, got a list of 1");
}

TEST(CheckParams, OutOfRangeNumbersAndListElements) {
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\nwidth: 0\n"), encoder_schema()); }),
            "p.yaml:2:8: key 'width': 0 is out of range: must be in [1, 1024]");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\ndropout: 1.5\n"), encoder_schema()); }),
            "p.yaml:2:10: key 'dropout': 1.5 is out of range: must be in [0, 1]");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\ndropout: .nan\n"), encoder_schema()); }),
            "p.yaml:2:10: key 'dropout': .nan is out of range: must be in [0, 1]");
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\npatch: [16, 0]\n"), encoder_schema()); }),
            "p.yaml:2:13: key 'patch[1]': 0 is out of range: must be >= 1");
}

TEST(CheckParams, BadChoiceListsTheChoices) {
  EXPECT_EQ(error_of([] { check_params(block("depth: 2\ninit: sa-vti\n"), encoder_schema()); }),
            "p.yaml:2:7: key 'init': 'sa-vti' is not one of: scratch, pretrained-siglip, sa-vit (did you mean 'sa-vit'?)");
}

TEST(CheckParams, MissingRequiredNamesKeyAndType) {
  EXPECT_EQ(error_of([] { check_params(block("width: 8\n"), encoder_schema()); }),
            "p.yaml:1:1: encoder.test: missing required key 'depth' (int: transformer layers)");
  EXPECT_EQ(error_of([] { check_params(block("depth: ~\n"), encoder_schema()); }),
            "p.yaml:1:1: encoder.test: missing required key 'depth' (int: transformer layers)");
}

TEST(CheckParams, DefaultsFilledWithTheirOwnLocation) {
  const ConfigNode out = check_params(block("type: encoder.test\ndepth: 2\nwidth: 32\n"), encoder_schema());
  EXPECT_EQ(out.at("type").as_string(), "encoder.test");  // the type key is allowed and kept
  EXPECT_EQ(out.at("width").as_int(), 32);
  EXPECT_EQ(out.at("width").loc().str(), "p.yaml:3:8");
  EXPECT_EQ(out.at("init").as_string(), "scratch");
  EXPECT_EQ(out.at("init").loc().str(), "<default of encoder.test.init>");
  EXPECT_EQ(out.at("patch").as_int_list(), (std::vector<int64_t>{14, 14}));
  EXPECT_EQ(out.at("patch")[0].loc().file, "<default of encoder.test.patch>");
  EXPECT_FALSE(out.at("frozen").as_bool());
  EXPECT_EQ(out.at("dropout").as_float(), 0.0);
  // Keys without a default that were not given stay absent.
  EXPECT_FALSE(out.has("mean"));
  EXPECT_FALSE(out.has("weights"));
  EXPECT_EQ(out.keys(), (std::vector<std::string>{"type", "depth", "width", "init", "dropout", "patch", "frozen"}));
}

TEST(CheckParams, AnyAndMapPassThrough) {
  const ConfigNode out =
      check_params(block("depth: 1\nextra: [1, {a: b}]\nweight_map: {'^x': y}\nweights: w.safetensors\n"), encoder_schema());
  EXPECT_EQ(out.at("extra"), block("[1, {a: b}]"));
  EXPECT_EQ(out.at("weight_map").at("^x").as_string(), "y");
  EXPECT_EQ(out.at("weights").as_string(), "w.safetensors");
}

const char* kFusion = R"(type: fusion.test
tactile:
  type: encoder.test
  depth: 3
others:
  - type: encoder.test
    depth: 1
    init: sa-vit
)";

TEST(CheckParams, ComponentsAreCheckedRecursivelyWithDefaults) {
  const ConfigNode out = check_params(block(kFusion), fusion_schema(), lookup);
  EXPECT_EQ(out.at("tactile").at("width").as_int(), 64);
  EXPECT_EQ(out.at("tactile").at("width").loc().str(), "<default of encoder.test.width>");
  EXPECT_EQ(out.at("others")[0].at("init").as_string(), "sa-vit");
  EXPECT_EQ(out.at("others")[0].at("width").as_int(), 64);
  EXPECT_EQ(out.at("gain").as_float(), 1.0);
}

TEST(CheckParams, NestedErrorsPointIntoTheComponent) {
  std::string text = kFusion;
  text += "    widht: 3\n";
  EXPECT_EQ(error_of([&] { check_params(block(text), fusion_schema(), lookup); }),
            "p.yaml:9:5: unknown key 'widht' for encoder.test (did you mean 'width'?); allowed keys: width, depth, init, "
            "dropout, patch, mean, cameras, name, weights, frozen, weight_map, extra");
  EXPECT_EQ(error_of([] { check_params(block("tactile:\n  type: encoder.nope\n"), fusion_schema(), lookup); }),
            "p.yaml:2:9: key 'tactile': unknown component type 'encoder.nope'");
  EXPECT_EQ(error_of([] { check_params(block("tactile:\n  depth: 1\n"), fusion_schema(), lookup); }),
            "p.yaml:2:3: key 'tactile': component has no 'type:' key");
  EXPECT_EQ(error_of([] { check_params(block("tactile: encoder.test\n"), fusion_schema(), lookup); }),
            "p.yaml:1:10: key 'tactile': expected a component (a map with 'type:'), got \"encoder.test\"");
  EXPECT_EQ(error_of([] { check_params(block("tactile:\n  type: encoder.test\n"), fusion_schema(), lookup); }),
            "p.yaml:2:3: encoder.test: missing required key 'depth' (int: transformer layers)");
}

TEST(CheckParams, WithoutLookupComponentsPassThrough) {
  const ConfigNode out = check_params(block("tactile:\n  type: encoder.unknown\n  anything: 1\n"), fusion_schema());
  EXPECT_EQ(out.at("tactile").at("anything").as_int(), 1);
}

TEST(CheckParams, BadDefaultInASchemaIsReported) {
  constexpr VtlaParamSpec bad[] = {Param("n", "int").def("many")};
  EXPECT_EQ(error_of([&] { check_params(ConfigNode::map(), ParamSchema{"x.bad", bad, 1}); }),
            "<default of x.bad.n>: key 'n': expected int, got \"many\"");
}

}  // namespace
}  // namespace vtla
