#pragma once
// Small helpers the benchmark task and its scripted expert share (internal to libvtla).
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vtla::tasks::detail {

// U(lo, hi) from 53 random bits (the same numbers on every platform, unlike std distributions).
inline double uniform(std::mt19937_64& r, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(r() >> 11) * (1.0 / 9007199254740992.0);
}

// The tool pointing straight down with the fingers opening along (cos phi, sin phi, 0).
inline Eigen::Matrix3d tool_down(double phi) {
  Eigen::Matrix3d R;
  R.col(1) = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
  R.col(2) = Eigen::Vector3d(0.0, 0.0, -1.0);
  R.col(0) = R.col(1).cross(R.col(2));
  return R;
}

// The hand's side-grasp orientation: palm normal (hand x) along the horizontal approach direction
// (cos phi, sin phi, 0), hand y (index side) up, the fingers (hand z) horizontal.
inline Eigen::Matrix3d palm_facing(double phi) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
  R.col(1) = Eigen::Vector3d(0.0, 0.0, 1.0);
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

}  // namespace vtla::tasks::detail
