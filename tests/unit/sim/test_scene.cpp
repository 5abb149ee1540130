// Scene loading, lookups, MuJoCo's error and warning hooks, divergence reporting.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "vtla/sim/sim.hpp"

namespace vtla::sim {
namespace {

const char* kBall = R"(<mujoco model="ball">
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="ball" pos="0 0 0.5"><freejoint/><geom name="ball_geom" type="sphere" size="0.05"/></body>
  </worldbody>
</mujoco>)";

TEST(SimScene, LoadsStepsAndResets) {
  Scene s = Scene::from_xml(kBall, "ball.xml");
  EXPECT_EQ(s.source(), "ball.xml");
  int ball = s.body("ball");
  EXPECT_EQ(s.geom_body(s.geom("ball_geom")), ball);
  EXPECT_NEAR(s.body_pos(ball)[2], 0.5, 1e-12);
  s.step(100);
  EXPECT_NEAR(s.time(), 100 * s.timestep(), 1e-9);
  EXPECT_LT(s.body_pos(ball)[2], 0.5);
  EXPECT_LT(s.body_linear_velocity(ball)[2], 0.0);
  EXPECT_FALSE(s.diverged());
  s.reset();
  EXPECT_EQ(s.time(), 0.0);
  EXPECT_NEAR(s.body_pos(ball)[2], 0.5, 1e-12);
}

TEST(SimScene, LoadsFromFile) {
  std::string path = std::string(VTLA_BINARY_DIR) + "/sim_ball_test.xml";
  std::ofstream(path) << kBall;
  Scene s = Scene::load(path);
  EXPECT_EQ(s.source(), path);
  EXPECT_GE(s.body("ball"), 1);
  Scene t = Scene::from_xml(kBall, path);  // a path as the name of in-memory text
  EXPECT_EQ(t.source(), path);
}

TEST(SimScene, MalformedXmlIsAnErrorWithMuJoCosMessage) {
  try {
    Scene::from_xml("<mujoco><worldbody><geom type=\"sphere\" size=\"0.1\"></worldbody></mujoco>", "broken.xml");
    FAIL() << "no error";
  } catch (const Error& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("broken.xml"), std::string::npos) << what;
    EXPECT_NE(what.find("XML"), std::string::npos) << what;  // tinyxml's parse error, via MuJoCo
  }
  try {
    Scene::from_xml("<mujoco><worldbody><geom typo=\"1\"/></worldbody></mujoco>", "typo.xml");
    FAIL() << "no error";
  } catch (const Error& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("typo.xml"), std::string::npos) << what;
    EXPECT_NE(what.find("unrecognized attribute: 'typo'"), std::string::npos) << what;  // MuJoCo's words
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;  // one line
  }
}

TEST(SimScene, LoadsTheGripperUrdfKeepingPadLinks) {
  const std::string path = std::string(VTLA_SOURCE_DIR) + "/configs/robots/parallel_gripper.urdf";
  Scene s = Scene::load_urdf(path);
  EXPECT_EQ(s.source(), path);
  for (const char* link : {"gripper_base_link", "left_finger", "right_finger", "left_pad", "right_pad"})
    EXPECT_NO_THROW(s.body(link)) << link;
  EXPECT_NO_THROW(s.joint("left_finger_joint"));
  // The layout's pads bind to the URDF's pad bodies (configs/sensors/paxini_gripper.yaml grids).
  tactile::TactileLayout layout;
  layout.name = "paxini_gripper";
  layout.pads = {{"left_pad", 9, 6, 3.3, 0, 0}, {"right_pad", 9, 6, 3.3, 0, 6}};
  TactileRig rig(s, layout);
  ASSERT_EQ(rig.pads().size(), 2u);
  s.step(10);
  tactile::TactileFrame f = rig.forces(s);
  ASSERT_EQ(f.pads.size(), 2u);
  EXPECT_EQ(f.pads[0].size(), 54u);
  // A plain mj_loadXML of the same file fuses the pads away.
  Scene fused = Scene::load(path);
  EXPECT_THROW(fused.body("left_pad"), Error);
}

TEST(SimScene, MissingFileIsAnError) {
  try {
    Scene::load("/nonexistent/scene.xml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.xml"), std::string::npos) << e.what();
  }
}

TEST(SimScene, UnknownNamesListTheModelsNames) {
  Scene s = Scene::from_xml(kBall, "ball.xml");
  try {
    s.body("bal");
    FAIL() << "no error";
  } catch (const Error& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("unknown body 'bal'"), std::string::npos) << what;
    EXPECT_NE(what.find("ball"), std::string::npos) << what;
  }
  try {
    s.geom("nope");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("floor, ball_geom"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s.camera("front"), Error);
  EXPECT_THROW(s.set_mocap_pose(s.body("ball"), {0, 0, 0}), Error);  // not a mocap body
  EXPECT_THROW(s.set_qpos({1.0}), Error);                             // wrong size
}

TEST(SimScene, MuJoCoErrorsThrowAndWarningsAreRecorded) {
  install_mujoco_handlers();
  EXPECT_THROW(mju_error("deliberate failure"), Error);  // instead of exit(1)
  take_mujoco_warnings();
  mju_warning("deliberate warning");
  auto w = take_mujoco_warnings();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("deliberate warning"), std::string::npos);
  EXPECT_TRUE(take_mujoco_warnings().empty());
}

TEST(SimScene, DivergenceIsReportedNotFatal) {
  Scene s = Scene::from_xml(kBall, "ball.xml");
  std::vector<double> v = s.qvel();
  v[2] = std::numeric_limits<double>::quiet_NaN();
  s.set_qvel(v);
  s.step(2);  // MuJoCo detects the bad state, warns and resets itself
  EXPECT_TRUE(s.diverged());
  auto w = s.warnings();
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w[0].find("qvel"), std::string::npos) << w[0];
  EXPECT_THROW(s.check_stable(), Error);
  s.reset();
  EXPECT_FALSE(s.diverged());
  EXPECT_NO_THROW(s.check_stable());
}

}  // namespace
}  // namespace vtla::sim
