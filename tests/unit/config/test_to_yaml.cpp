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

TEST(ConfigToYaml, CodePointsYamlTreatsSpeciallyAreEscaped) {
  // NEL (U+0085) and LS (U+2028) read as line breaks and a leading BOM (U+FEFF) is stripped: as
  // plain scalars none would read back, so they are printed escaped in double quotes.
  for (const std::string text : {"a\xc2\x85" "b", "x\xe2\x80\xa8y", "\xef\xbb\xbfz", "caf\xc3\xa9"}) {
    ConfigNode root = ConfigNode::map();
    root.set("k", ConfigNode::scalar(text));
    const std::string printed = to_yaml(root);
    EXPECT_EQ(parse_yaml(printed).at("k").as_string(), text) << printed;
  }
  EXPECT_EQ(to_yaml(ConfigNode::scalar("a\xc2\x85" "b")), "\"a\\x85b\"\n");
  EXPECT_EQ(to_yaml(ConfigNode::scalar("caf\xc3\xa9")), "caf\xc3\xa9\n");  // other Unicode stays plain
}

TEST(ConfigToYaml, TextThatIsNotUtf8IsRefusedWithItsPosition) {
  // A fuzzed config: a tag of invalid bytes, printed back by to_yaml as the bytes FE FF, which a
  // reader takes for a UTF-16 byte order mark. YAML text is Unicode: such a file is refused.
  try {
    parse_yaml("a: 1\nb: !\xfe\xff\xff\xffy -rynf\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2:5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("byte 0xfe is not valid UTF-8"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vtla
