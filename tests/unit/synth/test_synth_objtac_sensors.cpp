// Synthetic ObjTac with two sensors: `vtla datagen objtac --sensors paxini_gripper,paxini_hand` on
// three objects at --scale 0.02 gives each object trials of both sensors (54 and 35 taxels, own
// video, synchronised), the gripper's trials byte for byte those of a one-sensor run, tactile
// images of either sensor at S x S, the probe on one sensor's trials, and require_objtac_sensors
// refusing the one-sensor folder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "skip_without_egl.hpp"
#include "synth_test_util.hpp"
#include "error_of.hpp"
#include "vtla/objtac/probe.hpp"
#include "vtla/objtac/sensors.hpp"
#include "vtla/synth/objtac.hpp"

namespace vtla::synth {
namespace {

namespace fs = std::filesystem;

const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";
const fs::path kRoot = fs::path(VTLA_BINARY_DIR) / "objtac_sensors_test";

using vtla::test::slurp;

// Runs a command line; returns its exit status and its stdout + stderr.
std::pair<int, std::string> run(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  const int rc = p ? pclose(p) : -1;
  return {rc, out};
}

TEST(ObjTacSensorsSynth, TouchProcessCarriesTheHandFingertip) {
  const auto objects = load_object_table(std::string(VTLA_SOURCE_DIR) + "/configs/datasets/objtac_objects.yaml");
  TouchOptions opt;
  opt.scale = 0.05;
  opt.video = false;
  opt.layout = objtac_sensor_layout("paxini_hand").path;
  opt.pad = "index_tip_pad";
  TouchProcess tp(objects[0], opt, 5);
  ObjTacTrial t;
  const TrialPlan plan = tp.plan(9);
  tp.run(plan, t);
  ASSERT_EQ(t.tactile.forces.shape[1], 35);  // 7 x 5
  double max_total = 0;
  for (int64_t i = 0; i < t.tactile.forces.shape[0]; ++i) {
    double fz = 0;
    for (int64_t x = 0; x < 35; ++x) fz += t.tactile.forces.row(i)[3 * x + 2];
    max_total = std::max(max_total, fz);
  }
  EXPECT_GT(max_total, 0.8 * plan.cycles[0].press_force);
  EXPECT_LT(max_total, 3.0 * plan.cycles[0].press_force);
}

TEST(ObjTacSensorsSynth, DatagenTwoSensorsOnThreeObjects) {
  SKIP_WITHOUT_EGL();  // datagen needs it for the video
  const fs::path two = kRoot / "two", one = kRoot / "one";
  fs::remove_all(two);
  fs::remove_all(one);
  const std::string base = kVtla + " datagen objtac --scale 0.02 --seed 1 --limit 3 --quiet";
  auto [rc, out] = run(base + " --sensors paxini_hand,paxini_gripper --out " + two.string());
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("sensor paxini_hand: "), std::string::npos) << out;
  std::tie(rc, out) = run(base + " --out " + one.string());  // the default: the gripper alone
  ASSERT_EQ(rc, 0) << out;

  const ObjTacDataset data(two.string()), single(one.string());
  ASSERT_EQ(data.objects().size(), 3u);
  EXPECT_EQ(data.sensors(), (std::vector<std::string>{"paxini_gripper", "paxini_hand"}));
  EXPECT_EQ(single.sensors(), (std::vector<std::string>{"paxini_gripper"}));
  require_objtac_sensors(data, {"paxini_gripper", "paxini_hand"});
  const std::string e = test::error_of([&] { require_objtac_sensors(single, {"paxini_gripper", "paxini_hand"}); });
  EXPECT_NE(e.find(one.string() + ": has no trials touched by 'paxini_hand'"), std::string::npos) << e;
  EXPECT_NE(e.find("--sensors paxini_gripper,paxini_hand"), std::string::npos) << e;

