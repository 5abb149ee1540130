// The vision-language corpus (docs/data.md, "Vision-language corpus"): spatial relations judged on
// the camera (a hand-built case seen from both sides), the projection captions use against the
// rendered picture, captions that name palette colours, image k identical for --n 12 (CLI, 2
// workers) and n 6 (library, 1 worker), the reader's round trip, its errors naming the file
// (truncated images, a size not rendered, count mismatches, a gap, non-UTF-8 text), and mutated
// files that must give an Error, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "error_of.hpp"
#include "skip_without_egl.hpp"
#include "vtla/data/vl_corpus.hpp"
#include "vtla/synth/vl_corpus.hpp"

namespace vtla {
namespace {

namespace fs = std::filesystem;
using synth::VlCamera;
using synth::VlRelation;

const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(VTLA_BINARY_DIR) / "vl_corpus_test" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

bool names_a_colour(const std::string& caption) {
  for (const std::string& c : synth::vl_colours()) {
    const size_t at = caption.find(c);
    if (at == std::string::npos) continue;
    const bool start = at == 0 || caption[at - 1] == ' ';
    const size_t end = at + c.size();
    if (start && (end == caption.size() || caption[end] == ' ' || caption[end] == ',' || caption[end] == ':')) return true;
  }
  return false;
}

TEST(VlCorpus, RelationsAreJudgedOnTheCamera) {
  VlCamera front;  // looking along +y from the front, above
  front.eye = {0, -1, 0.5};
  front.target = {0, 0, 0};
  front.fovy_deg = 45;
  const sim::Vec3 a{-0.1, 0, 0.02}, b{0.1, 0, 0.02};
  synth::VlView va = synth::vl_project(front, a), vb = synth::vl_project(front, b);
  va.size = vb.size = 0.02;
  EXPECT_LT(va.u, 0.5);
  EXPECT_GT(vb.u, 0.5);
  EXPECT_NEAR(va.v, vb.v, 1e-12);
  EXPECT_TRUE(synth::vl_relation_holds(VlRelation::LeftOf, va, vb));
  EXPECT_FALSE(synth::vl_relation_holds(VlRelation::RightOf, va, vb));
  EXPECT_TRUE(synth::vl_relation_holds(VlRelation::RightOf, vb, va));
  EXPECT_FALSE(synth::vl_relation_holds(VlRelation::InFrontOf, va, vb));  // same depth
  EXPECT_FALSE(synth::vl_relation_holds(VlRelation::Behind, va, vb));
  // From behind, left and right swap.
  VlCamera back = front;
  back.eye = {0, 1, 0.5};
  synth::VlView ba = synth::vl_project(back, a), bb = synth::vl_project(back, b);
  ba.size = bb.size = 0.02;
  EXPECT_TRUE(synth::vl_relation_holds(VlRelation::RightOf, ba, bb));
  EXPECT_FALSE(synth::vl_relation_holds(VlRelation::LeftOf, ba, bb));
  // Depth: the nearer of two points on the view axis is in front.
  const sim::Vec3 near{0, -0.2, 0.02}, far{0, 0.2, 0.02};
  synth::VlView vn = synth::vl_project(front, near), vf = synth::vl_project(front, far);
  vn.size = vf.size = 0.02;
  EXPECT_NEAR(vn.u, 0.5, 1e-12);
  EXPECT_TRUE(synth::vl_relation_holds(VlRelation::InFrontOf, vn, vf));
  EXPECT_TRUE(synth::vl_relation_holds(VlRelation::Behind, vf, vn));
  EXPECT_FALSE(synth::vl_relation_holds(VlRelation::LeftOf, vn, vf));  // same u: neither side
  EXPECT_FALSE(synth::vl_relation_holds(VlRelation::RightOf, vn, vf));
  // Too close to call: 2 % of the width apart is below the margin.
  synth::VlView c1 = va, c2 = va;
  c2.u += 0.02;
  EXPECT_FALSE(synth::vl_relation_holds(VlRelation::LeftOf, c1, c2));
}

// A lone red sphere on the dark floor: the red pixels' centroid is where vl_project puts its centre,
// within a pixel at 64 px, so the relations judged on projections are those of the picture.
TEST(VlCorpus, ProjectionMatchesThePicture) {
  SKIP_WITHOUT_EGL();
  synth::VlStudio studio({64});
  for (const double yaw : {0.3, 2.0, 4.0}) {
    synth::VlScene s;
    s.surface = 3;  // dark floor
    synth::VlObject o;
    o.shape = 1;  // sphere
    o.colour = 0;
    o.material = 0;
    o.geom_size = {0.025, 0, 0};
    o.height = 0.05;
    o.radius = o.footprint = 0.025;
    o.rgb = {0.9, 0.05, 0.05};
    o.x = 0.08 * std::cos(2 * yaw);  // the object and the camera turn at different rates
    o.y = 0.08 * std::sin(2 * yaw);
    s.objects = {o};
    s.camera.eye = {0.45 * std::cos(yaw + 1.0), 0.45 * std::sin(yaw + 1.0), 0.3};
    s.camera.target = {0, 0, 0.02};
    s.camera.fovy_deg = 45;
    s.light.key_shadow = false;
    studio.pose(s);
    const std::vector<synth::VlView> views = studio.views(s);
    ASSERT_EQ(views.size(), 1u);
    EXPECT_GT(views[0].visible, 0.95);
    const std::vector<uint8_t> rgb = studio.render(64);
    double su = 0, sv = 0, count = 0;
    for (int r = 0; r < 64; ++r)
      for (int c = 0; c < 64; ++c) {
        const uint8_t* p = rgb.data() + (r * 64 + c) * 3;
        if (p[0] > 60 && p[0] > 2 * p[1] + 20 && p[0] > 2 * p[2] + 20) su += c + 0.5, sv += r + 0.5, count += 1;
      }
    ASSERT_GT(count, 10) << "no red pixels at yaw " << yaw;
    EXPECT_NEAR(su / count / 64, views[0].u, 0.015) << "yaw " << yaw;
    EXPECT_NEAR(sv / count / 64, views[0].v, 0.02) << "yaw " << yaw;
  }
}

TEST(VlCorpus, ComposedScenesShowWhatTheirCaptionsName) {
  SKIP_WITHOUT_EGL();
  synth::VlStudio studio({32});
  std::vector<synth::VlView> views;
  int relations = 0;
  for (int64_t i = 0; i < 40; ++i) {
    const uint64_t seed = synth::vl_image_seed(5, i);
    const synth::VlScene s = synth::compose_vl_scene(seed, studio, views);
    ASSERT_GE(s.objects.size(), 1u);
    ASSERT_LE(s.objects.size(), 4u);
    for (const synth::VlView& v : views) EXPECT_TRUE(synth::vl_visible(v)) << "image " << i;
    const std::vector<std::string> caps = synth::vl_captions(s, views, seed);
    ASSERT_GE(caps.size(), 3u);
    ASSERT_LE(caps.size(), 5u);
    for (const std::string& c : caps) {
      EXPECT_FALSE(c.empty());
      EXPECT_TRUE(names_a_colour(c)) << c;
      relations += c.find(" left of ") != std::string::npos || c.find(" behind ") != std::string::npos ||
                   c.find(" right of ") != std::string::npos || c.find(" in front of ") != std::string::npos;
    }
    // The first caption names every object's colour.
    for (const synth::VlObject& o : s.objects)
      EXPECT_NE(caps[0].find(synth::vl_colours()[static_cast<size_t>(o.colour)]), std::string::npos) << caps[0];
    EXPECT_EQ(synth::vl_captions(s, views, seed), caps);  // deterministic
  }
  EXPECT_GT(relations, 5);
}

class VlCorpusFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      synth::VlStudio probe({16});
    } catch (const sim::EglError& e) {
      if (e.unavailable()) skip_ = e.what();
      else throw;
    }
    if (!skip_.empty()) return;
    a_ = scratch("a");
    b_ = scratch("b");
    const std::string cmd = kVtla + " datagen vl-corpus --n 12 --seed 3 --workers 2 --quiet --out " + a_.string() + " >" +
                            (a_.string() + ".log") + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << slurp(a_.string() + ".log");
    synth::VlCorpusOptions opt;
    opt.n = 6;
    opt.seed = 3;
    opt.workers = 1;
    synth::generate_vl_corpus(b_.string(), opt);
  }
  void SetUp() override {
    if (!skip_.empty()) GTEST_SKIP() << "EGL unavailable on this machine: " << skip_;
  }
  // A copy of corpus A to break.
  static fs::path copy_of_a(const std::string& name) {
    const fs::path p = scratch(name);
    fs::copy(a_, p, fs::copy_options::recursive);
    return p;
  }
  static inline fs::path a_, b_;
  static inline std::string skip_;
};

