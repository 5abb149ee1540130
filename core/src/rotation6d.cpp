#include "vtla/core/rotation6d.hpp"

#include <cmath>
#include <sstream>

#include "vtla/core/error.hpp"

namespace vtla {

Vector6d rotation_to_6d(const Eigen::Matrix3d& R) {
  // First two columns, column-major: [r11 r21 r31 r12 r22 r32].
  Vector6d v;
  v.head<3>() = R.col(0);
  v.tail<3>() = R.col(1);
  return v;
}

Eigen::Matrix3d rotation_from_6d(const Vector6d& v, double eps) {
  if (!v.allFinite()) {
    std::ostringstream os;
    os << "6D rotation is not finite: [" << v.transpose() << "]";
    throw Error("rotation_from_6d", os.str());
  }
  const Eigen::Vector3d a1 = v.head<3>();
  const Eigen::Vector3d a2 = v.tail<3>();
  const double n1 = a1.norm();
  if (n1 < eps) {
    std::ostringstream os;
    os << "first column has norm " << n1 << " < " << eps << " (degenerate 6D rotation)";
    throw Error("rotation_from_6d", os.str());
  }
  // Gram-Schmidt: b1 along a1, b2 = the part of a2 orthogonal to b1, b3 completes a right-handed frame.
  const Eigen::Vector3d b1 = a1 / n1;
  const Eigen::Vector3d u2 = a2 - b1.dot(a2) * b1;
  const double n2 = u2.norm();
  if (n2 < eps) {
    std::ostringstream os;
    os << "second column is (nearly) parallel to the first: orthogonal part has norm " << n2 << " < "
       << eps << " (degenerate 6D rotation)";
    throw Error("rotation_from_6d", os.str());
  }
  const Eigen::Vector3d b2 = u2 / n2;
  Eigen::Matrix3d R;
  R.col(0) = b1;
  R.col(1) = b2;
  R.col(2) = b1.cross(b2);
  return R;
}

}  // namespace vtla
