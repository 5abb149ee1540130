// Scene assembly: floor, lights, cameras, primitive and mesh bodies with contact parameters, a
// project URDF mounted fixed or as mocap; the compiled model has what was asked for.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "error_of.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::sim {
namespace {

const std::string kGripper = std::string(VTLA_SOURCE_DIR) + "/configs/robots/parallel_gripper.urdf";

MeshData box_mesh(double a, double b, double c) {
  MeshData m;
  m.source = "box";
  for (int i = 0; i < 8; ++i) m.vertices.push_back({(i & 1) ? a : 0, (i & 2) ? b : 0, (i & 4) ? c : 0});
  m.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  update_aabb(m);
  return m;
}

TEST(SimSceneBuilder, ComposesPrimitivesMeshesAndARobot) {
  SceneBuilder b("assembled");
  b.timestep(0.001).floor(0.5).light("sun", {0, 0, 2}, {0, 0, -1}).camera("front", {0.5, 0, 0.3}, {0, 0, 0.05});
  MaterialSpec wood;
  wood.name = "wood";
  wood.texture = "gradient";
  wood.rgb1 = {0.6, 0.4, 0.2};
  b.material(wood);
  BodySpec cube;
  cube.name = "cube";
  cube.pos = {0.1, 0, 0.03};
  cube.motion = BodyMotion::Free;
  GeomSpec g;
  g.name = "cube_geom";
  g.size = {0.02, 0.02, 0.02};
  g.material = "wood";
  g.mass = 0.3;
  g.contact.friction = {0.7, 0.005, 0.0001};
  g.contact.solref = {0.01, 1.0};
  cube.geoms.push_back(g);
  b.body(cube);
  // A mesh body with the inertia from mass_properties.
  const MeshData mesh = box_mesh(0.04, 0.02, 0.01);
  const MassProperties mp = mass_properties(mesh, 500.0);
  b.mesh("slab", mesh);
  BodySpec slab;
  slab.name = "slab";
  slab.pos = {-0.1, 0, 0.0};
  slab.motion = BodyMotion::Free;
  GeomSpec mg;
  mg.name = "slab_geom";
  mg.type = "mesh";
  mg.mesh = "slab";
  slab.geoms.push_back(mg);
  slab.mass = mp.mass;
  slab.com = mp.com;
  slab.inertia = mp.inertia;
  b.body(slab);
  b.robot(kGripper, "gripper_mount", {0, 0.2, 0.3}, axis_angle({1, 0, 0}, M_PI), BodyMotion::Mocap);

  Scene s = b.build();
  EXPECT_EQ(s.source(), "assembled.xml");
  EXPECT_DOUBLE_EQ(s.timestep(), 0.001);
  EXPECT_GE(s.geom("floor"), 0);
  EXPECT_GE(s.camera("front"), 0);
  EXPECT_NEAR(s.body_mass(s.body("cube")), 0.3, 1e-12);
  EXPECT_NEAR(s.body_mass(s.body("slab")), 500.0 * 0.04 * 0.02 * 0.01, 1e-12);
  const mjModel* m = s.model();
  const int cg = s.geom("cube_geom");
  EXPECT_NEAR(m->geom_friction[3 * cg], 0.7, 1e-12);
  EXPECT_NEAR(m->geom_solref[2 * cg], 0.01, 1e-12);
  // The gripper's pads survive as bodies (fusestatic off) under the mocap mount.
  const int mount = s.body("gripper_mount");
  EXPECT_GE(m->body_mocapid[mount], 0);
  EXPECT_GE(s.body("left_pad"), 0);
  EXPECT_GE(s.joint("left_finger_joint"), 0);
  EXPECT_NEAR(s.body_pos(s.body("gripper_base_link"))[2], 0.3, 1e-9);
  // The mount moves the robot.
  s.set_mocap_pose(mount, {0, 0.2, 0.4}, axis_angle({1, 0, 0}, M_PI));
  s.step(5);
  EXPECT_NEAR(s.body_pos(s.body("gripper_base_link"))[2], 0.4, 1e-9);
  // The cube falls onto the floor and rests on it.
  s.step(1000);
  EXPECT_FALSE(s.diverged());
  EXPECT_NEAR(s.body_pos(s.body("cube"))[2], 0.02, 2e-3);
  // A tactile rig finds the pads of the mounted gripper.
  auto layout = tactile::TactileLayout::load(std::string(VTLA_SOURCE_DIR) + "/configs/sensors/paxini_gripper.yaml");
  TactileRig rig(s, layout);
  EXPECT_EQ(rig.pads().size(), 2u);
}

TEST(SimSceneBuilder, CameraLooksAtItsTarget) {
  SceneBuilder b("cam");
  b.camera("c", {1, 0, 1}, {0, 0, 0});
  Scene s = b.build();
  const mjData* d = s.data();
  const int c = s.camera("c");
  // The camera's -z axis (third column of cam_xmat, negated) points at the origin.
  const double* R = d->cam_xmat + 9 * c;
  const double inv = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(-R[2], -inv, 1e-9);
  EXPECT_NEAR(-R[5], 0.0, 1e-9);
  EXPECT_NEAR(-R[8], -inv, 1e-9);
}

TEST(SimSceneBuilder, ErrorsAreClear) {
  SceneBuilder b("bad");
  std::string e = test::error_of([&] { b.raw("nonsense", "<x/>"); });
  EXPECT_NE(e.find("unknown MJCF section 'nonsense'"), std::string::npos) << e;
  BodySpec body;
  body.name = "blob";
  GeomSpec g;
  g.type = "blob";
  body.geoms.push_back(g);
  e = test::error_of([&] { b.body(body); });
  EXPECT_NE(e.find("geom type 'blob'"), std::string::npos) << e;
  e = test::error_of([&] { b.robot("/no/such/robot.urdf", "m"); });
  EXPECT_NE(e.find("/no/such/robot.urdf"), std::string::npos) << e;
  // A compile error names the model.
  SceneBuilder c("broken");
  c.raw("worldbody", "<geom type=\"box\" size=\"0.1 0.1 0.1\" typo=\"1\"/>");
  e = test::error_of([&] { c.build(); });
  EXPECT_NE(e.find("broken.xml"), std::string::npos) << e;
}

}  // namespace
}  // namespace vtla::sim
