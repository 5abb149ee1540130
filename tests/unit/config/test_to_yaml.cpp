// to_yaml: block style in insertion order, quoting exactly what would re-read as another type.
#include "config_test_util.hpp"
#include "vtla/core/config.hpp"

namespace vtla {
namespace {

TEST(ConfigToYaml, BlockStyleInInsertionOrder) {
  const ConfigNode root = parse_yaml(R"(zeta: 1
alpha:
  list: [1, 2]
  maps: [{a: 1, b: [x]}, {c: 2}]
  nested: [[1, 2], []]
  empty_map: {}
  none: ~
name: "yes"
plain: hello world
)");
  EXPECT_EQ(to_yaml(root), R"(zeta: 1
alpha:
  list:
    - 1
    - 2
  maps:
    - a: 1
      b:
        - x
    - c: 2
  nested:
    - - 1
      - 2
    - []
  empty_map: {}
  none: null
name: "yes"
plain: hello world
)");
}

TEST(ConfigToYaml, RoundTripKeepsValuesAndTypes) {
  const char* tricky = R"(ints: [0, -3, +4, 9223372036854775807]
floats: [1.5, -.inf, .nan, 1e-3]
bools: [true, off, Yes]
strings:
  - "5"
  - "1.5"
  - "true"
  - "null"
  - ""
  - "~"
  - "a: b"
  - "x #y"
  - "#lead"
  - "- dash"
  - "[1]"
  - "line1\nline2"
  - "tab\there"
  - 'quote " and \ back'
  - " padded "
  - "y"
  - "0x1F"
  - "2024-01-01"
  - plain words
  - ünïcode
"quoted key": 1
"true": key that reads as bool
"": empty key
null_value:
empty_list: []
)";
  const ConfigNode x = parse_yaml(tricky);
  const std::string once = to_yaml(x);
  const ConfigNode back = parse_yaml(once);
  EXPECT_EQ(back, x) << once;
  EXPECT_EQ(to_yaml(back), once);
  EXPECT_EQ(back.keys(), x.keys());
  EXPECT_EQ(back.at("strings")[0].as_string(), "5");
  EXPECT_TRUE(back.at("strings")[0].quoted());
  EXPECT_EQ(back.at("strings")[11].as_string(), "line1\nline2");
}

TEST(ConfigToYaml, ScalarsAndEmptyRoots) {
  EXPECT_EQ(to_yaml(ConfigNode()), "null\n");
  EXPECT_EQ(to_yaml(ConfigNode::map()), "{}\n");
  EXPECT_EQ(to_yaml(ConfigNode::scalar("12", {}, true)), "\"12\"\n");
  EXPECT_EQ(to_yaml(ConfigNode::scalar("a: b")), "\"a: b\"\n");
}

}  // namespace
}  // namespace vtla