  size_t hand_trials = 0, gripper_trials = 0;
  for (size_t o = 0; o < data.objects().size(); ++o) {
    const ObjTacObject& obj = data.objects()[o];
    const ObjTacObject& ref = single.objects()[o];
    ASSERT_EQ(obj.meta.name, ref.meta.name);
    size_t g = 0, h = 0;
    for (size_t t = 0; t < obj.trials.size(); ++t) {
      const std::string& sensor = obj.trial_sensors[t];
      const TactileStream tac = read_objtac_tactile(data.trial_dir(o, t));
      EXPECT_EQ(tac.forces.shape[1], objtac_sensor_layout(sensor).taxels()) << obj.dir << " trial " << t;
      if (sensor == "paxini_gripper") {
        EXPECT_EQ(h, 0u) << "the primary sensor's trials come first";
        // The same trial as the one-sensor run's, byte for byte.
        ASSERT_LT(g, ref.trials.size());
        EXPECT_EQ(slurp(fs::path(data.trial_dir(o, t)) / "tactile.safetensors"),
                  slurp(fs::path(single.trial_dir(o, g)) / "tactile.safetensors"));
        ++g;
      } else {
        ASSERT_EQ(sensor, "paxini_hand");
        int64_t dropped = -1;
        const auto samples = data.samples({o, t}, &dropped);
        EXPECT_EQ(dropped, 0);
        ASSERT_FALSE(samples.empty());
        EXPECT_EQ(samples[0].sensor, "paxini_hand");
        EXPECT_EQ(samples[0].image.shape, (std::vector<int64_t>{64, 64, 3}));  // its own video
        const tactile::Image img = objtac_tactile_image(samples.back(), 32);
        EXPECT_EQ(img.width, 32);
        EXPECT_EQ(img.height, 32);
        double max_fz = 0;
        for (int64_t i = 0; i < tac.forces.shape[0]; ++i) {
          double fz = 0;
          for (int64_t x = 0; x < 35; ++x) fz += tac.forces.row(i)[3 * x + 2];
          max_fz = std::max(max_fz, fz);
        }
        EXPECT_GT(max_fz, 1.0) << obj.dir << " trial " << t << ": the hand's fingertip presses";
        ++h;
      }
    }
    EXPECT_EQ(g, ref.trials.size());
    EXPECT_GE(h, 2u);
    EXPECT_LE(h, 5u);
    EXPECT_EQ(single.objects()[o].trial_sensors, std::vector<std::string>(ref.trials.size(), "paxini_gripper"));
    gripper_trials += g, hand_trials += h;
  }
  // A gripper sample renders too (through its own, 54-taxel layout).
  EXPECT_EQ(objtac_tactile_image(data.samples({0, 0}).back(), 32).width, 32);

  // The probe reads one sensor's trials: the primary's by default.
  ProbeOptions po;
  po.repeats = 1;
  po.iterations = 50;
  ProbeReport rep = run_objtac_probe(data, po);
  EXPECT_EQ(rep.sensor, "paxini_gripper");
  EXPECT_EQ(rep.trials, gripper_trials);
  EXPECT_EQ(rep.other_sensor_trials, hand_trials);
  po.sensor = "paxini_hand";
  rep = run_objtac_probe(data, po);
  EXPECT_EQ(rep.trials, hand_trials);
  EXPECT_GT(rep.touches, 0u);
  std::printf("two sensors, 3 objects: %zu gripper trials, %zu hand trials\n", gripper_trials, hand_trials);
}

TEST(ObjTacSensorsSynth, DatagenRefusesBadSensorOptions) {
  const fs::path out = kRoot / "bad";
  fs::remove_all(out);
  auto [rc, msg] = run(kVtla + " datagen objtac --quiet --limit 1 --sensors paxini_foot --out " + out.string());
  EXPECT_NE(rc, 0);
  EXPECT_NE(msg.find("--sensors: sensor 'paxini_foot' is not one of paxini_gripper, paxini_hand"), std::string::npos) << msg;
  std::tie(rc, msg) = run(kVtla + " datagen objtac --quiet --limit 1 --sensors paxini_hand --layout x.yaml --out " + out.string());
  EXPECT_NE(rc, 0);
  EXPECT_NE(msg.find("excludes"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(out / "meta.yaml"));
}

}  // namespace
}  // namespace vtla::synth