TEST_F(VlCorpusFiles, RoundTripAndDeterminism) {
  const VlCorpus a = read_vl_corpus(a_.string(), 64), b = read_vl_corpus(b_.string(), 64);
  ASSERT_EQ(a.size(), 12);
  ASSERT_EQ(b.size(), 6);
  EXPECT_EQ(a.image_size, 64);
  EXPECT_EQ(a.images.shape, (std::vector<int64_t>{12, 64, 64, 3}));
  ASSERT_EQ(a.captions.size(), 12u);
  ASSERT_EQ(a.held_out.size(), 12u);
  const int64_t per = 64 * 64 * 3;
  for (int64_t k = 0; k < 6; ++k) {
    EXPECT_TRUE(std::equal(a.images.row(k), a.images.row(k) + per, b.images.row(k))) << "image " << k << " differs between --n 12 and --n 6";
    EXPECT_EQ(a.captions[static_cast<size_t>(k)], b.captions[static_cast<size_t>(k)]);
    EXPECT_EQ(a.held_out[static_cast<size_t>(k)], b.held_out[static_cast<size_t>(k)]);
  }
  int64_t held = 0;
  for (int64_t k = 0; k < 12; ++k) {
    const auto& caps = a.captions[static_cast<size_t>(k)];
    EXPECT_GE(caps.size(), 3u);
    EXPECT_LE(caps.size(), 5u);
    for (const std::string& c : caps) EXPECT_TRUE(names_a_colour(c)) << c;
    EXPECT_EQ(a.held_out[static_cast<size_t>(k)], synth::vl_held_out(3, k, 0.1) ? 1 : 0);
    held += a.held_out[static_cast<size_t>(k)];
    // A rendered picture, not a blank: many distinct colours.
    std::set<int> seen;
    for (int64_t p = 0; p < 64 * 64; ++p) {
      const uint8_t* px = a.images.row(k) + p * 3;
      seen.insert(px[0] << 16 | px[1] << 8 | px[2]);
    }
    EXPECT_GT(seen.size(), 50u) << "image " << k;
  }
  // Images differ from one another.
  EXPECT_FALSE(std::equal(a.images.row(0), a.images.row(0) + per, a.images.row(1)));
  const std::string meta = slurp(a_ / "meta.yaml");
  EXPECT_NE(meta.find("count: 12\n"), std::string::npos) << meta;
  EXPECT_NE(meta.find("held_out: " + std::to_string(held) + "\n"), std::string::npos) << meta;
  EXPECT_NE(meta.find("image_sizes: [64]\n"), std::string::npos) << meta;
  EXPECT_TRUE(fs::is_regular_file(a_ / "preview.png"));
  EXPECT_NE(slurp(a_ / "preview.md").find(a.captions[0][0]), std::string::npos);
  // No temp folder left beside it.
  for (const auto& e : fs::directory_iterator(a_.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".a.tmp"), std::string::npos) << e.path();
  // The summary line.
  EXPECT_NE(slurp(a_.string() + ".log").find("vl-corpus: 12 images"), std::string::npos) << slurp(a_.string() + ".log");
}

