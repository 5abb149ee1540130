// Taxel sensing from contacts: a resting box's weight, shear under sliding (sign of the motion, in
// the pad frame), the Gaussian kernel's conservation, and quantisation through the sensor model.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "vtla/sim/sim.hpp"

namespace vtla::sim {
namespace {

using tactile::Force3;

// The Paxini gripper pad: 9 rows (pad y) x 6 columns (pad x) at 3.3 mm; a 20 x 30 mm box 4 mm thick.
const TaxelGrid kGrid{9, 6, 0.0033, 0.0033};

// A static pad (top face at z = 0.102) turned by `yaw_deg` about z, and a 0.2 kg box on it at (x, y).
std::string rest_scene(double yaw_deg, double x = 0.0, double y = 0.0, double pad_half = 0.0) {
  const std::string hx = std::to_string(pad_half > 0 ? pad_half : 0.01), hy = std::to_string(pad_half > 0 ? pad_half : 0.015);
  return R"(<mujoco model="rest">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <default><geom friction="0.5 0.005 0.0001"/></default>
  <worldbody>
    <geom name="pad" type="box" size=")" + hx + " " + hy + R"( 0.002" pos="0 0 0.1" euler="0 0 )" +
         std::to_string(yaw_deg) + R"("/>
    <body name="box" pos=")" + std::to_string(x) + " " + std::to_string(y) + R"( 0.1045">
      <freejoint/>
      <geom name="obj" type="box" size="0.006 0.006 0.0025" mass="0.2"/>
    </body>
  </worldbody>
</mujoco>)";
}

Force3 sum(const std::vector<Force3>& f) {
  Force3 t;
  for (const auto& x : f) {
    t.fx += x.fx;
    t.fy += x.fy;
    t.fz += x.fz;
  }
  return t;
}

TEST(SimTaxels, RestingBoxWeighsItsWeight) {
  Scene s = Scene::from_xml(rest_scene(0.0), "rest.xml");
  TaxelPad pad = TaxelPad::on_geom(s, "pad", kGrid);
  s.step(500);  // 1 s to settle
  ASSERT_FALSE(s.diverged());
  const double weight = s.body_mass(s.body("box")) * 9.81;
  EXPECT_NEAR(weight, 1.962, 1e-9);
  ASSERT_FALSE(pad.contacts(s).empty());
  auto taxels = pad.forces(s);
  ASSERT_EQ(taxels.size(), 54u);
  Force3 t = sum(taxels);
  const double err = std::abs(t.fz - weight) / weight;
  std::printf("resting box: total Fz %.5f N, weight %.5f N, error %.3f %%\n", t.fz, weight, 100 * err);
  EXPECT_LT(err, 0.05);
  EXPECT_LT(std::abs(t.fx), 1e-3 * weight);
  EXPECT_LT(std::abs(t.fy), 1e-3 * weight);
  for (const auto& f : taxels) EXPECT_GE(f.fz, -1e-9);  // compression only
  // Contact points lie on the sensing face (pad frame z ~ 0, up to the contact's penetration).
  for (const auto& c : pad.contacts(s)) EXPECT_LT(std::abs(c.z), 5e-4);
}

TEST(SimTaxels, OffCentreBoxShiftsThePressure) {
  // Box at world x = +5 mm on an unrotated pad: the pressure centroid is on the +x (column) side.
  Scene s = Scene::from_xml(rest_scene(0.0, 0.005, 0.0), "rest.xml");
  TaxelPad pad = TaxelPad::on_geom(s, "pad", kGrid);
  s.step(500);
  auto f = pad.forces(s);
  double cx = 0, cy = 0, fz = 0;
  for (int t = 0; t < kGrid.taxels(); ++t) {
    auto p = kGrid.position(t);
    cx += p[0] * f[t].fz;
    cy += p[1] * f[t].fz;
    fz += f[t].fz;
  }
  cx /= fz;
  cy /= fz;
  EXPECT_GT(cx, 0.003);
  EXPECT_NEAR(cy, 0.0, 5e-4);
}

// Pushes the settled box with a world-frame horizontal force of 1.2 x the friction limit for
// 0.08 s (~3 mm of sliding, staying on a 60 x 60 mm pad) and returns the pad's total force in the
// pad frame, averaged over those steps: a sliding box chatters on its four corner contacts (single
// steps read from 0 to 1.4 x its weight), while the mean is the steady kinetic-friction force.
Force3 slide(double yaw_deg, double dir_x, double dir_y, double* slide_speed) {
  Scene s = Scene::from_xml(rest_scene(yaw_deg, 0.0, 0.0, 0.03), "slide.xml");
  TaxelPad pad = TaxelPad::on_geom(s, "pad", {18, 18, 0.0033, 0.0033});
  int box = s.body("box");
  s.step(250);
  const double push = 1.2 * 0.5 * s.body_mass(box) * 9.81;
  s.set_applied_force(box, {push * dir_x, push * dir_y, 0});
  Force3 mean;
  const int steps = 40;
  for (int i = 0; i < steps; ++i) {
    s.step();
    Force3 taxel_total = sum(pad.forces(s)), t = pad.total(s);
    EXPECT_NEAR(taxel_total.fx, t.fx, 1e-9);
    EXPECT_NEAR(taxel_total.fy, t.fy, 1e-9);
    EXPECT_NEAR(taxel_total.fz, t.fz, 1e-9);
    mean.fx += taxel_total.fx / steps;
    mean.fy += taxel_total.fy / steps;
    mean.fz += taxel_total.fz / steps;
  }
  EXPECT_FALSE(s.diverged());
  Vec3 v = s.body_linear_velocity(box);
  *slide_speed = v[0] * dir_x + v[1] * dir_y;
  return mean;
}

TEST(SimTaxels, SlidingShearPointsTheWayTheObjectSlides) {
  double speed = 0;
  // Unrotated pad, push along world (= pad) +x: friction drags the pad along +x.
  Force3 t = slide(0.0, 1.0, 0.0, &speed);
  std::printf("slide +x: speed %.4f m/s, mean Fx %.4f N, Fy %.4f N, Fz %.4f N (Fx/Fz %.3f, mu 0.5; weight 1.962 N)\n",
              speed, t.fx, t.fy, t.fz, t.fx / t.fz);
  EXPECT_NEAR(t.fz, 1.962, 0.1 * 1.962);
  EXPECT_GT(speed, 0.01);
  EXPECT_GT(t.fx, 0.3 * 0.5 * t.fz);  // kinetic friction ~ mu * N
  EXPECT_LT(t.fx, 1.1 * 0.5 * t.fz);
  EXPECT_LT(std::abs(t.fy), 0.05 * t.fx);
  // Push along world -y: pad Fy negative.
  t = slide(0.0, 0.0, -1.0, &speed);
  std::printf("slide -y: speed %.4f m/s, Fx %.4f N, Fy %.4f N, Fz %.4f N\n", speed, t.fx, t.fy, t.fz);
  EXPECT_GT(speed, 0.01);
  EXPECT_LT(t.fy, -0.3 * 0.5 * t.fz);
  // Pad turned 90 deg about z: its x axis is world +y, its y axis world -x. A world +x push is
  // a slide along pad -y, so the shear shows in pad Fy with a negative sign, not in Fx.
  t = slide(90.0, 1.0, 0.0, &speed);
  std::printf("slide +x on a pad yawed 90 deg: Fx %.4f N, Fy %.4f N\n", t.fx, t.fy);
  EXPECT_LT(t.fy, -0.3 * 0.5 * t.fz);
  EXPECT_LT(std::abs(t.fx), 0.05 * std::abs(t.fy));
}

TEST(SimTaxels, GaussianSpreadPreservesTheTotal) {
  TaxelGrid g{4, 3, 0.002, 0.0};  // sigma 0 = one pitch
  std::vector<Force3> taxels(12);
  const Force3 f{0.3, -0.2, 1.7};
  for (auto [x, y] : std::vector<std::pair<double, double>>{{0, 0}, {0.0013, -0.0021}, {0.5, 0.5}, {-3.0, 0.0}}) {
    std::fill(taxels.begin(), taxels.end(), Force3{});
    spread_force(g, x, y, f, taxels);
    Force3 t = sum(taxels);
    EXPECT_NEAR(t.fx, f.fx, 1e-12);
    EXPECT_NEAR(t.fy, f.fy, 1e-12);
    EXPECT_NEAR(t.fz, f.fz, 1e-12);
  }
  // On a taxel centre, that taxel gets the largest share and its neighbours exp(-1/2) of it.
  std::fill(taxels.begin(), taxels.end(), Force3{});
  auto p = g.position(4);  // row 1, col 1
  spread_force(g, p[0], p[1], {0, 0, 1}, taxels);
  for (int t = 0; t < 12; ++t) EXPECT_LE(taxels[t].fz, taxels[4].fz);
  EXPECT_NEAR(taxels[3].fz / taxels[4].fz, std::exp(-0.5), 1e-12);
  EXPECT_NEAR(taxels[1].fz / taxels[4].fz, std::exp(-0.5), 1e-12);
  // A point far off the grid lands on the nearest taxels, without NaN.
  std::fill(taxels.begin(), taxels.end(), Force3{});
  spread_force(g, 100.0, 100.0, {0, 0, 1}, taxels);
  EXPECT_NEAR(taxels[11].fz, 1.0, 1e-9);
  EXPECT_THROW(spread_force(g, NAN, 0, f, taxels), Error);
  std::vector<Force3> wrong(3);
  EXPECT_THROW(spread_force(g, 0, 0, f, wrong), Error);
}

TEST(SimTaxels, RigQuantisesThroughTheSensorModel) {
  // Two pads named as in configs/sensors/paxini_gripper.yaml; the box rests on the left one.
  tactile::TactileLayout layout;
  layout.name = "gripper";
  layout.pads = {{"pad", 9, 6, 3.3, 0, 0}, {"other", 9, 6, 3.3, 0, 6}};
  std::string xml = rest_scene(0.0);
  xml.replace(xml.find("</worldbody>"), 0, R"(<geom name="other" type="box" size="0.01 0.015 0.002" pos="0.5 0 0.1"/>)");
  Scene s = Scene::from_xml(xml, "rig.xml");
  TactileRig rig(s, layout);
  s.step(500);
  tactile::SensorModel sensor;  // Paxini: 0.1 N units, Fz uint8
  tactile::TactileFrame raw = rig.forces(s), q = rig.measure(s, sensor);
  ASSERT_EQ(q.pads.size(), 2u);
  double fz = 0, raw_fz = 0;
  int loaded = 0;
  for (size_t t = 0; t < q.pads[0].size(); ++t) {
    fz += q.pads[0][t].fz;
    raw_fz += raw.pads[0][t].fz;
    loaded += raw.pads[0][t].fz > 0;
    EXPECT_NEAR(q.pads[0][t].fz, raw.pads[0][t].fz, 0.05 + 1e-9);
    EXPECT_NEAR(std::round(q.pads[0][t].fz / 0.1) * 0.1, q.pads[0][t].fz, 1e-9);  // whole units
  }
  // Each loaded taxel rounds to whole units (under half a unit, 0.05 N, reads zero): the quantised
  // total is the weight within half a unit per loaded taxel.
  EXPECT_NEAR(raw_fz, 1.962, 1e-3);
  EXPECT_GT(loaded, 4);  // the box's 12 x 12 mm face covers several taxels
  EXPECT_NEAR(fz, raw_fz, 0.05 * loaded + 1e-9);
  for (const auto& f : q.pads[1]) EXPECT_EQ(f.fz, 0.0);
  layout.pads[1].name = "missing";
  EXPECT_THROW(TactileRig(s, layout), Error);
}

}  // namespace
}  // namespace vtla::sim
