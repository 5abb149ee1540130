// ObjTac: write/read round trip on tiny synthetic objects, mp4 decoding, timestamp sync,
// meta.yaml validation with line numbers, and object/trial split disjointness.
#include <filesystem>
#include <fstream>
#include <set>

#include "data_test_util.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/format.hpp"

namespace vtla {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// A trial whose video frame f is a flat colour (value 40 f + 20 + 10 k) and whose tactile sample i
// has fz = i: after lossy mp4 coding the colour still identifies the frame, fz the sample.
ObjTacTrial tiny_trial(int64_t k, int64_t frames = 4, int64_t samples = 8) {
  ObjTacTrial t;
  t.video = ByteArray({frames, 32, 32, 3});
  for (int64_t f = 0; f < frames; ++f) {
    t.video_timestamps.push_back(static_cast<double>(f) / 30.0);
    std::fill_n(t.video.row(f), t.video.row_size(), static_cast<uint8_t>(40 * f + 20 + 10 * k));
  }
  t.tactile.forces = FloatArray({samples, 5, 3});
  for (int64_t i = 0; i < samples; ++i) {
    t.tactile.timestamps.push_back(static_cast<double>(i) / 60.0);
    for (int64_t x = 0; x < 5; ++x) {
      float* p = t.tactile.forces.row(i) + x * 3;
      p[0] = 0.1f * static_cast<float>(x);
      p[1] = -0.2f;
      p[2] = static_cast<float>(i);
    }
  }
  return t;
}

ObjectMeta meta(const std::string& name, const std::string& material, const std::string& hardness) {
  return {name, material, "smooth", hardness, "A small " + material + " thing."};
}

class ObjTac : public TempDir {};

TEST_F(ObjTac, RoundTripAndSynchronisedSamples) {
  const std::string root = path("objtac");
  const std::string cup = write_objtac_object(root, meta("Metal Cup", "metal", "rigid"));
  const std::string toy = write_objtac_object(root, meta("plush toy", "fabric", "soft"));
  EXPECT_EQ(fs::path(cup).filename(), "metal_cup");
  for (const std::string& d : {cup, toy})
    for (int64_t k = 0; k < 2; ++k) write_objtac_trial(d, k, tiny_trial(k));

  ObjTacDataset ds(root);
  ASSERT_EQ(ds.objects().size(), 2u);
  EXPECT_EQ(ds.objects()[0].meta.name, "Metal Cup");
  EXPECT_EQ(ds.objects()[0].meta.material, "metal");
  EXPECT_EQ(ds.objects()[1].meta.hardness, "soft");
  EXPECT_EQ(ds.objects()[0].trials, (std::vector<std::string>{"trial_0", "trial_1"}));

  // Raw streams read back exactly; the video decodes to the right count and size.
  const ObjTacTrial ref = tiny_trial(1);
  const TactileStream tac = read_objtac_tactile(ds.trial_dir(0, 1));
  EXPECT_EQ(tac.timestamps, ref.tactile.timestamps);
  EXPECT_EQ(tac.forces.shape, ref.tactile.forces.shape);
  EXPECT_EQ(tac.forces.data, ref.tactile.forces.data);
  EXPECT_EQ(read_objtac_video_timestamps(ds.trial_dir(0, 1)), ref.video_timestamps);
  const ByteArray video = read_objtac_video(ds.trial_dir(0, 1));
  EXPECT_EQ(video.shape, (std::vector<int64_t>{4, 32, 32, 3}));
  for (int64_t f = 0; f < 4; ++f) EXPECT_NEAR(video.row(f)[32 * 16 * 3 + 16 * 3], 40 * f + 30, 6) << "frame " << f;

  // Video at 30 FPS, tactile at 60 Hz from the same clock: frame f pairs with sample 2f.
  int64_t dropped = -1;
  const auto samples = ds.samples({1, 0}, &dropped);
  EXPECT_EQ(dropped, 0);
  ASSERT_EQ(samples.size(), 4u);
  for (int64_t f = 0; f < 4; ++f) {
    const ObjTacSample& s = samples[static_cast<size_t>(f)];
    EXPECT_EQ(s.frame, f);
    EXPECT_EQ(s.tactile_index, 2 * f);
    EXPECT_EQ(s.forces.shape, (std::vector<int64_t>{5, 3}));
    EXPECT_EQ(s.forces.data[2], static_cast<float>(2 * f));
    EXPECT_EQ(s.image.shape, (std::vector<int64_t>{32, 32, 3}));
    EXPECT_EQ(s.text, "A small fabric thing. Material: fabric. Roughness: smooth. Hardness: soft.");
  }
}

TEST_F(ObjTac, TrialWithBadShapesIsRejected) {
  const std::string d = write_objtac_object(path("r"), meta("cup", "glass", "rigid"));
  ObjTacTrial t = tiny_trial(0);
  t.video_timestamps.pop_back();
  EXPECT_THROW(write_objtac_trial(d, 0, t), Error);
  t = tiny_trial(0);
  t.tactile.timestamps[3] = t.tactile.timestamps[2];  // not increasing
  EXPECT_THROW(write_objtac_trial(d, 0, t), Error);
  t = tiny_trial(0);
  t.tactile.forces.data[0] = std::nanf("");
  EXPECT_THROW(write_objtac_trial(d, 0, t), Error);
}

TEST(ObjTacSync, NearestAndLatestNotAfterWithTolerance) {
  // Dyadic values, so ties and tolerance edges are exact in binary.
  const std::vector<double> tactile = {0.0, 0.25, 0.5, 0.75};
  const std::vector<double> video = {-1.0, 0.0, 0.0625, 0.125, 0.1875, 0.4375, 0.8125, 1.0};
  SyncOptions nearest{SyncRule::Nearest, 0.125};
  // -1: nothing within 0.125; 0.125 is a tie between 0.0 and 0.25 -> the earlier; 1.0 is too far.
  EXPECT_EQ(sync_indices(video, tactile, nearest), (std::vector<int64_t>{-1, 0, 0, 0, 1, 2, 3, -1}));
  SyncOptions causal{SyncRule::LatestNotAfter, 0.25};
  // Never a sample from the future: 0.1875 takes 0.0 (not the nearer 0.25); 1.0 is exactly 0.25 away.
  EXPECT_EQ(sync_indices(video, tactile, causal), (std::vector<int64_t>{-1, 0, 0, 0, 0, 1, 3, 3}));
  EXPECT_EQ(sync_indices(video, {}, nearest), std::vector<int64_t>(video.size(), -1));
}

void write_text(const std::string& p, const std::string& text) {
  fs::create_directories(fs::path(p).parent_path());
  std::ofstream(p) << text;
}

void expect_meta_error(const std::string& p, const std::string& where, const std::string& what) {
  try {
    parse_object_meta(p);
    FAIL() << "expected an Error for " << p;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST_F(ObjTac, MetaValidationNamesFileAndLine) {
  const std::string ok = "name: mug\nmaterial: ceramic\nroughness: smooth\nhardness: rigid\ndescription: a mug\n";
  write_text(path("ok/meta.yaml"), ok);
  EXPECT_EQ(parse_object_meta(path("ok/meta.yaml")).material, "ceramic");

  const std::string p = path("bad/meta.yaml");
  write_text(p, "name: mug\nroughness: smooth\nmaterial: stone\nhardness: rigid\ndescription: a mug\n");
  expect_meta_error(p, p + ":3:", "material 'stone' is not one of plastic, glass, wood");
  write_text(p, "name: mug\nmaterial: wood\nroughness: bumpy\nhardness: rigid\ndescription: a mug\n");
  expect_meta_error(p, p + ":3:", "roughness 'bumpy'");
  write_text(p, "name: mug\nmaterial: wood\nroughness: rough\nhardness: squishy\ndescription: a mug\n");
  expect_meta_error(p, p + ":4:", "hardness 'squishy'");
  write_text(p, "name: mug\nmaterial: wood\nroughness: rough\nhardness: soft\n");
  expect_meta_error(p, p, "missing key 'description'");
  write_text(p, ok + "colour: red\n");
  expect_meta_error(p, p + ":6:", "unknown key 'colour'");
  write_text(p, "name: mug\nmaterial: [wood]\nroughness: rough\nhardness: soft\ndescription: d\n");
  expect_meta_error(p, p + ":2:", "material must be a string");
  EXPECT_THROW(write_object_meta(path("w/meta.yaml"), meta("x", "stone", "rigid")), Error);
}

TEST_F(ObjTac, SplitsNeverShareObjectsOrTrials) {
  const std::string root = path("many");
  // Metadata only: splitting needs no streams. 12 objects with 2-5 trial folders each.
  for (int o = 0; o < 12; ++o) {
    const std::string d = write_objtac_object(root, meta("obj " + std::to_string(o), objtac_materials()[o % 10], "rigid"));
    for (int k = 0; k < 2 + o % 4; ++k) fs::create_directories(fs::path(d) / ("trial_" + std::to_string(k)));
  }
  ObjTacDataset ds(root);
  const size_t n_trials = ds.all_trials().size();
  for (SplitBy by : {SplitBy::Object, SplitBy::Trial}) {
    const ObjTacSplit s = ds.split(by, 0.2, 0.2, 7);
    std::set<TrialRef> seen;
    for (const auto* part : {&s.train, &s.val, &s.test})
      for (const TrialRef& r : *part) EXPECT_TRUE(seen.insert(r).second) << "trial in two splits";
    EXPECT_EQ(seen.size(), n_trials);  // every trial in exactly one split
    EXPECT_FALSE(s.val.empty());
    EXPECT_FALSE(s.test.empty());
    if (by == SplitBy::Object) {
      auto objects = [](const std::vector<TrialRef>& v) { std::set<size_t> o; for (auto& r : v) o.insert(r.object); return o; };
      const auto tr = objects(s.train), va = objects(s.val), te = objects(s.test);
      for (size_t o : va) EXPECT_EQ(tr.count(o) + te.count(o), 0u) << "object " << o << " in two splits";
      for (size_t o : te) EXPECT_EQ(tr.count(o), 0u) << "object " << o << " in two splits";
      EXPECT_EQ(va.size(), 2u);  // round(0.2 * 12) objects
      EXPECT_EQ(te.size(), 2u);
    }
    // Deterministic for a seed, different for another.
    const ObjTacSplit again = ds.split(by, 0.2, 0.2, 7);
    EXPECT_EQ(again.test, s.test);
    EXPECT_EQ(again.train, s.train);
    bool differs = false;
    for (uint64_t seed = 8; seed < 12 && !differs; ++seed) differs = ds.split(by, 0.2, 0.2, seed).test != s.test;
    EXPECT_TRUE(differs);
  }
  EXPECT_THROW(ds.split(SplitBy::Object, 0.6, 0.6, 1), Error);
}

}  // namespace
}  // namespace vtla