TEST_F(VlCorpusFiles, ReaderErrorsNameTheFile) {
  {  // a truncated images file
    const fs::path d = copy_of_a("truncated");
    const fs::path f = d / "images_64.safetensors";
    fs::resize_file(f, fs::file_size(f) / 2);
    const std::string e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find(f.string()), std::string::npos) << e;
  }
  {  // a size that was not rendered
    const std::string e = test::error_of([&] { read_vl_corpus(a_.string(), 224); });
    EXPECT_NE(e.find((a_ / "meta.yaml").string()), std::string::npos) << e;
    EXPECT_NE(e.find("224"), std::string::npos) << e;
    EXPECT_NE(e.find("sizes there: 64"), std::string::npos) << e;
  }
  {  // meta.yaml says 11 images, the images file holds 12
    const fs::path d = copy_of_a("count");
    std::string meta = slurp(d / "meta.yaml");
    meta.replace(meta.find("count: 12"), 9, "count: 11");
    spit(d / "meta.yaml", meta);
    const std::string e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find((d / "images_64.safetensors").string()), std::string::npos) << e;
    EXPECT_NE(e.find("holds 12 images, meta.yaml says 11"), std::string::npos) << e;
  }
  {  // captions for fewer images than there are
    const fs::path d = copy_of_a("short");
    std::string tsv = slurp(d / "captions.tsv");
    tsv = tsv.substr(0, tsv.find("\n11\t") + 1);
    spit(d / "captions.tsv", tsv);
    const std::string e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find((d / "captions.tsv").string()), std::string::npos) << e;
    EXPECT_NE(e.find("captions for 11 images"), std::string::npos) << e;
  }
  {  // an image in the middle without captions
    const fs::path d = copy_of_a("gap");
    std::string tsv = slurp(d / "captions.tsv"), kept;
    std::istringstream in(tsv);
    int line = 0, first_after = 0;
    for (std::string row; std::getline(in, row);) {
      ++line;
      if (row.rfind("4\t", 0) == 0) continue;
      if (row.rfind("5\t", 0) == 0 && first_after == 0) first_after = static_cast<int>(std::count(kept.begin(), kept.end(), '\n')) + 1;
      kept += row + "\n";
    }
    spit(d / "captions.tsv", kept);
    const std::string e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find((d / "captions.tsv").string() + ":" + std::to_string(first_after)), std::string::npos) << e;
    EXPECT_NE(e.find("image 4 has no captions"), std::string::npos) << e;
  }
  {  // not UTF-8
    const fs::path d = copy_of_a("utf8");
    std::string tsv = slurp(d / "captions.tsv");
    tsv.insert(tsv.find('\n', tsv.find('\n') + 1) - 2, "\xC3\x28");
    spit(d / "captions.tsv", tsv);
    const std::string e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find((d / "captions.tsv").string() + ":2"), std::string::npos) << e;
    EXPECT_NE(e.find("UTF-8"), std::string::npos) << e;
  }
  {  // missing files
    const fs::path d = copy_of_a("missing");
    fs::remove(d / "captions.tsv");
    std::string e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find((d / "captions.tsv").string() + ": missing file"), std::string::npos) << e;
    fs::remove(d / "images_64.safetensors");
    e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find((d / "images_64.safetensors").string() + ": missing file"), std::string::npos) << e;
    fs::remove(d / "meta.yaml");
    e = test::error_of([&] { read_vl_corpus(d.string(), 64); });
    EXPECT_NE(e.find((d / "meta.yaml").string() + ": missing file"), std::string::npos) << e;
  }
  // The generator refuses to overwrite a folder that is not a corpus, and replaces a corpus.
  {
    const fs::path d = scratch("not_a_corpus");
    fs::create_directories(d);
    spit(d / "keep.txt", "mine");
    synth::VlCorpusOptions opt;
    opt.n = 1;
    const std::string e = test::error_of([&] { synth::generate_vl_corpus(d.string(), opt); });
    EXPECT_NE(e.find("neither empty nor a vision-language corpus"), std::string::npos) << e;
    EXPECT_TRUE(fs::exists(d / "keep.txt"));
  }
}

