// vtla probe: Student's t against tabulated quantiles, the linear probe on separable and on random
// features, the probe table, a scratch encoder probed end to end on a small ObjTac written here (the
// library and the command line), and one clear Error for each kind of bad input.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/eval/t_interval.hpp"
#include "vtla/objtac/encoder_probe.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/objtac/sensors.hpp"
#include "vtla/policy/threading.hpp"

namespace vtla {
namespace {

namespace fs = std::filesystem;
using test::error_of;

std::string read_file(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  std::ostringstream s;
  s << is.rdbuf();
  return s.str();
}

// --- Student's t -------------------------------------------------------------------------------

TEST(TInterval, QuantilesMatchTables) {
  // t_{0.975, df} from the standard tables (R's qt(0.975, df)).
  EXPECT_NEAR(eval::student_t_quantile(0.975, 1), 12.7062047, 1e-6);
  EXPECT_NEAR(eval::student_t_quantile(0.975, 2), 4.3026527, 1e-6);
  EXPECT_NEAR(eval::student_t_quantile(0.975, 4), 2.7764451, 1e-6);
  EXPECT_NEAR(eval::student_t_quantile(0.975, 9), 2.2621572, 1e-6);
  EXPECT_NEAR(eval::student_t_quantile(0.975, 29), 2.0452296, 1e-6);
  EXPECT_NEAR(eval::student_t_quantile(0.975, 1e7), 1.9599640, 1e-5);  // the normal limit
  EXPECT_NEAR(eval::student_t_quantile(0.95, 4), 2.1318468, 1e-6);
  EXPECT_NEAR(eval::student_t_quantile(0.025, 4), -2.7764451, 1e-6);
  EXPECT_DOUBLE_EQ(eval::student_t_quantile(0.5, 3), 0.0);
  EXPECT_NEAR(eval::student_t_cdf(2.7764451, 4), 0.975, 1e-8);
  EXPECT_NEAR(eval::student_t_cdf(-1.0, 1), 0.25, 1e-12);  // Cauchy: 1/2 + atan(t)/pi
  EXPECT_THROW(eval::student_t_quantile(1.0, 4), Error);
  EXPECT_THROW(eval::student_t_quantile(0.975, 0), Error);
}

TEST(TInterval, MeanAndHalfWidth) {
  const eval::TInterval t = eval::mean_t_interval({0.5, 0.6, 0.7, 0.8, 0.9});
  EXPECT_EQ(t.n, 5);
  EXPECT_NEAR(t.mean, 0.7, 1e-12);
  EXPECT_NEAR(t.std, std::sqrt(0.025), 1e-12);
  EXPECT_NEAR(t.half_width, 2.7764451 * std::sqrt(0.025) / std::sqrt(5.0), 1e-7);
  EXPECT_EQ(eval::mean_t_interval({0.4}).half_width, 0.0);
  EXPECT_EQ(eval::mean_t_interval({}).n, 0);
}

// --- the linear probe --------------------------------------------------------------------------

struct Synthetic {
  FloatArray x;
  std::vector<ProbeTarget> targets;
  std::vector<size_t> train, test;
};

// N rows of D features: material c (10 classes) raises feature c by `margin`, the two binary targets
// set features 10 and 11 to +-margin; unit-free noise of std 0.3 on every feature. With
// `shuffle_labels`, the labels are drawn independently of the features.
Synthetic synthetic(int64_t n, int64_t d, float margin, bool shuffle_labels, uint64_t seed) {
  std::mt19937 rng(static_cast<uint32_t>(seed));
  std::normal_distribution<float> noise(0.f, 0.3f);
  Synthetic s;
  s.x = FloatArray({n, d});
  s.targets = {{"material", 10, {}}, {"roughness", 2, {}}, {"hardness", 2, {}}};
  for (int64_t i = 0; i < n; ++i) {
    const int m = static_cast<int>(rng() % 10), r = static_cast<int>(rng() % 2), h = static_cast<int>(rng() % 2);
    float* row = s.x.row(i);
    for (int64_t j = 0; j < d; ++j) row[j] = noise(rng);
    row[m] += margin;
    row[10] += r ? margin : -margin;
    row[11] += h ? margin : -margin;
    s.targets[0].labels.push_back(shuffle_labels ? static_cast<int>(rng() % 10) : m);
    s.targets[1].labels.push_back(shuffle_labels ? static_cast<int>(rng() % 2) : r);
    s.targets[2].labels.push_back(shuffle_labels ? static_cast<int>(rng() % 2) : h);
    (i % 10 < 7 ? s.train : s.test).push_back(static_cast<size_t>(i));
  }
  return s;
}

TEST(LinearProbe, SeparableFeaturesReachFullAccuracy) {
  set_threads(1);
  const Synthetic s = synthetic(3000, 16, 2.0f, false, 1);
  const std::vector<LinearProbeResult> r = linear_probe(s.x, s.targets, s.train, s.test);  // the protocol's defaults
  ASSERT_EQ(r.size(), 3u);
  for (const LinearProbeResult& t : r) {
    EXPECT_GE(t.accuracy, 0.98) << t.target;
    EXPECT_LT(t.chance, 0.7) << t.target;
  }
  EXPECT_EQ(r[0].target, "material");
  // Deterministic: the same seed gives the same probe.
  EXPECT_EQ(linear_probe(s.x, s.targets, s.train, s.test)[0].accuracy, r[0].accuracy);
}

TEST(LinearProbe, StandardisedFeaturesDoNotDependOnTheirScale) {
  // What a random ViT gives on faint tactile images: features of order 1 varying by 1e-4.
  set_threads(1);
  Synthetic s = synthetic(3000, 16, 2.0f, false, 1);
  for (float& v : s.x.data) v = 1.0f + 1e-4f * v;
  for (const LinearProbeResult& t : linear_probe(s.x, s.targets, s.train, s.test)) EXPECT_GE(t.accuracy, 0.98) << t.target;
  LinearProbeOptions raw;
  raw.standardize = false;  // the fixed learning rate cannot reach weights of 1e4: no better than the majority
  for (const LinearProbeResult& t : linear_probe(s.x, s.targets, s.train, s.test, raw))
    EXPECT_LT(t.accuracy, t.chance + 0.1) << t.target;
}

TEST(LinearProbe, RandomLabelsStayNearChance) {
  set_threads(1);
  const Synthetic s = synthetic(1500, 32, 2.0f, true, 2);
  const std::vector<LinearProbeResult> r = linear_probe(s.x, s.targets, s.train, s.test);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_LT(r[0].accuracy, 0.2);  // 10 classes: chance ~0.1 (450 test rows, std ~0.014)
  for (size_t k = 1; k < 3; ++k) {
    EXPECT_NEAR(r[k].accuracy, 0.5, 0.08) << r[k].target;
    EXPECT_NEAR(r[k].chance, 0.5, 0.08) << r[k].target;
  }
}

TEST(LinearProbe, BadInputIsAnError) {
  const Synthetic s = synthetic(20, 12, 1.0f, false, 3);
  std::vector<ProbeTarget> t = s.targets;
  t[1].labels.pop_back();
  EXPECT_NE(error_of([&] { linear_probe(s.x, t, s.train, s.test); }).find("19 labels for 20"), std::string::npos);
  t = s.targets;
  t[2].labels[0] = 2;
  EXPECT_NE(error_of([&] { linear_probe(s.x, t, s.train, s.test); }).find("label 2 outside [0, 2)"), std::string::npos);
  EXPECT_NE(error_of([&] { linear_probe(s.x, s.targets, s.train, {}); }).find("non-empty"), std::string::npos);
  EXPECT_NE(error_of([&] { linear_probe(s.x, s.targets, s.train, {99}); }).find("out of range"), std::string::npos);
}

// --- the table ---------------------------------------------------------------------------------

std::vector<EncoderProbeRow> rows_of(const std::string& encoder, double acc, int splits = 5) {
  std::vector<EncoderProbeRow> out;
  for (int k = 0; k < splits; ++k)
    for (const char* t : {"material", "roughness", "hardness"})
      out.push_back({encoder, t, k, static_cast<uint64_t>(k), acc + 0.01 * k, 0.5, 100, 40});
  return out;
}

TEST(ProbeTable, CsvRoundTripMergeAndMarkdown) {
  std::vector<EncoderProbeRow> rows = rows_of("scratch", 0.3);
  rows.push_back({"odd, \"name\"", "material", 0, 0, 0.25, 0.1, 1, 2});
  const std::vector<EncoderProbeRow> back = parse_encoder_probe_csv(encoder_probe_csv(rows), "probe.csv");
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(back.back().encoder, "odd, \"name\"");
  EXPECT_EQ(back[4].target, "roughness");
  EXPECT_EQ(back[4].split, 1);
  EXPECT_NEAR(back[4].accuracy, 0.31, 1e-9);
  EXPECT_EQ(back[4].n_test, 40u);
  EXPECT_NE(error_of([] { parse_encoder_probe_csv("encoder,target\n", "p.csv"); }).find("p.csv:1"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_encoder_probe_csv(encoder_probe_csv(rows_of("a", 0.1)) + "a,b,1\n", "p.csv"); })
                .find("p.csv:17: expected 8 fields"),
            std::string::npos);

