// ConfigNode: parsing with locations, scalar conversions and their error messages, accessors.
#include <cmath>

#include "config_test_util.hpp"
#include "vtla/core/config.hpp"

namespace vtla {
namespace {

using test::error_of;
using test::fixture;

const char* kDoc = R"(policy:
  chunk: 16
  width: abc
  ratio: 1.5
  name: "5"
  dims: [1, x, 3]
  cameras:
    - front
    - wrist
  empty:
)";

TEST(ConfigParse, RecordsOneBasedLocationsOfValuesAndKeys) {
  const ConfigNode root = parse_yaml(kDoc, "doc.yaml");
  const ConfigNode& policy = root.at("policy");
  EXPECT_EQ(policy.at("chunk").loc().str(), "doc.yaml:2:10");
  EXPECT_EQ(policy.key_loc("chunk").str(), "doc.yaml:2:3");
  EXPECT_EQ(policy.at("cameras")[1].loc().str(), "doc.yaml:9:7");
  // An empty value is located at its key, not at the next token.
  EXPECT_TRUE(policy.at("empty").is_null());
  EXPECT_EQ(policy.at("empty").loc().str(), "doc.yaml:10:3");
  EXPECT_EQ(policy.keys(), (std::vector<std::string>{"chunk", "width", "ratio", "name", "dims", "cameras", "empty"}));
}

TEST(ConfigParse, KeyLabelsFollowValuesIntoLists) {
  const ConfigNode root = parse_yaml(kDoc, "doc.yaml");
  EXPECT_EQ(root.at("policy").at("width").key(), "width");
  EXPECT_EQ(root.at("policy").at("dims")[2].key(), "dims[2]");
  EXPECT_EQ(root.key(), "");
}

TEST(ConfigParse, QuotedScalarsAreMarked) {
  const ConfigNode root = parse_yaml("a: \"5\"\nb: 5\nc: |\n  text\n", "q.yaml");
  EXPECT_TRUE(root.at("a").quoted());
  EXPECT_FALSE(root.at("b").quoted());
  EXPECT_TRUE(root.at("c").quoted());
  EXPECT_EQ(root.at("c").as_string(), "text\n");
}

TEST(ConfigParse, MalformedYamlNamesFileAndLine) {
  const std::string path = fixture("malformed.yaml");
  EXPECT_EQ(error_of([&] { parse_yaml_file(path); }), path + ":4:8: malformed YAML: end of sequence flow not found");
}

TEST(ConfigParse, DuplicateKeyIsAnError) {
  const std::string path = fixture("duplicate_key.yaml");
  EXPECT_EQ(error_of([&] { parse_yaml_file(path); }), path + ":4:3: duplicate key 'chunk' (first at line 2)");
}

TEST(ConfigParse, NonScalarKeyIsAnError) {
  EXPECT_EQ(error_of([] { parse_yaml("ok: 1\n[a, b]: 2\n", "k.yaml"); }), "k.yaml:2:1: map keys must be scalars, got a list");
}

TEST(ConfigParse, MissingFileNamesThePath) {
  EXPECT_EQ(error_of([] { parse_yaml_file("/nonexistent/dir/x.yaml"); }),
            "config file not found: '/nonexistent/dir/x.yaml'");
}

TEST(ConfigScalar, AsIntRejectsFloatText) {
  const ConfigNode root = parse_yaml(kDoc, "configs/x.yaml");
  EXPECT_EQ(error_of([&] { root.at("policy").at("ratio").as_int(); }),
            "configs/x.yaml:4:10: key 'ratio': expected int, got \"1.5\"");
}

TEST(ConfigScalar, AsIntErrorsNameKeyLocationAndFoundText) {
  const ConfigNode root = parse_yaml(kDoc, "configs/x.yaml");
  const ConfigNode& policy = root.at("policy");
  EXPECT_EQ(error_of([&] { policy.at("width").as_int(); }), "configs/x.yaml:3:10: key 'width': expected int, got \"abc\"");
  EXPECT_EQ(error_of([&] { policy.at("name").as_int(); }),
            "configs/x.yaml:5:9: key 'name': expected int, got \"5\" (quoted, so a string)");
  EXPECT_EQ(error_of([&] { policy.at("dims").as_int_list(); }), "configs/x.yaml:6:13: key 'dims[1]': expected int, got \"x\"");
  EXPECT_EQ(error_of([&] { policy.at("cameras").as_int(); }), "configs/x.yaml:8:5: key 'cameras': expected int, got a list of 2");
  EXPECT_EQ(error_of([&] { policy.as_string(); }), "configs/x.yaml:2:3: key 'policy': expected a string, got a map");
}

TEST(ConfigScalar, AsIntAcceptsSignedDecimalAndRejectsOverflow) {
  EXPECT_EQ(ConfigNode::scalar("-12").as_int(), -12);
  EXPECT_EQ(ConfigNode::scalar("+7").as_int(), 7);
  EXPECT_EQ(ConfigNode::scalar("9223372036854775807").as_int(), INT64_MAX);
  EXPECT_EQ(error_of([] { ConfigNode::scalar("9223372036854775808", {"o.yaml", 1, 4}).as_int(); }),
            "o.yaml:1:4: expected int, got \"9223372036854775808\" (out of the 64-bit range)");
  for (const char* bad : {"1.5", "abc", "0x10", "1e3", "", "-", "1_000", " 1"})
    EXPECT_THROW(ConfigNode::scalar(bad).as_int(), Error) << bad;
}

TEST(ConfigScalar, AsFloatAcceptsIntsExponentsInfAndNan) {
  EXPECT_EQ(ConfigNode::scalar("3").as_float(), 3.0);
  EXPECT_EQ(ConfigNode::scalar("-2.5e-3").as_float(), -2.5e-3);
  EXPECT_EQ(ConfigNode::scalar(".5").as_float(), 0.5);
  EXPECT_EQ(ConfigNode::scalar(".inf").as_float(), INFINITY);
  EXPECT_EQ(ConfigNode::scalar("-.Inf").as_float(), -INFINITY);
  EXPECT_TRUE(std::isnan(ConfigNode::scalar(".NaN").as_float()));
  for (const char* bad : {"abc", "inf", "nan", "1.5x", "e3", "1e", "0x1p3"})
    EXPECT_THROW(ConfigNode::scalar(bad).as_float(), Error) << bad;
  EXPECT_EQ(error_of([] { ConfigNode::scalar("fast", {"f.yaml", 2, 8}).as_float(); }), "f.yaml:2:8: expected float, got \"fast\"");
}

TEST(ConfigScalar, AsBoolIsYaml11WordsAnyCase) {
  for (const char* t : {"true", "True", "YES", "on", "On"}) EXPECT_TRUE(ConfigNode::scalar(t).as_bool()) << t;
  for (const char* f : {"false", "FALSE", "no", "Off"}) EXPECT_FALSE(ConfigNode::scalar(f).as_bool()) << f;
  EXPECT_EQ(error_of([] { ConfigNode::scalar("1", {"b.yaml", 3, 1}).as_bool(); }),
            "b.yaml:3:1: expected bool (true/false/yes/no/on/off), got \"1\"");
  EXPECT_THROW(ConfigNode::scalar("y").as_bool(), Error);
}

TEST(ConfigScalar, Lists) {
  const ConfigNode root = parse_yaml("i: [1, -2]\nf: [1, 2.5]\ns: [a, 'b c']\n");
  EXPECT_EQ(root.at("i").as_int_list(), (std::vector<int64_t>{1, -2}));
  EXPECT_EQ(root.at("f").as_float_list(), (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(root.at("s").as_string_list(), (std::vector<std::string>{"a", "b c"}));
  EXPECT_EQ(error_of([&] { root.at("s").at("x"); }), "<memory>:3:4: key 's': expected a map with key 'x', got a list of 2");
}

TEST(ConfigAccess, AtNamesMissingKeyAndParent) {
  const ConfigNode root = parse_yaml(kDoc, "doc.yaml");
  EXPECT_EQ(error_of([&] { root.at("policy").at("horizon"); }), "doc.yaml:2:3: missing key 'horizon' in 'policy'");
  EXPECT_EQ(error_of([&] { root.at("robot"); }), "doc.yaml:1:1: missing key 'robot'");
}

TEST(ConfigAccess, TypedGettersFallBackOnlyWhenAbsentOrNull) {
  const ConfigNode policy = parse_yaml(kDoc, "doc.yaml").at("policy");
  EXPECT_EQ(policy.get_int("chunk", 1), 16);
  EXPECT_EQ(policy.get_int("horizon", 3), 3);
  EXPECT_EQ(policy.get_int("empty", 5), 5);
  EXPECT_EQ(policy.get_float("ratio", 0), 1.5);
  EXPECT_EQ(policy.get_string("name", ""), "5");
  EXPECT_TRUE(policy.get_bool("flag", true));
  EXPECT_THROW(policy.get_int("width", 0), Error);
  EXPECT_EQ(ConfigNode().get_int("x", 9), 9);  // a Null node reads as an empty map
}

TEST(ConfigAccess, FindPathIndexesMapsAndLists) {
  const ConfigNode root = parse_yaml("a:\n  l:\n    - {w: 1}\n    - {w: 2}\n");
  ASSERT_NE(root.find_path("a.l.1.w"), nullptr);
  EXPECT_EQ(root.find_path("a.l.1.w")->as_int(), 2);
  EXPECT_EQ(root.find_path("a.l.2.w"), nullptr);
  EXPECT_EQ(root.find_path("a.x"), nullptr);
  EXPECT_EQ(root.find_path("a.l.-1"), nullptr);
}

TEST(ConfigAccess, SetKeepsOrderAndEraseRemoves) {
  ConfigNode m;
  m.set("b", ConfigNode::scalar("1"));
  m.set("a", ConfigNode::scalar("2"));
  m.set("b", ConfigNode::scalar("3"));
  EXPECT_EQ(m.keys(), (std::vector<std::string>{"b", "a"}));
  EXPECT_EQ(m.at("b").as_int(), 3);
  EXPECT_TRUE(m.erase("b"));
  EXPECT_FALSE(m.erase("b"));
  EXPECT_EQ(m.keys(), (std::vector<std::string>{"a"}));
}

TEST(ConfigAccess, EqualityIgnoresLocationsAndKeyOrderButNotTypes) {
  EXPECT_EQ(parse_yaml("a: 1\nb: [x]\n", "one.yaml"), parse_yaml("b: [x]\na: 1\n", "two.yaml"));
  EXPECT_NE(parse_yaml("a: 1\n"), parse_yaml("a: '1'\n"));
  EXPECT_NE(parse_yaml("a: [1, 2]\n"), parse_yaml("a: [1]\n"));
  EXPECT_EQ(parse_yaml("a: ~\n"), parse_yaml("a: null\n"));
  EXPECT_EQ(parse_yaml("a: 'x'\n"), parse_yaml("a: x\n"));  // both strings
}

}  // namespace
}  // namespace vtla
