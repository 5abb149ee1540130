// Hostile YAML through every loader that reads YAML (all go through parse_yaml_file), and through
// the `vtla` commands a new user would point at a file: each is refused in milliseconds.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "hostile_case.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/weight_map.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/serve/key_map.hpp"
#include "vtla/tactile/tactile.hpp"
#ifdef VTLA_TEST_WITH_SIM
#include "vtla/synth/objtac.hpp"
#include "vtla/tasks/task.hpp"
#endif

namespace vtla::test {
namespace {

const std::string kValuesLimit = "200,000 values per document";

std::string write(const std::string& name, const std::string& text) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// 9 levels of 9 aliases: 342 bytes that expand to 9^9 (3.9e8) values.
const std::string& bomb_file() {
  static const std::string path = [] {
    std::string bomb = "a: &a [\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\",\"lol\"]\n";
    for (char c = 'b'; c <= 'i'; ++c) {
      bomb += std::string(1, c) + ": &" + c + " [";
      for (int k = 0; k < 9; ++k) bomb += std::string(k ? "," : "") + "*" + static_cast<char>(c - 1);
      bomb += "]\n";
    }
    return write("bomb.yaml", bomb);
  }();
  return path;
}

HostileCase bomb_case(const std::string& entry) {
  return {"YAML alias bomb (9 levels, 342 bytes) via " + entry, kValuesLimit, {"bomb.yaml:", "more than 200000 values"}};
}

TEST(YamlLimits, AnAliasBombIsRefusedByEveryLoader) {
  const std::string bomb = bomb_file();
  expect_refused(bomb_case("parse_yaml_file"), [&] { parse_yaml_file(bomb); });
  expect_refused(bomb_case("load_config (variants, base: chains)"), [&] { load_config(bomb); });
  expect_refused(bomb_case("WeightMap::from_yaml_file"), [&] { WeightMap::from_yaml_file(bomb); });
  expect_refused(bomb_case("serve::KeyMap::load"), [&] { serve::KeyMap::load(bomb); });
  expect_refused(bomb_case("objtac parse_object_meta"), [&] { parse_object_meta(bomb); });
  expect_refused(bomb_case("TactileLayout::load"), [&] { tactile::TactileLayout::load(bomb); });
#ifdef VTLA_TEST_WITH_SIM
  expect_refused(bomb_case("tasks::TaskConfig::load"), [&] { tasks::TaskConfig::load(bomb); });
  expect_refused(bomb_case("synth::load_object_table"), [&] { synth::load_object_table(bomb); });
#endif
}

TEST(YamlLimits, DeepNestingIsRefused) {
  const std::string deep = write("deep.yaml", "x: " + std::string(100000, '[') + "\n");
  expect_refused({"YAML nested 10^5 lists deep ('[' x 100000)", "200 levels of nesting", {"deep.yaml:1:", "deeper than 200 levels"}},
                 [&] { parse_yaml_file(deep); });
}

TEST(YamlLimits, AFileOverTheSizeLimitIsRefusedBeforeItIsRead) {
  const std::string huge = write("huge.yaml", "a: 1\n");
  ASSERT_EQ(::truncate(huge.c_str(), 1ll << 30), 0);  // sparse: 1 GiB on paper, a few KB on disk
  expect_refused({"YAML file of 1 GiB (sparse)", "16 MiB per YAML file", {"huge.yaml", "over the 16777216-byte limit"}},
                 [&] { parse_yaml_file(huge); });
}

TEST(YamlLimits, TheLargestDocumentAcceptedStaysInBounds) {
  std::string big = "v: [";
  for (int i = 0; i < 199990; ++i) big += (i ? ",1" : "1");
  const std::string path = write("big.yaml", big + "]\n");
  expect_accepted({"YAML list of 199,990 numbers (accepted: just under the limit)", kValuesLimit, {}},
                  [&] { parse_yaml_file(path); });
}

// The commands that ran past 30 s on the bomb before the limit existed.
TEST(YamlLimitsCli, TheCommandsANewUserRunsRefuseTheBomb) {
  const std::string bomb = bomb_file();
  expect_cli_refused(bomb_case("`vtla config resolve`"), {"config", "resolve", bomb});
  expect_cli_refused(bomb_case("`vtla inspect`"), {"inspect", bomb});
  expect_cli_refused(bomb_case("`vtla tactile layout`"), {"tactile", "layout", bomb});
#ifdef VTLA_TEST_WITH_SIM
  expect_cli_refused(bomb_case("`vtla task show`"), {"task", "show", "--task", bomb, "--out", scratch_dir() + "/show"});
#endif
}

}  // namespace
}  // namespace vtla::test
