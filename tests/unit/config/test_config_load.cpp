// Composition: deep merge, `base:` inheritance, --set overrides, path resolution.
#include <filesystem>
#include <string>

#include "config_test_util.hpp"
#include "vtla/core/config.hpp"

namespace vtla {
namespace {

using test::error_of;
using test::fixture;

ConfigNode yaml(const char* text) { return parse_yaml(text, "t.yaml"); }

TEST(ConfigMerge, MapsMergeDeeplyEverythingElseReplaces) {
  const ConfigNode base = yaml("a: {x: 1, y: {p: 1, q: 2}, l: [1, 2, 3]}\nb: 1\nc: {k: v}\n");
  const ConfigNode over = yaml("a: {y: {q: 20, r: 30}, l: [9]}\nb: {now: map}\nc: 5\nd: new\n");
  const ConfigNode merged = merge(base, over);
  EXPECT_EQ(merged, yaml("a: {x: 1, y: {p: 1, q: 20, r: 30}, l: [9]}\nb: {now: map}\nc: 5\nd: new\n"));
  // Base keys keep their position, new keys come after.
  EXPECT_EQ(merged.at("a").at("y").keys(), (std::vector<std::string>{"p", "q", "r"}));
  EXPECT_EQ(merged.keys(), (std::vector<std::string>{"a", "b", "c", "d"}));
}

TEST(ConfigMerge, NullInOverReplaces) {
  EXPECT_TRUE(merge(yaml("a: {x: 1}\n"), yaml("a: ~\n")).at("a").is_null());
}

TEST(ConfigLoad, ChildOverridesOneListOfInheritedMap) {
  const ConfigNode cfg = load_config(fixture("inherit/child.yaml"));
  EXPECT_FALSE(cfg.has("base"));
  const ConfigNode& policy = cfg.at("policy");
  // The list is replaced wholesale; its sibling keys (including another list) are kept.
  EXPECT_EQ(policy.at("cameras").as_string_list(), (std::vector<std::string>{"wrist"}));
  EXPECT_EQ(policy.at("image_size").as_int_list(), (std::vector<int64_t>{224, 224}));
  EXPECT_EQ(policy.at("name").as_string(), "pi0");
  EXPECT_EQ(policy.at("chunk").as_int(), 50);
  EXPECT_EQ(policy.at("encoder").at("width").as_int(), 64);
  EXPECT_EQ(policy.at("encoder").at("depth").as_int(), 2);
  EXPECT_EQ(policy.at("dropout").as_float(), 0.1);
  EXPECT_EQ(policy.keys(), (std::vector<std::string>{"name", "chunk", "cameras", "image_size", "encoder", "dropout"}));
  // Each value remembers the file that set it.
  EXPECT_EQ(policy.at("cameras").loc().str(), fixture("inherit/child.yaml") + ":3:12");
  EXPECT_EQ(policy.at("image_size").loc().str(), fixture("inherit/base.yaml") + ":7:15");
  EXPECT_EQ(policy.at("encoder").at("depth").loc().str(), fixture("inherit/child.yaml") + ":5:12");
}

TEST(ConfigLoad, ListOfBasesMergesLeftToRight) {
  const ConfigNode cfg = load_config(fixture("inherit/multi.yaml"));
  const ConfigNode& policy = cfg.at("policy");
  EXPECT_EQ(policy.at("chunk").as_int(), 10);  // left.yaml wins over base.yaml
  EXPECT_TRUE(policy.at("from_left").as_bool());
  EXPECT_EQ(policy.at("name").as_string(), "multi");  // the file itself wins over both
  EXPECT_EQ(policy.at("cameras").size(), 3u);
}

TEST(ConfigLoad, BaseChainsResolveRelativeToEachFile) {
  const ConfigNode cfg = load_config(fixture("sub/grandchild.yaml"));
  EXPECT_EQ(cfg.at("seed").as_int(), 11);
  EXPECT_EQ(cfg.at("policy").at("cameras").as_string_list(), (std::vector<std::string>{"wrist"}));
  EXPECT_EQ(cfg.at("policy").at("encoder").at("width").as_int(), 64);
  EXPECT_FALSE(cfg.has("base"));
}

TEST(ConfigLoad, BaseCycleShowsTheChain) {
  const std::string a = fixture("cycle_a.yaml");
  const std::string b = fixture("cycle_b.yaml");
  EXPECT_EQ(error_of([&] { load_config(a); }), b + ":1:7: base cycle: " + a + " -> " + b + " -> " + a);
}

TEST(ConfigLoad, MissingBaseNamesIncludingLineAndPathTried) {
  const std::string path = fixture("missing_base.yaml");
  EXPECT_EQ(error_of([&] { load_config(path); }),
            path + ":2:7: base file 'no_such_base.yaml' not found (tried " + fixture("no_such_base.yaml") + ")");
}

TEST(ConfigLoad, MissingConfigFile) {
  EXPECT_EQ(error_of([] { load_config("no/such/config.yaml"); }), "config file not found: 'no/such/config.yaml'");
}

TEST(ConfigLoad, OverridesApplyAfterBases) {
  const ConfigNode cfg = load_config(fixture("inherit/child.yaml"),
                                     {"policy.cameras=[top, side]", "policy.encoder.heads=8", "seed=3"});
  EXPECT_EQ(cfg.at("policy").at("cameras").as_string_list(), (std::vector<std::string>{"top", "side"}));
  EXPECT_EQ(cfg.at("policy").at("encoder").at("heads").as_int(), 8);
  EXPECT_EQ(cfg.at("policy").at("encoder").at("width").as_int(), 64);
  EXPECT_EQ(cfg.at("seed").as_int(), 3);
  EXPECT_EQ(cfg.at("seed").loc().str(), "--set seed=3");
}

TEST(ConfigOverride, ListMapAndNewNestedKeys) {
  ConfigNode root = yaml("policy:\n  chunk: 50\n  dims: [1, 2]\n  encoders:\n    - {w: 1}\n    - {w: 2}\n");
  apply_override(root, "policy.dims=[4, 5, 6]");
  apply_override(root, "policy.head.layers.count=3");  // creates head and head.layers
  apply_override(root, "policy.encoders.1.w=20");      // indexes the existing list
  apply_override(root, "policy.opts={lr: 0.1, tags: [a]}");
  apply_override(root, "policy.name='007'");
  EXPECT_EQ(root, yaml("policy:\n  chunk: 50\n  dims: [4, 5, 6]\n  encoders:\n    - {w: 1}\n    - {w: 20}\n"
                       "  head: {layers: {count: 3}}\n  opts: {lr: 0.1, tags: [a]}\n  name: '007'\n"));
  EXPECT_EQ(root.at("policy").at("head").at("layers").at("count").loc().str(), "--set policy.head.layers.count=3");
  EXPECT_EQ(root.at("policy").at("encoders")[1].at("w").key(), "w");
}

TEST(ConfigOverride, ReplacesAListElement) {
  ConfigNode root = yaml("l: [1, 2, 3]\n");
  apply_override(root, "l.2=30");
  EXPECT_EQ(root.at("l").as_int_list(), (std::vector<int64_t>{1, 2, 30}));
  EXPECT_EQ(root.at("l")[2].key(), "l[2]");
}

TEST(ConfigOverride, MalformedAssignmentsAreErrors) {
  ConfigNode root = yaml("a: {b: 1}\nl: [1]\n");
  EXPECT_EQ(error_of([&] { apply_override(root, "a.b"); }), "--set a.b: expected KEY.PATH=VALUE, e.g. policy.chunk=16");
  EXPECT_EQ(error_of([&] { apply_override(root, "a..b=1"); }),
            "--set a..b=1: malformed key path 'a..b' (empty part); expected KEY.PATH=VALUE");
  EXPECT_EQ(error_of([&] { apply_override(root, "=1"); }),
            "--set =1: malformed key path '' (empty part); expected KEY.PATH=VALUE");
  EXPECT_EQ(error_of([&] { apply_override(root, "a.b.c=1"); }),
            "--set a.b.c=1: cannot set 'a.b.c': 'a.b' is the scalar \"1\" (from t.yaml:1:8)");
  EXPECT_EQ(error_of([&] { apply_override(root, "l.3=1"); }), "--set l.3=1: 'l' is a list of 1, and '3' is not an index in it");
  EXPECT_EQ(error_of([&] { apply_override(root, "a.c=[1, 2"); }),
            "--set a.c=[1, 2: malformed value '[1, 2': end of sequence flow not found (column 1)");
  EXPECT_EQ(error_of([&] { apply_override(root, "a.d={k: 1, k: 2}"); }),
            "--set a.d={k: 1, k: 2}: malformed value '{k: 1, k: 2}': duplicate key 'k' (first at line 1) (column 8)");
  EXPECT_EQ(root, yaml("a: {b: 1}\nl: [1]\n"));  // failed overrides change nothing
}

TEST(ConfigLimits, AnAliasBombAndDeepNestingAreRefused) {
  // 9 levels of 9 aliases each: 342 bytes that would expand to 9^9 (3.9e8) values (unrefused, a
  // hang that the test's timeout would end).
  std::string bomb = "a: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    const char p = static_cast<char>(c - 1);
    bomb += std::string(1, c) + ": &" + c + " [";
    for (int k = 0; k < 9; ++k) bomb += std::string(k ? "," : "") + "*" + p;
    bomb += "]\n";
  }
  std::string e = error_of([&] { parse_yaml(bomb, "bomb.yaml"); });
  EXPECT_NE(e.find("bomb.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 200000 values"), std::string::npos) << e;
  // 300 nested lists.
  e = error_of([&] { parse_yaml("x: " + std::string(300, '[') + std::string(300, ']') + "\n", "deep.yaml"); });
  EXPECT_NE(e.find("deep.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("deeper than 200 levels"), std::string::npos) << e;
  // A large honest document is fine: 100,000 values.
  std::string big = "v: [";
  for (int i = 0; i < 100000; ++i) big += (i ? ",1" : "1");
  EXPECT_EQ(parse_yaml(big + "]\n", "big.yaml").at("v").size(), 100000u);
}

TEST(ConfigLimits, AliasesCountAsTheirExpansionForValuesAndDepth) {
  // n aliases of a one-element list: 6 + 2n values (keys included), from a few bytes per copy.
  auto copies = [](int n) {
    std::string text = "a: &a [1]\nb: [";
    for (int i = 0; i < n; ++i) text += (i ? ",*a" : "*a");
    return text + "]\n";
  };
  EXPECT_EQ(parse_yaml(copies(60000), "wide.yaml").at("b").size(), 60000u);  // 120,006 values
  std::string e = error_of([&] { parse_yaml(copies(100000), "wide.yaml"); });  // 200,006 values
  EXPECT_NE(e.find("wide.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("more than 200000 values"), std::string::npos) << e;
  // Two lists of 150 nested levels, one used inside the other: 301 levels deep once expanded.
  const std::string deep = "a: &a " + std::string(150, '[') + std::string(150, ']') + "\nb: " + std::string(150, '[') +
                           "*a" + std::string(150, ']') + "\n";
  e = error_of([&] { parse_yaml(deep, "deep.yaml"); });
  EXPECT_NE(e.find("deep.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("deeper than 200 levels"), std::string::npos) << e;
  // An alias inside the node it names would expand forever.
  e = error_of([&] { parse_yaml("a: &a [1, *a]\n", "cycle.yaml"); });
  EXPECT_EQ(e, "cycle.yaml:1:11: refused: alias '*a' is used inside the node it names (a cycle)");
  // Override values go through the same limits.
  ConfigNode root = parse_yaml("x: 1\n");
  e = error_of([&] { apply_override(root, "x=" + std::string(300, '[') + std::string(300, ']')); });
  EXPECT_NE(e.find("deeper than 200 levels"), std::string::npos) << e;
}

TEST(ConfigPath, ResolvesRelativeToTheDefiningFileThenSearchDirs) {
  const ConfigNode cfg = load_config(fixture("sub/grandchild.yaml"));
  EXPECT_EQ(resolve_config_path(cfg.at("urdf")), fixture("sub/robot.urdf"));

  ConfigNode from_set = load_config(fixture("sub/grandchild.yaml"), {"urdf=robot.urdf"});
  EXPECT_EQ(resolve_config_path(from_set.at("urdf"), {fixture("sub")}), fixture("sub/robot.urdf"));
  EXPECT_EQ(resolve_config_path(ConfigNode::scalar("/abs/not/checked")), "/abs/not/checked");
}

TEST(ConfigPath, NotFoundListsEveryPlaceTried) {
  const ConfigNode cfg = parse_yaml_file(fixture("inherit/base.yaml"));
  ConfigNode v = cfg.at("policy").at("name");
  EXPECT_EQ(error_of([&] { resolve_config_path(v, {"/opt/data"}); }),
            fixture("inherit/base.yaml") + ":4:9: key 'name': path 'pi0' not found; tried " + fixture("inherit/pi0") +
                ", /opt/data/pi0");
}

}  // namespace
}  // namespace vtla