  // A re-probed encoder keeps its place; a new one goes last.
  std::vector<EncoderProbeRow> all = merge_encoder_probe_rows(rows_of("scratch", 0.3), rows_of("clip", 0.5));
  all = merge_encoder_probe_rows(all, rows_of("scratch", 0.6, 3));
  ASSERT_EQ(all.size(), 9u + 15u);
  EXPECT_EQ(all.front().encoder, "scratch");
  EXPECT_NEAR(all.front().accuracy, 0.6, 1e-12);
  EXPECT_EQ(all.back().encoder, "clip");

  const std::string md = encoder_probe_markdown(merge_encoder_probe_rows(rows_of("scratch", 0.3), rows_of("clip", 0.5)));
  // 0.30 .. 0.34: mean 32.0 %, half-width 2.776 * 0.0158 / sqrt(5) = 2.0 %.
  EXPECT_NE(md.find("| Encoder | Material | Roughness | Hardness |"), std::string::npos) << md;
  EXPECT_NE(md.find("| scratch | 32.0 ± 2.0 | 32.0 ± 2.0 | 32.0 ± 2.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| clip | 52.0 ± 2.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| chance (majority) | 50.0 ± 0.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("over 5 splits"), std::string::npos) << md;
  EXPECT_LT(md.find("| scratch"), md.find("| clip"));
}

// --- end to end on a small ObjTac --------------------------------------------------------------

class Probe : public ::testing::Test {
 protected:
  void SetUp() override {
    set_threads(1);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("vtla_probe_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A paxini_gripper trial (54 taxels) as the ObjTac tests write them: `frames` flat video frames at
  // 30 FPS and 2 tactile samples per frame at 60 Hz. A soft object spreads its press over more taxels,
  // a rough one puts a bump pattern on it; the material sets the shear.
  static ObjTacTrial trial(const ObjectMeta& m, int64_t k, int64_t frames = 6) {
    ObjTacTrial t;
    t.video = ByteArray({frames, 32, 32, 3});
    for (int64_t f = 0; f < frames; ++f) {
      t.video_timestamps.push_back(static_cast<double>(f) / 30.0);
      std::fill_n(t.video.row(f), t.video.row_size(), static_cast<uint8_t>(40 * f + 20));
    }
    const int64_t samples = 2 * frames, taxels = 54;
    const auto& mats = objtac_materials();
    const float shear = static_cast<float>(std::find(mats.begin(), mats.end(), m.material) - mats.begin()) * 0.2f;
    t.tactile.forces = FloatArray({samples, taxels, 3});
    for (int64_t i = 0; i < samples; ++i) {
      t.tactile.timestamps.push_back(static_cast<double>(i) / 60.0);
      const float press = 1.0f + 0.3f * static_cast<float>(i + k);
      for (int64_t x = 0; x < taxels; ++x) {
        const int64_t r = x / 6, c = x % 6;
        const bool loaded = m.hardness == "soft" ? true : (r >= 3 && r < 6 && c >= 2 && c < 4);
        float* p = t.tactile.forces.row(i) + x * 3;
        p[0] = loaded ? shear : 0.f;
        p[1] = loaded ? -0.5f * shear : 0.f;
        p[2] = loaded ? press * (m.roughness == "rough" && (r + c) % 2 ? 2.0f : 1.0f) : 0.f;
      }
    }
    return t;
  }

  // `n` objects (materials in objtac_materials() order, alternating hardness and roughness), 2 trials each.
  std::string make_objtac(const std::string& name, int n) {
    const std::string root = path(name);
    const auto& mats = objtac_materials();
    for (int o = 0; o < n; ++o) {
      ObjectMeta m{"object " + std::to_string(o), mats[static_cast<size_t>(o) % mats.size()], o % 2 ? "rough" : "smooth",
                   o % 3 ? "rigid" : "soft", "A test object."};
      const std::string d = write_objtac_object(root, m);
      for (int64_t k = 0; k < 2; ++k) write_objtac_trial(d, k, trial(m, k));
    }
    return root;
  }

  fs::path dir_;
};

TEST_F(Probe, ScratchEncoderEndToEnd) {
  const std::string root = make_objtac("objtac", 8);
  ProbeEncoderSpec spec;
  spec.encoder = "scratch";
  const ProbeEncoderPlan plan = plan_probe_encoder(spec);
  EXPECT_EQ(plan.label, "scratch");
  EXPECT_EQ(plan.preset, "tactile_tac");
  EXPECT_TRUE(plan.weights.empty());
  EXPECT_EQ(plan.block.at("pooling").as_string(), "cls");
  EXPECT_EQ(plan.block.at("sensor").as_string(), "paxini_gripper");
  const ProbeEncoder enc = build_probe_encoder(plan, test::registry());
  EXPECT_EQ(enc.image_size, 32);  // the tiny scale's tactile_tac
  EXPECT_EQ(enc.width, 64);

  const ObjTacDataset data(root);
  size_t calls = 0;
  ObjTacFeatureOptions fo;
  fo.image_size = enc.image_size;
  fo.batch = 20;  // several encoder passes, one split across trials
  fo.progress = [&](size_t done, size_t total, size_t) {
    ++calls;
    EXPECT_EQ(total, 16u);
    EXPECT_LE(done, total);
  };
  const ObjTacFeatures f = objtac_encoder_features(data, *enc.encoder, fo);
  EXPECT_EQ(calls, 16u);
  EXPECT_EQ(f.trials, 16u);
  ASSERT_EQ(f.rows.size(), 16u * 6u);  // every frame has its tactile partner
  EXPECT_EQ(f.x.shape, (std::vector<int64_t>{96, 64}));
  ASSERT_EQ(f.targets.size(), 3u);
  EXPECT_EQ(f.targets[0].labels[6 * 2 * 3], 3);  // object 3 (folders sort as object_0 ..): material index 3
  // Batching does not change a feature: a pass of 1 gives the same rows.
  fo.batch = 1;
  fo.progress = nullptr;
  const ObjTacFeatures one = objtac_encoder_features(data, *enc.encoder, fo);
  for (size_t i = 0; i < f.x.data.size(); ++i) ASSERT_NEAR(one.x.data[i], f.x.data[i], 1e-5) << i;

  EncoderProbeOptions po;
  po.splits = 5;
  const std::vector<EncoderProbeRow> rows = run_encoder_probe(data, f, "scratch", po);
  ASSERT_EQ(rows.size(), 15u);
  for (const EncoderProbeRow& r : rows) {
    EXPECT_EQ(r.n_test + r.n_train, 96u);
    EXPECT_EQ(r.n_test, 2u * 2u * 6u);  // round(0.3 * 8) = 2 objects x 2 trials x 6 samples
    EXPECT_GE(r.accuracy, 0.0);
    EXPECT_LE(r.accuracy, 1.0);
    EXPECT_EQ(r.seed, static_cast<uint64_t>(r.split));
  }
  const std::string out = path("table");
  write_encoder_probe(out, rows);
  std::vector<EncoderProbeRow> renamed = rows;
  for (auto& r : renamed) r.encoder = "again";
  const std::vector<EncoderProbeRow> all = write_encoder_probe(out, renamed);
  EXPECT_EQ(all.size(), 30u);
  const std::string md = read_file(out + "/probe.md");
  EXPECT_NE(md.find("| scratch | "), std::string::npos) << md;
  EXPECT_NE(md.find("| again | "), std::string::npos) << md;
  EXPECT_NE(md.find("| chance (majority) | "), std::string::npos) << md;
  EXPECT_EQ(parse_encoder_probe_csv(read_file(out + "/probe.csv"), "probe.csv").size(), 30u);
}

TEST_F(Probe, CommandLineWritesAndMergesTheTable) {
  const std::string root = make_objtac("objtac", 6);
  const std::string out = path("table");
  const std::string vtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";
  const std::string env = std::string("VTLA_PLUGIN_PATH=") + VTLA_PLUGIN_DIR + " VTLA_WEIGHTS_DIR=" + path("weights") + " ";
  const std::string cmd = env + vtla + " probe --encoder scratch --data " + root + " --by object --epochs 5 --out " + out +
                          " > " + path("log.txt") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(path("log.txt"));
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(path("log.txt"));  // the same encoder again: replaced
  EXPECT_NE(read_file(path("log.txt")).find("| scratch |"), std::string::npos) << read_file(path("log.txt"));
  EXPECT_EQ(parse_encoder_probe_csv(read_file(out + "/probe.csv"), "probe.csv").size(), 15u);
  EXPECT_NE(read_file(out + "/probe.md").find("| scratch | "), std::string::npos);

  // Bad input: one line naming the problem, a non-zero exit.
  const std::string bad = env + vtla + " probe --encoder nope --data " + root + " > " + path("err.txt") + " 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  const std::string err = read_file(path("err.txt"));
  EXPECT_NE(err.find("vtla: error: --encoder nope: unknown encoder; known: scratch, clip, siglip, tac-vit, sa-vit"),
            std::string::npos)
      << err;
}

TEST_F(Probe, UnknownEncoderAndMissingWeightsAreErrors) {
  ProbeEncoderSpec spec;
  spec.encoder = "clipp";
  EXPECT_NE(error_of([&] { plan_probe_encoder(spec); }).find("known: scratch, clip, siglip, tac-vit, sa-vit"), std::string::npos);
  spec.encoder = path("absent.safetensors");
  EXPECT_NE(error_of([&] { plan_probe_encoder(spec); }).find("absent.safetensors: no such weights file"), std::string::npos);
  spec.encoder = "scratch";
  spec.scale = "huge";
  EXPECT_NE(error_of([&] { plan_probe_encoder(spec); }).find("known scales: "), std::string::npos);
  spec.scale = "tiny";
  spec.preset = "prompt";
  EXPECT_NE(error_of([&] { plan_probe_encoder(spec); }).find("preset 'prompt' is a encoder.text"), std::string::npos);
  spec.preset = "no_such_preset";
  EXPECT_NE(error_of([&] { plan_probe_encoder(spec); }).find("unknown preset 'no_such_preset'"), std::string::npos);

  const std::string weights = path("empty_weights");
  fs::create_directories(weights);
  struct Named {
    const char* encoder;
    const char* file;
    const char* command;
  };
  for (const Named& n : {Named{"clip", "clip_vision.safetensors", "vtla pretrain vision --arch clip"},
                         Named{"siglip", "siglip_vision.safetensors", "vtla pretrain vision --arch siglip"},
                         Named{"tac-vit", "tac_vit_mae.safetensors", "vtla pretrain tactile-mae"},
                         Named{"sa-vit", "sa_vit.safetensors", "vtla align"}}) {
    ProbeEncoderSpec s;
    s.encoder = n.encoder;
    s.weights_dir = weights;
    try {
      const ProbeEncoderPlan plan = plan_probe_encoder(s);
      // The committed tiny encoders (models/encoders/) may hold it: then it is found there.
      EXPECT_NE(plan.weights.find(std::string("models/encoders/") + n.file), std::string::npos) << plan.weights;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(std::string("--encoder ") + n.encoder + ": " + n.file + ": not found"), std::string::npos) << msg;
      EXPECT_NE(msg.find(weights), std::string::npos) << msg;
      EXPECT_NE(msg.find(n.command), std::string::npos) << msg;
    }
  }
}

TEST_F(Probe, WeightsOfAnotherArchitectureNameTheFileAndTensors) {
  // A CLIP tower loads into the tac block: its sensor tokens are a fresh adapter.
  ProbeEncoderSpec clip;
  clip.encoder = "scratch";
  clip.preset = "tactile_clip";
  const ProbeEncoder clip_enc = build_probe_encoder(plan_probe_encoder(clip), test::registry(), 7);
  const std::string clip_file = path("clip_tower.safetensors");
  save_tensors(clip_file, clip_enc.encoder->state_dict());
  ProbeEncoderSpec spec;
  spec.encoder = clip_file;
  const ProbeEncoderPlan clip_plan = plan_probe_encoder(spec);
  EXPECT_EQ(clip_plan.label, "clip_tower");
  EXPECT_EQ(clip_plan.preset, "tactile_tac");
  EXPECT_EQ(clip_plan.weights, clip_file);
  const ProbeEncoder loaded = build_probe_encoder(clip_plan, test::registry());
  EXPECT_EQ(loaded.fresh_adapters, (std::vector<std::string>{"sensor_tokens"}));
  EXPECT_TRUE(torch::equal(loaded.encoder->state_dict().at("pos_embed"), clip_enc.encoder->state_dict().at("pos_embed")));

  // A deeper tower: its third block has no place in the tiny tac block.
  ConfigNode deep_block = clip_plan.block;
  deep_block.set("depth", ConfigNode::scalar("3"));
  const std::string deep = path("deep_tower.safetensors");
  save_tensors(deep, test::registry().create_encoder(deep_block, {})->state_dict());
  spec.encoder = deep;
  std::string msg = error_of([&] { build_probe_encoder(plan_probe_encoder(spec), test::registry()); });
  EXPECT_NE(msg.find(deep), std::string::npos) << msg;
  EXPECT_NE(msg.find("wrong architecture for this block: unexpected blocks.2."), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;  // one line

  // A SigLIP tower (no class token, no pre-norm, 16 position rows) is no tac block either.
  ProbeEncoderSpec siglip;
  siglip.encoder = "scratch";
  siglip.preset = "tactile_siglip";
  const ProbeEncoder sig = build_probe_encoder(plan_probe_encoder(siglip), test::registry());
  EXPECT_EQ(sig.plan.block.at("pooling").as_string(), "map");
  const std::string file = path("siglip_tower.safetensors");
  save_tensors(file, sig.encoder->state_dict());
  spec.encoder = file;
  msg = error_of([&] { build_probe_encoder(plan_probe_encoder(spec), test::registry()); });
  EXPECT_NE(msg.find(file), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  // As a siglip-shaped block it loads, MAP head included.
  spec.preset = "tactile_siglip";
  EXPECT_TRUE(build_probe_encoder(plan_probe_encoder(spec), test::registry()).left_out.empty());
}

TEST_F(Probe, MissingSensorAndTooFewObjectsAreErrors) {
  ProbeEncoderSpec spec;
  spec.encoder = "scratch";
  const ProbeEncoder enc = build_probe_encoder(plan_probe_encoder(spec), test::registry());
  const std::string root = make_objtac("objtac", 1);
  const ObjTacDataset data(root);
  ObjTacFeatureOptions fo;
  fo.sensor = "paxini_hand";
  const std::string msg = error_of([&] { objtac_encoder_features(data, *enc.encoder, fo); });
  EXPECT_NE(msg.find("has no trials of sensor 'paxini_hand' (sensors present: paxini_gripper)"), std::string::npos) << msg;
  fo.sensor = "paxini_knee";
  EXPECT_NE(error_of([&] { objtac_encoder_features(data, *enc.encoder, fo); }).find("paxini_gripper, paxini_hand"),
            std::string::npos);
  fs::create_directories(path("empty"));
  EXPECT_NE(error_of([&] { objtac_encoder_features(ObjTacDataset(path("empty")), *enc.encoder, {}); })
                .find("has no trials of sensor 'paxini_gripper' (sensors present: none"),
            std::string::npos);

  // One object: a 30 % object split holds out none of it.
  const ObjTacFeatures f = objtac_encoder_features(data, *enc.encoder, {});
  const std::string few = error_of([&] { run_encoder_probe(data, f, "scratch", {}); });
  EXPECT_NE(few.find("split 0 (seed 0) by object leaves the test side without samples"), std::string::npos) << few;
  EXPECT_NE(few.find("1 object and 2 trials"), std::string::npos) << few;
  // By trial, its 2 trials do split (1 train, 1 test).
  EncoderProbeOptions by_trial;
  by_trial.by = SplitBy::Trial;
  by_trial.probe.epochs = 2;
  EXPECT_EQ(run_encoder_probe(data, f, "scratch", by_trial).size(), 15u);
}

}  // namespace
}  // namespace vtla
