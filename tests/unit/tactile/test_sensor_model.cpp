// Quantisation at the Paxini range limits, the rounding rule, and the seeded noise.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tactile_test_util.hpp"
#include "vtla/core/error.hpp"

using namespace vtla::tactile;

namespace {
const SensorSpec paxini;  // defaults: Fx/Fy int8, Fz uint8, 0.1 N per unit
int32_t qx(double n) { return quantise(paxini, 0, n); }
int32_t qz(double n) { return quantise(paxini, 2, n); }
}  // namespace

TEST(TactileQuantise, ShearSaturatesAtInt8Limits) {
  EXPECT_EQ(qx(12.7), 127);
  EXPECT_EQ(qx(12.74), 127);
  EXPECT_EQ(qx(12.75), 127);   // rounds to 128, saturates
  EXPECT_EQ(qx(12.8), 127);
  EXPECT_EQ(qx(1e9), 127);
  EXPECT_EQ(qx(-12.8), -128);
  EXPECT_EQ(qx(-12.85), -128);
  EXPECT_EQ(qx(-12.9), -128);
  EXPECT_EQ(qx(-1e9), -128);
  EXPECT_EQ(quantise(paxini, 1, 12.8), 127);
  EXPECT_EQ(quantise(paxini, 1, -12.9), -128);
}

TEST(TactileQuantise, NormalSaturatesAtUint8Limits) {
  EXPECT_EQ(qz(25.5), 255);
  EXPECT_EQ(qz(25.54), 255);
  EXPECT_EQ(qz(25.6), 255);
  EXPECT_EQ(qz(0.0), 0);
  EXPECT_EQ(qz(-0.3), 0);  // a pull reads as no load
  EXPECT_EQ(qz(-100), 0);
}

TEST(TactileQuantise, RoundsHalfAwayFromZeroAsWritten) {
  EXPECT_EQ(qx(0.04), 0);
  EXPECT_EQ(qx(0.05), 1);
  EXPECT_EQ(qx(-0.05), -1);
  EXPECT_EQ(qx(0.15), 2);   // 0.15 / 0.1 is 1.4999999999999998 in binary: still a tie, away from zero
  EXPECT_EQ(qx(-0.15), -2);
  EXPECT_EQ(qx(0.25), 3);
  EXPECT_EQ(qx(0.1499), 1);
  EXPECT_EQ(qx(1.0), 10);
  EXPECT_EQ(qx(-1.04), -10);
  EXPECT_EQ(qz(0.05), 1);
  EXPECT_EQ(qz(10.05), 101);
  // Every representable reading survives a round trip through newtons.
  for (int q = -128; q <= 127; ++q) EXPECT_EQ(qx(q * 0.1), q) << q;
  for (int q = 0; q <= 255; ++q) EXPECT_EQ(qz(q * 0.1), q) << q;
}

TEST(TactileQuantise, NonFiniteIsAnError) {
  EXPECT_THROW(qx(std::nan("")), vtla::Error);
  EXPECT_THROW(qz(std::numeric_limits<double>::infinity()), vtla::Error);
  try {
    qz(-std::numeric_limits<double>::infinity());
    FAIL();
  } catch (const vtla::Error& e) {
    EXPECT_NE(std::string(e.what()).find("fz is not finite"), std::string::npos) << e.what();
  }
}

TEST(TactileSensorSpec, ValidatesRanges) {
  SensorSpec s;
  EXPECT_NO_THROW(s.validate());
  s.fx_max = 12.75;  // not a whole 0.1 N unit
  EXPECT_THROW(s.validate(), vtla::Error);
  s = {};
  s.fz_min = 1, s.fz_max = 1;
  EXPECT_THROW(s.validate(), vtla::Error);
  s = {};
  s.resolution = 0;
  EXPECT_THROW(s.validate(), vtla::Error);
  s = {};
  s.noise_std = -1;
  EXPECT_THROW(s.validate(), vtla::Error);
  // Another wire format: 0.05 N units, Fz up to 50 N.
  s = {};
  s.resolution = 0.05, s.fz_max = 50;
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(quantise(s, 2, 50.0), 1000);
  EXPECT_EQ(quantise(s, 2, 0.025), 1);
}

TEST(TactileSensorModel, QuantisesAndDequantisesWithoutNoise) {
  SensorModel m;
  RawTaxel r = m.quantise({1.23, -20.0, 30.0});
  EXPECT_EQ(r.fx, 12);
  EXPECT_EQ(r.fy, -128);
  EXPECT_EQ(r.fz, 255);
  Force3 f = m.dequantise(r);
  EXPECT_NEAR(f.fx, 1.2, 1e-12);
  EXPECT_NEAR(f.fy, -12.8, 1e-12);
  EXPECT_NEAR(f.fz, 25.5, 1e-12);
  TactileFrame in{{{{0.05, 0.0, 3.33}}}};
  TactileFrame out = m.measure(in);
  EXPECT_NEAR(out.pads[0][0].fx, 0.1, 1e-12);
  EXPECT_NEAR(out.pads[0][0].fz, 3.3, 1e-12);
}

TEST(TactileSensorModel, NoiseIsSeededAndHasTheRequestedSpread) {
  SensorSpec s;
  s.noise_std = 0.5;
  SensorModel a(s, 7), b(s, 7), c(s, 8);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  bool differs = false;
  for (int i = 0; i < n; ++i) {
    RawTaxel ra = a.read({0.0, 0.0, 10.0}), rb = b.read({0.0, 0.0, 10.0}), rc = c.read({0.0, 0.0, 10.0});
    EXPECT_EQ(ra.fx, rb.fx);
    EXPECT_EQ(ra.fz, rb.fz);
    differs = differs || ra.fx != rc.fx || ra.fz != rc.fz;
    double v = ra.fz * 0.1 - 10.0;
    sum += v;
    sum2 += v * v;
  }
  EXPECT_TRUE(differs);
  double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(sd, std::sqrt(0.25 + 0.01 / 12), 0.02);  // noise plus the quantisation step's own spread
}

TEST(TactileSensorModel, MeasureRejectsNonFiniteForces) {
  SensorModel m;
  TactileFrame in{{{{0, 0, 0}, {0, std::nan(""), 0}}}};
  try {
    m.measure(in);
    FAIL();
  } catch (const vtla::Error& e) {
    EXPECT_NE(std::string(e.what()).find("taxel 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fy is not finite"), std::string::npos) << e.what();
  }
}
