// Layout files (the shipped ones and broken ones) and the strict forces CSV.
#include <set>

#include <gtest/gtest.h>

#include "tactile_test_util.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/kinematics.hpp"

using namespace vtla::tactile;
using vtla::tactile::test::layout_from_yaml;

namespace {

// Expects `fn` to throw a vtla::Error whose text contains every one of `parts`.
template <typename Fn>
void expect_error(Fn fn, std::initializer_list<const char*> parts) {
  try {
    fn();
    ADD_FAILURE() << "no error";
  } catch (const vtla::Error& e) {
    for (const char* p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "lacks '" << p << "': " << e.what();
  }
}

const char* kTwoPads =
    "name: two\npads:\n"
    "  - {name: a, grid: [1, 2], pitch_mm: 3, at: [0, 0]}\n"
    "  - {name: b, grid: [1, 1], pitch_mm: 3, at: [0, 2]}\n";

const char* kGoodCsv =
    "pad,taxel,fx,fy,fz\n"
    "b,0,0.5,-0.5,3\n"
    "a,1, 1e-1 ,0,2.5\n"
    "\n"
    "a,0,-1,1,0\r\n";

}  // namespace

TEST(TactileLayout, GripperFile) {
  TactileLayout L = TactileLayout::load(VTLA_SOURCE_DIR "/configs/sensors/paxini_gripper.yaml");
  EXPECT_EQ(L.name, "paxini_gripper");
  ASSERT_EQ(L.pads.size(), 2u);
  EXPECT_EQ(L.pads[0].name, "left_pad");
  EXPECT_EQ(L.pads[1].name, "right_pad");
  EXPECT_EQ(L.pads[1].rows, 9);
  EXPECT_EQ(L.pads[1].cols, 6);
  EXPECT_EQ(L.pads[1].col0, 6);
  EXPECT_EQ(L.total_taxels(), 108);
  EXPECT_EQ(L.sensor.fx_min, -12.8);
  EXPECT_EQ(L.sensor.fz_max, 25.5);
  EXPECT_DOUBLE_EQ(L.pads[0].layer_mm, 0.5);  // the simulator's skin: the default
  EXPECT_DOUBLE_EQ(layout_from_yaml("name: x\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0], layer_mm: 1.5}\n", "l.yaml")
                       .pads[0].layer_mm, 1.5);
}

TEST(TactileLayout, PadsAreTheUrdfPadLinks) {
  for (auto [yaml, urdf] : {std::pair{"paxini_gripper", "parallel_gripper"}, std::pair{"paxini_hand", "dexterous_hand"}}) {
    TactileLayout L = TactileLayout::load(std::string(VTLA_SOURCE_DIR "/configs/sensors/") + yaml + ".yaml");
    vtla::RobotModel m = vtla::RobotModel::from_file(std::string(VTLA_SOURCE_DIR "/configs/robots/") + urdf + ".urdf");
    std::set<std::string> pad_links;
    for (const auto& l : m.links())
      if (l.name.size() > 4 && l.name.compare(l.name.size() - 4, 4, "_pad") == 0) pad_links.insert(l.name);
    std::set<std::string> pads;
    for (const auto& p : L.pads) pads.insert(p.name);
    EXPECT_EQ(pads, pad_links) << yaml;
  }
  TactileLayout hand = TactileLayout::load(VTLA_SOURCE_DIR "/configs/sensors/paxini_hand.yaml");
  EXPECT_EQ(hand.pads.size(), 11u);
  EXPECT_EQ(hand.canvas_rows, 37);
  EXPECT_EQ(hand.canvas_cols, 24);
  EXPECT_EQ(hand.pads.front().name, "index_tip_pad");
  EXPECT_EQ(hand.pads.back().name, "palm_lower_pad");
}

TEST(TactileLayout, ErrorsNameFileAndLine) {
  expect_error([] { layout_from_yaml("name: x\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0]}\n"
                                     "  - {name: b, grid: [2, 2], pitch_mm: 3, at: [1, 1]}\n", "ov.yaml"); },
               {"ov.yaml:4", "pad 'b' overlaps pad 'a' at canvas cell [1, 1]"});
  expect_error([] { layout_from_yaml("name: x\npads:\n  - {name: a, grid: [2, 2], pich_mm: 3, at: [0, 0]}\n", "k.yaml"); },
               {"k.yaml:3", "unknown key 'pich_mm'"});
  expect_error([] { layout_from_yaml("name: x\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0]}\n"
                                     "  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 2]}\n", "d.yaml"); },
               {"d.yaml:4", "duplicate pad 'a'"});
  expect_error([] { layout_from_yaml("name: x\nimage: {mode: per_pad}\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0]}\n", "m.yaml"); },
               {"m.yaml:2", "unknown mode 'per_pad'", "fixed, per_frame"});
  expect_error([] { layout_from_yaml("name: x\nsensor: {fx_range: [-12.85, 12.7]}\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0]}\n", "s.yaml"); },
               {"s.yaml:2", "fx_range", "whole number"});
  expect_error([] { layout_from_yaml("name: x\npads:\n  - {name: a, grid: [0, 2], pitch_mm: 3, at: [0, 0]}\n", "g.yaml"); },
               {"g.yaml:3", "grid"});
  expect_error([] { layout_from_yaml("name: x\ncanvas: [1, 1]\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0]}\n", "c.yaml"); },
               {"c.yaml:2", "does not hold every pad"});
  expect_error([] { layout_from_yaml("name: x\npads: []\n", "e.yaml"); }, {"e.yaml:2", "non-empty"});
  expect_error([] { layout_from_yaml("name: x\npads:\n  - {name: a, grid: [2, 2], pitch_mm: 3, at: [0, 0], layer_mm: 0}\n", "z.yaml"); },
               {"z.yaml:3", "layer_mm"});
  expect_error([] { TactileLayout::load("/no/such/layout.yaml"); }, {"/no/such/layout.yaml"});
}

// What a layout may claim is bounded before it is allocated (tests/fuzz/regressions/layout/ holds
// the files that once asked for 40 GB, took seconds or aborted on a length_error).
TEST(TactileLayout, SizesAboveTheLimitsAreRefused) {
  expect_error([] { layout_from_yaml("name: x\ncanvas: [100000, 100000]\npads:\n  - {name: a, grid: [1, 1], pitch_mm: 1, at: [0, 0]}\n", "c.yaml"); },
               {"c.yaml:2", "canvas [100000, 100000]", "limit of 1048576 cells"});
  expect_error([] { layout_from_yaml("name: x\ncanvas: [3000000000, 1]\npads:\n  - {name: a, grid: [1, 1], pitch_mm: 1, at: [0, 0]}\n", "i.yaml"); },
               {"i.yaml:2", "limit of 1048576 cells"});
  expect_error([] { layout_from_yaml("name: x\npads:\n  - {name: a, grid: [4096, 4096], pitch_mm: 1, at: [0, 0]}\n", "t.yaml"); },
               {"t.yaml:3", "16777216 taxels", "limit of 65536"});
  expect_error([] { layout_from_yaml("name: x\npads:\n  - {name: a, grid: [1, 1], pitch_mm: 1, at: [65536, 65536]}\n", "f.yaml"); },
               {"f.yaml:3", "[65537, 65537]", "limit of 1048576 cells"});
  std::string many = "name: x\npads:\n";
  for (int i = 0; i < 257; ++i) many += "  - {name: p" + std::to_string(i) + ", grid: [1, 1], pitch_mm: 1, at: [0, " + std::to_string(i) + "]}\n";
  expect_error([&] { layout_from_yaml(many, "n.yaml"); }, {"n.yaml:3", "257 pads", "limit of 256"});
}

TEST(TactileCsv, ReadsEveryTaxel) {
  TactileLayout L = layout_from_yaml(kTwoPads);
  TactileFrame f = parse_forces_csv(kGoodCsv, "f.csv", L);
  ASSERT_EQ(f.pads.size(), 2u);
  EXPECT_EQ(f.pads[0][0].fx, -1.0);
  EXPECT_EQ(f.pads[0][1].fx, 0.1);
  EXPECT_EQ(f.pads[0][1].fz, 2.5);
  EXPECT_EQ(f.pads[1][0].fy, -0.5);
  EXPECT_EQ(f.pads[1][0].fz, 3.0);
}

TEST(TactileCsv, ErrorsNameFileLinePadAndTaxel) {
  TactileLayout L = layout_from_yaml(kTwoPads);
  auto parse = [&L](const std::string& text) { return [text, &L] { parse_forces_csv(text, "f.csv", L); }; };
  const std::string h = "pad,taxel,fx,fy,fz\n";
  expect_error(parse(h + "a,0,0,0,1\na,1,0,0,1\n"), {"f.csv:", "pad 'b' is missing"});
  expect_error(parse(h + "a,0,0,0,1\nb,0,0,0,1\n"), {"f.csv:", "pad 'a' taxel 1 is missing"});
  expect_error(parse(h + "a,0,0,0,1\na,1,0,0,1\nb,0,0,0,1\na,1,0,0,2\n"),
               {"f.csv:5", "pad 'a' taxel 1 appears twice (first on line 3)"});
  expect_error(parse(h + "a,0,0,0,1\nc,0,0,0,1\n"), {"f.csv:3", "unknown pad 'c'", "has a, b"});
  expect_error(parse(h + "a,2,0,0,1\n"), {"f.csv:2", "pad 'a': taxel 2 out of range 0..1"});
  expect_error(parse(h + "a,x,0,0,1\n"), {"f.csv:2", "taxel 'x' is not an integer"});
  expect_error(parse(h + "a,0,0,abc,1\n"), {"f.csv:2", "pad 'a' taxel 0: fy 'abc' is not a number"});
  expect_error(parse(h + "a,0,0,0,\n"), {"f.csv:2", "pad 'a' taxel 0: fz '' is not a number"});
  expect_error(parse(h + "a,1,nan,0,1\n"), {"f.csv:2", "pad 'a' taxel 1: fx is not finite (nan)"});
  expect_error(parse(h + "b,0,0,0,inf\n"), {"f.csv:2", "pad 'b' taxel 0: fz is not finite (inf)"});
  expect_error(parse(h + "b,0,0,-Infinity,1\n"), {"f.csv:2", "fy is not finite"});
  expect_error(parse(h + "a,0,0,0\n"), {"f.csv:2", "expected 5 fields"});
  expect_error(parse("pad,taxel,fz,fy,fx\n"), {"f.csv:1", "expected the header"});
  expect_error(parse(""), {"f.csv", "empty"});
  expect_error([&L] { read_forces_csv("/no/such.csv", L); }, {"/no/such.csv", "cannot open"});
}
