// The 6D rotation representation: layout, round trip, Gram-Schmidt of perturbed input, degenerate input.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "vtla/core/error.hpp"
#include "vtla/core/rotation6d.hpp"

namespace {

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));  // uniform on SO(3) once normalised
  return q.normalized().toRotationMatrix();
}

TEST(kinematics_rotation6d, LayoutIsFirstTwoColumnsColumnMajor) {
  Eigen::Matrix3d R;
  R << 1, 2, 3,  //
      4, 5, 6,   //
      7, 8, 9;
  const vtla::Vector6d v = vtla::rotation_to_6d(R);
  vtla::Vector6d expected;
  expected << 1, 4, 7, 2, 5, 8;
  EXPECT_EQ(v, expected);
}

TEST(kinematics_rotation6d, RoundTripOnThousandRandomRotations) {
  std::mt19937_64 rng(42);
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d R = random_rotation(rng);
    const Eigen::Matrix3d back = vtla::rotation_from_6d(vtla::rotation_to_6d(R));
    worst = std::max(worst, (back - R).cwiseAbs().maxCoeff());
  }
  RecordProperty("max_abs_error", std::to_string(worst));
  std::printf("6D round trip, 1000 rotations: max abs error %.3e\n", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST(kinematics_rotation6d, DecodesPerturbedInputToAProperRotation) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.2);
  for (int i = 0; i < 200; ++i) {
    vtla::Vector6d v = vtla::rotation_to_6d(random_rotation(rng));
    for (int k = 0; k < 6; ++k) v[k] = 3.0 * v[k] + noise(rng);  // scaled, non-orthogonal columns
    const Eigen::Matrix3d R = vtla::rotation_from_6d(v);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    // Gram-Schmidt keeps the direction of the first column.
    EXPECT_LT((R.col(0) - v.head<3>().normalized()).norm(), 1e-12);
  }
}

TEST(kinematics_rotation6d, DegenerateInputThrows) {
  vtla::Vector6d zero_first;
  zero_first << 0, 0, 0, 0, 1, 0;
  EXPECT_THROW(vtla::rotation_from_6d(zero_first), vtla::Error);

  vtla::Vector6d tiny_first;
  tiny_first << 1e-9, 0, 0, 0, 1, 0;
  EXPECT_THROW(vtla::rotation_from_6d(tiny_first), vtla::Error);

  vtla::Vector6d parallel;
  parallel << 1, 2, 3, -2, -4, -6;
  EXPECT_THROW(vtla::rotation_from_6d(parallel), vtla::Error);

  vtla::Vector6d zero_second;
  zero_second << 1, 0, 0, 0, 0, 0;
  EXPECT_THROW(vtla::rotation_from_6d(zero_second), vtla::Error);

  vtla::Vector6d nan_input;
  nan_input << 1, 0, 0, 0, std::numeric_limits<double>::quiet_NaN(), 0;
  EXPECT_THROW(vtla::rotation_from_6d(nan_input), vtla::Error);

  vtla::Vector6d inf_input;
  inf_input << std::numeric_limits<double>::infinity(), 0, 0, 0, 1, 0;
  EXPECT_THROW(vtla::rotation_from_6d(inf_input), vtla::Error);

  try {
    vtla::rotation_from_6d(parallel);
    FAIL() << "expected vtla::Error";
  } catch (const vtla::Error& e) {
    EXPECT_NE(std::string(e.what()).find("parallel"), std::string::npos) << e.what();
  }
}

TEST(kinematics_rotation6d, EpsilonIsHonoured) {
  vtla::Vector6d v;
  v << 1e-4, 0, 0, 0, 1, 0;  // |a1| = 1e-4: fine at the default eps, degenerate at eps = 1e-3
  EXPECT_NO_THROW(vtla::rotation_from_6d(v));
  EXPECT_THROW(vtla::rotation_from_6d(v, 1e-3), vtla::Error);
}

}  // namespace
