// Synthetic ObjTac: the object table (the paper's 56 objects in 10 categories), physics that follow
// the labels, a deterministic touch process that presses and slides, and `vtla datagen objtac
// --scale 0.02` end to end: read back with the ObjTac reader, synchronised, labels as in the table,
// and a linear probe that feels hardness well above chance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "skip_without_egl.hpp"
#include "synth_test_util.hpp"
#include "error_of.hpp"
#include "vtla/objtac/probe.hpp"
#include "vtla/synth/objtac.hpp"

namespace vtla::synth {
namespace {

namespace fs = std::filesystem;

const std::string kTable = std::string(VTLA_SOURCE_DIR) + "/configs/datasets/objtac_objects.yaml";
const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";

const ObjectSpec& find(const std::vector<ObjectSpec>& v, const std::string& name) {
  for (const auto& s : v)
    if (s.name == name) return s;
  throw Error(name, "not in the table");
}

TEST(ObjTacSynth, TableHasThePapersObjects) {
  const auto objects = load_object_table(kTable);
  ASSERT_EQ(objects.size(), 56u);
  std::map<std::string, int> per;
  for (const auto& o : objects) per[o.material]++;
  // The appendix table: plastic 7, glass 3, wood 1, brick 6, metal 6, fabric 15, leather 3,
  // ceramic 5, paper 6, others 4.
  const std::map<std::string, int> paper = {{"plastic", 7}, {"glass", 3}, {"wood", 1}, {"brick", 6}, {"metal", 6},
                                            {"fabric", 15}, {"leather", 3}, {"ceramic", 5}, {"paper", 6}, {"others", 4}};
  EXPECT_EQ(per, paper);
  int rough = 0, soft = 0;
  for (const auto& o : objects) rough += o.roughness == "rough", soft += o.hardness == "soft";
  EXPECT_GT(rough, 15);
  EXPECT_GT(soft, 15);
}

TEST(ObjTacSynth, TableErrorsNameFileAndLine) {
  const fs::path dir = fs::path(VTLA_BINARY_DIR) / "objtac_synth_test";
  fs::create_directories(dir);
  const std::string bad = (dir / "bad_table.yaml").string();
  std::ofstream(bad) << "objects:\n  - {name: A, material: plastic, roughness: rough, hardness: rigid, shape: box, size_mm: [1, 2, 3]}\n"
                        "  - {name: B, material: stone, roughness: rough, hardness: rigid, shape: box, size_mm: [1, 2, 3]}\n";
  std::string e = test::error_of([&] { load_object_table(bad); });
  EXPECT_NE(e.find(bad + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("material 'stone'"), std::string::npos) << e;
  std::ofstream(bad) << "objects:\n  - {name: A, material: plastic, roughness: rough, hardness: rigid, shape: cone, size_mm: [1, 2, 3]}\n";
  e = test::error_of([&] { load_object_table(bad); });
  EXPECT_NE(e.find("shape 'cone'"), std::string::npos) << e;
  std::ofstream(bad) << "objects:\n  - {name: A, material: plastic, roughness: rough, hardness: rigid, shape: box, size_mm: [1, 2, 3], colour: red}\n";
  e = test::error_of([&] { load_object_table(bad); });
  EXPECT_NE(e.find("unknown key 'colour'"), std::string::npos) << e;
}

TEST(ObjTacSynth, PhysicsFollowTheLabels) {
  const auto objects = load_object_table(kTable);
  const ObjectPhysics sponge = object_physics(find(objects, "Sponge 1"), 1);
  const ObjectPhysics tile = object_physics(find(objects, "Ceramic tile 1"), 1);
  const ObjectPhysics glass = object_physics(find(objects, "Glass 1"), 1);
  EXPECT_GT(sponge.solref[0], 3 * tile.solref[0]);  // soft = longer time constant = compliant
  EXPECT_GT(sponge.bump_height, 0.0);               // rough
  EXPECT_EQ(tile.bump_height, 0.0);                 // smooth
  EXPECT_GT(sponge.friction, 2 * glass.friction);   // fabric grips, glass slips
  const ObjectMeta m = object_meta(find(objects, "Sponge 1"), 1);
  EXPECT_EQ(m.material, "fabric");
  EXPECT_EQ(m.hardness, "soft");
  EXPECT_NE(m.description.find("sponge"), std::string::npos) << m.description;
}

TEST(ObjTacSynth, TouchProcessPressesSlidesAndIsDeterministic) {
  const auto objects = load_object_table(kTable);
  TouchOptions opt;
  opt.scale = 0.05;
  opt.video = false;
  TouchProcess tp(find(objects, "Remote control"), opt, 5);
  const TrialPlan plan = tp.plan(9);
  ASSERT_FALSE(plan.cycles.empty());
  ObjTacTrial a, b;
  const TrialStats st = tp.run(plan, a);
  tp.run(plan, b);
  EXPECT_EQ(a.tactile.forces.data, b.tactile.forces.data);  // same plan, same forces, bit for bit
  EXPECT_EQ(a.tactile.forces.shape[1], 54);  // one 9 x 6 pad of the gripper layout
  EXPECT_EQ(st.tactile_samples, (st.steps + 9) / 10);
  for (size_t i = 1; i < a.tactile.timestamps.size(); ++i)
    EXPECT_NEAR(a.tactile.timestamps[i] - a.tactile.timestamps[i - 1], 1.0 / 60.0, 1e-9);
  // The press reaches the planned force (total over the pad) and the slide shears the pad.
  double max_total = 0, max_shear = 0;
  const int64_t T = a.tactile.forces.shape[1];
  for (int64_t i = 0; i < a.tactile.forces.shape[0]; ++i) {
    double fx = 0, fy = 0, fz = 0;
    for (int64_t t = 0; t < T; ++t) fx += a.tactile.forces.row(i)[3 * t], fy += a.tactile.forces.row(i)[3 * t + 1], fz += a.tactile.forces.row(i)[3 * t + 2];
    max_total = std::max(max_total, fz);
    max_shear = std::max(max_shear, std::hypot(fx, fy));
  }
  EXPECT_GT(max_total, 0.8 * plan.cycles[0].press_force);
  EXPECT_LT(max_total, 3.0 * plan.cycles[0].press_force);
  EXPECT_GT(max_shear, 0.1);
  // Quantised by the sensor model: whole multiples of 0.1 N.
  for (float v : a.tactile.forces.data) EXPECT_NEAR(v * 10.0, std::round(v * 10.0), 1e-3);
}

using vtla::test::slurp;

TEST(ObjTacSynth, DatagenCliWritesAReadableObjTac) {
  SKIP_WITHOUT_EGL();  // datagen needs it for the video
  const fs::path root = fs::path(VTLA_BINARY_DIR) / "objtac_synth_test";
  const fs::path out = root / "objtac_s002", again = root / "objtac_again";
  fs::remove_all(out);
  fs::remove_all(again);
  const std::string cmd = kVtla + " datagen objtac --scale 0.02 --seed 1 --quiet --out " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  const ObjTacDataset data(out.string());
  const auto table = load_object_table(kTable);
  ASSERT_EQ(data.objects().size(), 56u);
  std::set<std::string> materials;
  size_t trials = 0;
  for (const ObjTacObject& o : data.objects()) {
    const ObjectSpec& spec = find(table, o.meta.name);  // every object is one of the table's
    EXPECT_EQ(o.meta.material, spec.material);
    EXPECT_EQ(o.meta.roughness, spec.roughness);
    EXPECT_EQ(o.meta.hardness, spec.hardness);
    EXPECT_FALSE(o.meta.description.empty());
    EXPECT_GE(o.trials.size(), 2u);
    EXPECT_LE(o.trials.size(), 5u);
    materials.insert(o.meta.material);
    trials += o.trials.size();
  }
  EXPECT_EQ(materials.size(), 10u);
  // Synchronised samples: every video frame (30 FPS) has its tactile sample (60 Hz) at the same time.
  for (size_t oi = 0; oi < data.objects().size(); oi += 7) {
    int64_t dropped = -1;
    const auto samples = data.samples({oi, 0}, &dropped);
    EXPECT_EQ(dropped, 0);
    ASSERT_FALSE(samples.empty());
    for (const auto& s : samples) {
      EXPECT_EQ(s.video_time, s.tactile_time);
      EXPECT_EQ(s.tactile_index, 2 * s.frame);
      EXPECT_EQ(s.forces.shape, (std::vector<int64_t>{54, 3}));
      EXPECT_EQ(s.image.shape, (std::vector<int64_t>{64, 64, 3}));
      EXPECT_NE(s.text.find("Hardness: " + data.objects()[oi].meta.hardness), std::string::npos);
    }
    const auto vts = read_objtac_video_timestamps(data.trial_dir(oi, 0));
    for (size_t i = 1; i < vts.size(); ++i) EXPECT_NEAR(vts[i] - vts[i - 1], 1.0 / 30.0, 1e-9);
  }
  std::printf("datagen --scale 0.02: %zu objects, %zu trials, 10 materials\n", data.objects().size(), trials);

  // The linear probe feels hardness from touch alone, on unseen objects.
  ProbeOptions po;
  po.repeats = 3;
  const ProbeReport rep = run_objtac_probe(data, po);
  for (const ProbeTask& t : rep.tasks)
    std::printf("probe %-9s accuracy %.3f (chance %.3f, uniform %.3f)\n", t.name.c_str(), t.accuracy, t.chance, t.uniform);
  EXPECT_GT(rep.tasks[2].accuracy, rep.tasks[2].chance + 0.15);  // hardness
  EXPECT_GT(rep.tasks[1].accuracy, rep.tasks[1].chance);          // roughness

  // Deterministic: the same seed gives the same bytes (the first two objects again).
  const std::string cmd2 = kVtla + " datagen objtac --scale 0.02 --seed 1 --quiet --limit 2 --out " + again.string();
  ASSERT_EQ(std::system(cmd2.c_str()), 0) << cmd2;
  for (const auto& entry : fs::directory_iterator(again)) {
    const fs::path name = entry.path().filename();
    EXPECT_EQ(slurp(again / name / "meta.yaml"), slurp(out / name / "meta.yaml"));
    EXPECT_EQ(slurp(again / name / "trial_0" / "tactile.safetensors"), slurp(out / name / "trial_0" / "tactile.safetensors"));
  }
  // An output folder that already holds data is refused (stale trials would mix in).
  const std::string cmd3 = kVtla + " datagen objtac --scale 0.02 --quiet --limit 1 --out " + again.string() + " 2>/dev/null";
  EXPECT_NE(std::system(cmd3.c_str()), 0);
}

}  // namespace
}  // namespace vtla::synth
