// ObjTac sensors (vtla/objtac/sensors.hpp): the known sensors and their layouts, the trial record
// (sensor.yaml) and its errors, old-format trials read as the primary sensor, the render helper for
// both sensors, require_objtac_sensors' message and the probe's sensor filter. Tiny hand-made
// folders, no simulator (the two-sensor datagen run is test_synth_objtac_sensors).
#include <filesystem>
#include <fstream>

#include "data_test_util.hpp"
#include "error_of.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/probe.hpp"
#include "vtla/objtac/sensors.hpp"

namespace vtla {
namespace {

namespace fs = std::filesystem;
using test::error_of;
using test::TempDir;

// A trial of `taxels` taxels whose sample i presses taxel i % taxels with 1 + 0.1 i N.
ObjTacTrial trial_of(int64_t taxels, const std::string& sensor, int64_t frames = 3, int64_t samples = 6) {
  ObjTacTrial t;
  t.sensor = sensor;
  t.video = ByteArray({frames, 16, 16, 3});
  for (int64_t f = 0; f < frames; ++f) {
    t.video_timestamps.push_back(static_cast<double>(f) / 30.0);
    std::fill_n(t.video.row(f), t.video.row_size(), static_cast<uint8_t>(60 + 50 * f));
  }
  t.tactile.forces = FloatArray({samples, taxels, 3});
  for (int64_t i = 0; i < samples; ++i) {
    t.tactile.timestamps.push_back(static_cast<double>(i) / 60.0);
    t.tactile.forces.row(i)[3 * (i % taxels) + 2] = 1.0f + 0.1f * static_cast<float>(i);
  }
  return t;
}

ObjectMeta meta(const std::string& name) { return {name, "plastic", "smooth", "rigid", "A small plastic thing."}; }

class ObjTacSensors : public TempDir {};

TEST(ObjTacSensorRegistry, KnownSensorsAndTheirLayouts) {
  ASSERT_EQ(objtac_sensors().size(), 2u);
  EXPECT_EQ(objtac_primary_sensor(), "paxini_gripper");
  EXPECT_EQ(objtac_sensor_names(), "paxini_gripper, paxini_hand");
  const ObjTacSensorLayout& g = objtac_sensor_layout("paxini_gripper");
  const ObjTacSensorLayout& h = objtac_sensor_layout("paxini_hand");
  EXPECT_EQ(fs::path(g.path).filename(), "paxini_gripper.yaml");
  EXPECT_EQ(fs::path(h.path).filename(), "paxini_hand.yaml");
  EXPECT_EQ(g.sensor.pad, "left_pad");
  EXPECT_EQ(h.sensor.pad, "index_tip_pad");
  EXPECT_EQ(g.taxels(), 54);  // 9 x 6
  EXPECT_EQ(h.taxels(), 35);  // 7 x 5
  EXPECT_EQ(h.pad_layout.canvas_rows, 7);
  EXPECT_EQ(h.pad_layout.canvas_cols, 5);
  EXPECT_EQ(h.layout.canvas_rows, 37);
  EXPECT_EQ(&objtac_sensor_layout("paxini_hand"), &h);  // loaded once
  const std::string e = error_of([] { objtac_sensor_layout("gelsight"); });
  EXPECT_NE(e.find("sensor 'gelsight' is not one of paxini_gripper, paxini_hand"), std::string::npos) << e;
}

TEST_F(ObjTacSensors, OldTrialsReadAsThePrimarySensorAndRecordsRoundTrip) {
  const std::string root = path("objtac");
  const std::string cup = write_objtac_object(root, meta("cup"));
  write_objtac_trial(cup, 0, trial_of(54, ""));  // the format before sensors: no record
  write_objtac_trial(cup, 1, trial_of(35, "paxini_hand"));
  write_objtac_trial(cup, 2, trial_of(54, "paxini_gripper"));
  EXPECT_FALSE(fs::exists(fs::path(cup) / "trial_0" / "sensor.yaml"));
  EXPECT_TRUE(fs::exists(fs::path(cup) / "trial_1" / "sensor.yaml"));
  EXPECT_EQ(read_objtac_trial_sensor((fs::path(cup) / "trial_1").string()), "paxini_hand");

  const ObjTacDataset data(root);
  ASSERT_EQ(data.objects().size(), 1u);
  EXPECT_EQ(data.objects()[0].trial_sensors, (std::vector<std::string>{"paxini_gripper", "paxini_hand", "paxini_gripper"}));
  EXPECT_EQ(data.sensors(), (std::vector<std::string>{"paxini_gripper", "paxini_hand"}));
  EXPECT_EQ(data.trials_of("paxini_hand"), (std::vector<TrialRef>{{0, 1}}));
  EXPECT_EQ(data.trials_of("paxini_gripper"), (std::vector<TrialRef>{{0, 0}, {0, 2}}));
  EXPECT_EQ(data.trial_sensor({0, 1}), "paxini_hand");
  const auto old = data.samples({0, 0});
  ASSERT_FALSE(old.empty());
  EXPECT_EQ(old[0].sensor, "paxini_gripper");
  EXPECT_EQ(old[0].forces.shape, (std::vector<int64_t>{54, 3}));
  const auto hand = data.samples({0, 1});
  ASSERT_FALSE(hand.empty());
  EXPECT_EQ(hand[0].sensor, "paxini_hand");
  EXPECT_EQ(hand[0].forces.shape, (std::vector<int64_t>{35, 3}));
}

TEST_F(ObjTacSensors, WriterChecksTaxelsAndReaderNamesTheRecordFile) {
  const std::string cup = write_objtac_object(path("w"), meta("cup"));
  std::string e = error_of([&] { write_objtac_trial(cup, 0, trial_of(54, "paxini_hand")); });
  EXPECT_NE(e.find("54 taxels, sensor paxini_hand's pad index_tip_pad has 35"), std::string::npos) << e;
  e = error_of([&] { write_objtac_trial(cup, 0, trial_of(54, "digit")); });
  EXPECT_NE(e.find("sensor 'digit' is not one of"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(fs::path(cup) / "trial_0"));

  write_objtac_trial(cup, 0, trial_of(35, "paxini_hand"));
  const std::string record = (fs::path(cup) / "trial_0" / "sensor.yaml").string();
  auto reads = [&](const std::string& text) {
    std::ofstream(record, std::ios::trunc) << text;
    return error_of([&] { ObjTacDataset data(path("w")); });
  };
  e = reads("name: paxini_foot\nlayout: paxini_hand.yaml\npad: index_tip_pad\n");
  EXPECT_NE(e.find(record + ":1:7: sensor 'paxini_foot' is not one of paxini_gripper, paxini_hand"), std::string::npos) << e;
  e = reads("name: paxini_hand\nlayout: paxini_hand.yaml\npad: thumb_tip_pad\n");
  EXPECT_NE(e.find(record + ":3:6: pad 'thumb_tip_pad' is not sensor paxini_hand's (index_tip_pad)"), std::string::npos) << e;
  e = reads("name: paxini_hand\nlayout: paxini_hand.yaml\npad: index_tip_pad\ncolour: red\n");
  EXPECT_NE(e.find(record + ":4:1: unknown key 'colour'"), std::string::npos) << e;
  e = reads("name: paxini_hand\npad: index_tip_pad\n");
  EXPECT_NE(e.find(record), std::string::npos) << e;
  EXPECT_NE(e.find("layout"), std::string::npos) << e;
}

TEST_F(ObjTacSensors, TactileImageIsSxSForBothSensors) {
  const std::string root = path("img");
  const std::string cup = write_objtac_object(root, meta("cup"));
  write_objtac_trial(cup, 0, trial_of(54, ""));
  write_objtac_trial(cup, 1, trial_of(35, "paxini_hand"));
  const ObjTacDataset data(root);
  for (size_t t = 0; t < 2; ++t) {
    const auto samples = data.samples({0, t});
    ASSERT_FALSE(samples.empty());
    for (int S : {32, 224}) {
      const tactile::Image img = objtac_tactile_image(samples.back(), S);
      EXPECT_EQ(img.width, S);
      EXPECT_EQ(img.height, S);
      EXPECT_EQ(img.channels, 3);
      const tactile::Image whole = objtac_tactile_image(samples.back(), S, {ObjTacCanvas::Layout});
      EXPECT_EQ(whole.width, S);
      EXPECT_EQ(whole.height, S);
    }
    // The pad canvas is the pad's grid itself: at S = rows x cols scale, taxel 0 of sample 4 of 6
    // (frame 2) presses 1.4 N -> Fz byte 14 in fixed mode, in the top-left block.
    const ObjTacSensorLayout& L = objtac_sensor_layout(samples.back().sensor);
    const int rows = L.pad_layout.canvas_rows, cols = L.pad_layout.canvas_cols;
    const tactile::Image img = objtac_tactile_image(samples.back(), rows * cols * 2);
    const ObjTacSample& s = samples.back();
    const int64_t pressed = s.tactile_index % s.forces.shape[0];
    const int r = static_cast<int>(pressed / cols), c = static_cast<int>(pressed % cols);
    const int bh = img.height / rows, bw = img.width / cols;
    EXPECT_EQ(img.at(r * bh + bh / 2, c * bw + bw / 2, 2), static_cast<uint8_t>(std::lround(10 * s.forces.data[3 * pressed + 2])));
    EXPECT_EQ(img.at(r * bh + bh / 2, c * bw + bw / 2, 0), 128);  // zero shear
  }
  // The stream form, and a sample whose forces are not its sensor's pad.
  const TactileStream tac = read_objtac_tactile(data.trial_dir(0, 1));
  EXPECT_EQ(objtac_tactile_image("paxini_hand", tac.forces.row(0), tac.forces.shape[1], 16).width, 16);
  ObjTacSample wrong = data.samples({0, 1}).front();
  wrong.sensor = "paxini_gripper";
  const std::string e = error_of([&] { objtac_tactile_image(wrong, 32); });
  EXPECT_NE(e.find("forces have 35 taxels, the pad has 54"), std::string::npos) << e;
  EXPECT_NE(e.find("trial 1"), std::string::npos) << e;
}

TEST_F(ObjTacSensors, RequireSensorsNamesTheFolderAndTheSensor) {
  const std::string root = path("one_sensor");
  for (const char* name : {"cup", "box"}) {
    const std::string d = write_objtac_object(root, meta(name));
    write_objtac_trial(d, 0, trial_of(54, ""));
  }
  const ObjTacDataset one(root);
  require_objtac_sensors(one, {"paxini_gripper"});  // fine
  std::string e = error_of([&] { require_objtac_sensors(one, {"paxini_gripper", "paxini_hand"}); });
  EXPECT_NE(e.find(root + ": has no trials touched by 'paxini_hand'"), std::string::npos) << e;
  EXPECT_NE(e.find("sensors present: paxini_gripper"), std::string::npos) << e;
  EXPECT_NE(e.find("generate it with `vtla datagen objtac --sensors paxini_gripper,paxini_hand`"), std::string::npos) << e;
  e = error_of([&] { require_objtac_sensors(one, {"gelsight"}); });
  EXPECT_NE(e.find("sensor 'gelsight' is not one of"), std::string::npos) << e;
  // One object with both sensors, the other with the gripper only: the error names that object.
  write_objtac_trial((fs::path(root) / "cup").string(), 1, trial_of(35, "paxini_hand"));
  const ObjTacDataset partial(root);
  e = error_of([&] { require_objtac_sensors(partial, {"paxini_gripper", "paxini_hand"}); });
  EXPECT_NE(e.find((fs::path(root) / "box").string() + ": has no trials touched by 'paxini_hand' (1 of 2 objects"), std::string::npos)
      << e;
  write_objtac_trial((fs::path(root) / "box").string(), 1, trial_of(35, "paxini_hand"));
  require_objtac_sensors(ObjTacDataset(root), {"paxini_gripper", "paxini_hand"});
}

TEST_F(ObjTacSensors, ProbeReadsOneSensor) {
  const std::string root = path("probe");
  const std::string d = write_objtac_object(root, meta("cup"));
  write_objtac_trial(d, 0, trial_of(35, "paxini_hand"));
  const ObjTacDataset data(root);
  const std::string e = error_of([&] { run_objtac_probe(data); });
  EXPECT_NE(e.find("has no trials touched by 'paxini_gripper' to probe (sensors present: paxini_hand"), std::string::npos) << e;
}

}  // namespace
}  // namespace vtla
