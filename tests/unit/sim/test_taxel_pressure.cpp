// The Geometry pressure model (docs/sim.md, "Taxel pressure"): a cylinder pressed along its side
// reads a line along its axis, a box face a filled patch, a sphere a disk, an edge a line, each at
// the contact's orientation and position, with the pad's total equal to MuJoCo's contact force;
// bumps read as bumps. The earlier ContactPoints model is printed beside it for comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "vtla/sim/sim.hpp"
#include "vtla/tactile/contact_stats.hpp"

namespace vtla::sim {
namespace {

using tactile::Force3;

constexpr int kRows = 9, kCols = 6;
constexpr double kPitch = 0.0033;

std::string num(double v) { return std::to_string(v); }

// A static 9 x 6 pad (face up at z = 0.1, turned by pad_yaw) and one object on a vertical slide
// joint (so it presses without tipping) at (x, y), its first geom turned by `quat`, pressed by its weight.
std::string press_scene(const std::string& geom, const Quat& quat, double x, double y, double z, double pad_yaw = 0.0) {
  const double hx = kCols * kPitch / 2 + 1e-4, hy = kRows * kPitch / 2 + 1e-4;
  // The first geom carries the orientation (the body's axes stay the world's, so the joint is vertical).
  std::string oriented = geom;
  oriented.insert(oriented.find("<geom") + 5, " quat=\"" + num(quat[0]) + " " + num(quat[1]) + " " + num(quat[2]) + " " + num(quat[3]) + "\"");
  return R"(<mujoco model="press">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <default><geom friction="0.5 0.005 0.0001" solref="0.004 1"/></default>
  <worldbody>
    <geom name="pad" type="box" size=")" + num(hx) + " " + num(hy) + R"( 0.002" pos="0 0 0.098" euler="0 0 )" + num(pad_yaw) + R"("/>
    <body name="object" pos=")" + num(x) + " " + num(y) + " " + num(z) + R"(">
      <joint name="press" type="slide" axis="0 0 1" damping="5"/>
      )" + oriented + R"(
    </body>
  </worldbody>
</mujoco>)";
}

Quat mul(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

struct Pressed {
  tactile::PadPressure geometry, contact_points;
  double total_fz = 0, reported_fz = 0, total_shear = 0, reported_shear = 0;
};

// Settles the object for 1 s and reads the pad under both models.
Pressed press(const std::string& xml) {
  Scene s = Scene::from_xml(xml, "press.xml");
  TaxelPad geo = TaxelPad::on_geom(s, "pad", {kRows, kCols, kPitch, kPitch});
  TaxelGrid legacy{kRows, kCols, kPitch, kPitch};
  legacy.model = PressureModel::ContactPoints;
  TaxelPad old = TaxelPad::on_geom(s, "pad", legacy);
  s.step(500);
  EXPECT_FALSE(s.diverged());
  Pressed p;
  const auto f = geo.forces(s);
  for (const auto& t : f) p.total_fz += t.fz, p.total_shear += std::hypot(t.fx, t.fy);
  const Force3 r = geo.total(s);
  p.reported_fz = r.fz;
  p.reported_shear = std::hypot(r.fx, r.fy);
  p.geometry = tactile::pad_pressure(f, kRows, kCols);
  p.contact_points = tactile::pad_pressure(old.forces(s), kRows, kCols);
  return p;
}

// Where a pad-frame point (x, y) [m] sits in taxel coordinates.
double col_of(double x) { return x / kPitch + 0.5 * (kCols - 1); }
double row_of(double y) { return y / kPitch + 0.5 * (kRows - 1); }

// Angle difference modulo 180 degrees (an axis has no sign).
double axis_error(double a, double b) {
  double d = std::fmod(std::abs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

void report(const char* what, const Pressed& p) {
  std::printf("%s: geometry centroid (row %.2f, col %.2f) axis %.1f deg, spread %.2f x %.2f, %d active; "
              "contact points centroid (row %.2f, col %.2f) axis %.1f deg, spread %.2f x %.2f, %d active; Fz %.4f / %.4f N\n",
              what, p.geometry.row, p.geometry.col, p.geometry.axis_deg, p.geometry.major, p.geometry.minor, p.geometry.active,
              p.contact_points.row, p.contact_points.col, p.contact_points.axis_deg, p.contact_points.major,
              p.contact_points.minor, p.contact_points.active, p.total_fz, p.reported_fz);
}

void expect_force_kept(const Pressed& p, double weight) {
  EXPECT_NEAR(p.total_fz, p.reported_fz, 0.01 * p.reported_fz);  // the map's total = mj_contactForce's
  EXPECT_NEAR(p.total_shear, p.reported_shear, 1e-9 + 0.01 * p.reported_fz);
  EXPECT_NEAR(p.reported_fz, weight, 0.05 * weight);  // and that is the object's weight
}

TEST(SimTaxelPressure, CylinderAlongItsSideReadsALineAlongItsAxis) {
  // Radius 15 mm, 18 mm long, axis horizontal at 30 deg from pad x, centred at (2, -3) mm.
  const double yaw = 30.0, x = 0.002, y = -0.003;
  const Quat q = mul(axis_angle({0, 0, 1}, yaw * M_PI / 180), axis_angle({0, 1, 0}, M_PI / 2));
  const std::string g = R"(<geom type="cylinder" size="0.015 0.009" mass="0.4"/>)";
  const Pressed p = press(press_scene(g, q, x, y, 0.1 + 0.015 - 1e-4));
  report("cylinder", p);
  expect_force_kept(p, 0.4 * 9.81);
  EXPECT_LT(axis_error(p.geometry.axis_deg, yaw), 10.0);
  EXPECT_GT(p.geometry.major, 2.0 * p.geometry.minor);  // a line, not a blob
  EXPECT_NEAR(p.geometry.row, row_of(y), 1.0);
  EXPECT_NEAR(p.geometry.col, col_of(x), 1.0);
}

TEST(SimTaxelPressure, BoxFaceReadsAFilledPatch) {
  // An 8 x 16 mm face turned by -20 deg, centred at (-1, 2) mm: the patch covers its area.
  const double yaw = -20.0, x = -0.001, y = 0.002;
  const std::string g = R"(<geom type="box" size="0.008 0.004 0.004" mass="0.3"/>)";
  const Pressed p = press(press_scene(g, axis_angle({0, 0, 1}, yaw * M_PI / 180), x, y, 0.1 + 0.004 - 1e-4));
  report("box face", p);
  expect_force_kept(p, 0.3 * 9.81);
  EXPECT_LT(axis_error(p.geometry.axis_deg, yaw), 10.0);
  // 8 x 16 mm is about 11.8 taxel areas: a filled patch, not a few points.
  EXPECT_GE(p.geometry.active, 8);
  EXPECT_LE(p.geometry.active, 24);
  EXPECT_NEAR(p.geometry.row, row_of(y), 1.0);
  EXPECT_NEAR(p.geometry.col, col_of(x), 1.0);
}

TEST(SimTaxelPressure, SphereReadsADisk) {
  const double x = 0.003, y = -0.004;
  const std::string g = R"(<geom type="sphere" size="0.02" mass="0.3"/>)";
  const Pressed p = press(press_scene(g, {1, 0, 0, 0}, x, y, 0.1 + 0.02 - 1e-4));
  report("sphere", p);
  expect_force_kept(p, 0.3 * 9.81);
  EXPECT_LT(p.geometry.major, 1.25 * p.geometry.minor);  // round
  EXPECT_GE(p.geometry.active, 4);
  EXPECT_NEAR(p.geometry.row, row_of(y), 1.0);
  EXPECT_NEAR(p.geometry.col, col_of(x), 1.0);
}

TEST(SimTaxelPressure, EdgeReadsALineAlongIt) {
  // A 16 mm box stood on one long edge (turned 45 deg about its length), the edge at 60 deg from
  // pad x through (0, 1) mm; on a pad turned by 15 deg, so the pad frame matters: 45 deg there.
  const double yaw = 60.0, pad_yaw = 15.0, x = 0.0, y = 0.001;
  const Quat q = mul(axis_angle({0, 0, 1}, yaw * M_PI / 180), axis_angle({1, 0, 0}, M_PI / 4));
  const std::string g = R"(<geom type="box" size="0.008 0.003 0.003" mass="0.3"/>)";
  const Pressed p = press(press_scene(g, q, x, y, 0.1 + 0.003 * std::sqrt(2.0) - 1e-4, pad_yaw));
  report("edge", p);
  expect_force_kept(p, 0.3 * 9.81);
  EXPECT_LT(axis_error(p.geometry.axis_deg, yaw - pad_yaw), 10.0);
  EXPECT_GT(p.geometry.major, 2.5 * p.geometry.minor);
  // (0, 1) mm in the world is (sin 15, cos 15) mm in the pad frame.
  const double c = std::cos(pad_yaw * M_PI / 180), s = std::sin(pad_yaw * M_PI / 180);
  EXPECT_NEAR(p.geometry.row, row_of(-s * x + c * y), 1.0);
  EXPECT_NEAR(p.geometry.col, col_of(c * x + s * y), 1.0);
}

TEST(SimTaxelPressure, BumpsReadAsBumps) {
  // A flat plate with four small caps (radius 1.2 mm, protruding 0.6 mm) over the taxels at rows
  // 3 and 5, columns 1 and 4: four separate pressure peaks, the taxels between them unloaded.
  std::string g = R"(<geom type="box" size="0.02 0.02 0.002" mass="0.3"/>)";
  for (double bx : {-1.5 * kPitch, 1.5 * kPitch})
    for (double by : {-kPitch, kPitch})
      g += "<geom type=\"sphere\" size=\"0.0012\" mass=\"0.001\" pos=\"" + num(bx) + " " + num(by) + " " + num(-0.002 - 0.0012 + 0.0006) + "\"/>";
  Scene s = Scene::from_xml(press_scene(g, {1, 0, 0, 0}, 0, 0, 0.1 + 0.002 + 0.0006 - 1e-4), "bumps.xml");
  TaxelPad pad = TaxelPad::on_geom(s, "pad", {kRows, kCols, kPitch, kPitch});
  s.step(500);
  const auto f = pad.forces(s);
  double total = 0, peaks = 0, between = 0;
  for (int t = 0; t < kRows * kCols; ++t) total += f[t].fz;
  for (int r : {3, 5})
    for (int c : {1, 4}) peaks += f[r * kCols + c].fz;
  for (int c : {2, 3}) between += f[3 * kCols + c].fz + f[4 * kCols + c].fz + f[5 * kCols + c].fz;
  between += f[4 * kCols + 1].fz + f[4 * kCols + 4].fz;
  std::printf("bumps: four cap taxels %.4f N, the eight between them %.4f N, total %.4f N\n", peaks, between, total);
  EXPECT_GT(peaks, 0.8 * total);
  EXPECT_LT(between, 0.05 * total);
  for (int r : {3, 5})
    for (int c : {1, 4}) EXPECT_GT(f[r * kCols + c].fz, 0.1 * total) << "cap over row " << r << ", column " << c;
}

TEST(SimTaxelPressure, OffThePadFallsBackToTheContactPoints) {
  // A contact whose surface enters no taxel's skin still reports its whole force.
  TaxelGrid g{kRows, kCols, kPitch, kPitch};
  g.layer = 1e-9;
  const std::string geom = R"(<geom type="sphere" size="0.02" mass="0.3"/>)";
  Scene s = Scene::from_xml(press_scene(geom, {1, 0, 0, 0}, 0.003, 0.0, 0.1 + 0.02 + 0.001), "fallback.xml");
  TaxelPad pad = TaxelPad::on_geom(s, "pad", g);
  s.step(500);
  double fz = 0;
  for (const auto& t : pad.forces(s)) fz += t.fz;
  EXPECT_NEAR(fz, pad.total(s).fz, 1e-9);
  EXPECT_GT(fz, 1.0);
}

TEST(SimTaxelPressure, BadGridsAreRefused) {
  TaxelGrid g{kRows, kCols, kPitch, kPitch};
  g.layer = 0;
  EXPECT_THROW(g.validate("pad"), Error);
  g.layer = 5e-4;
  g.samples = 0;
  EXPECT_THROW(g.validate("pad"), Error);
  EXPECT_EQ(parse_pressure_model("geometry"), PressureModel::Geometry);
  EXPECT_EQ(std::string(pressure_model_name(PressureModel::ContactPoints)), "contact_points");
  EXPECT_THROW(parse_pressure_model("gaussian"), Error);
}

}  // namespace
}  // namespace vtla::sim