// Byte flips, truncations and junk in each file: the reader returns or throws vtla::Error.
TEST_F(VlCorpusFiles, HostileFilesGiveErrorsNotCrashes) {
  const fs::path d = copy_of_a("hostile");
  std::mt19937_64 r(11);
  int errors = 0, reads = 0;
  for (const char* name : {"meta.yaml", "captions.tsv", "images_64.safetensors"}) {
    const std::string original = slurp(a_ / name);
    for (int k = 0; k < 40; ++k) {
      std::string bytes = original;
      const int kind = static_cast<int>(r() % 4);
      if (kind == 0) bytes.resize(r() % (bytes.size() + 1));
      else if (kind == 1)
        for (int j = 0; j < 8; ++j) bytes[r() % bytes.size()] = static_cast<char>(r());
      else if (kind == 2)
        for (int j = 0; j < 4; ++j) bytes[r() % std::min<size_t>(bytes.size(), 200)] = static_cast<char>(r());  // the header
      else bytes.insert(r() % bytes.size(), std::string(1 + r() % 64, static_cast<char>(r())));
      spit(d / name, bytes);
      try {
        const VlCorpus c = read_vl_corpus(d.string(), 64);
        EXPECT_EQ(c.captions.size(), static_cast<size_t>(c.size()));
        ++reads;
      } catch (const Error&) {
        ++errors;
      }
    }
    spit(d / name, original);
  }
  EXPECT_GT(errors, 30);
  EXPECT_EQ(errors + reads, 120);
}

}  // namespace
}  // namespace vtla
