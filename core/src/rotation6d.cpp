#include "vtla/core/rotation6d.hpp"

#include <algorithm>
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
  // Each column is scaled by its largest entry first, so that no norm or product overflows (a
  // column of 1e200 would make norm() Inf and decode to a zero "rotation").
  auto unit = [](const Eigen::Vector3d& a, double& norm) {
    const double s = a.cwiseAbs().maxCoeff();
    if (!(s > 0)) {
      norm = 0.0;
      return Eigen::Vector3d::Zero().eval();
    }
    const Eigen::Vector3d scaled = a / s;
    const double n = scaled.norm();  // in [1, sqrt(3)]
    norm = s * n;                    // may round to Inf for entries near DBL_MAX; only compared
    return (scaled / n).eval();
  };
  double n1 = 0.0, m2 = 0.0;
  const Eigen::Vector3d b1 = unit(v.head<3>(), n1);
  if (!(n1 >= eps)) {
    std::ostringstream os;
    os << "first column (r6d_0..r6d_2) has norm " << n1 << " < " << eps << " (degenerate 6D rotation)";
    throw Error("rotation_from_6d", os.str());
  }
  // Gram-Schmidt: b1 along a1, b2 = the part of a2 orthogonal to b1, b3 completes a right-handed frame.
  // On unit vectors: the orthogonal part of a2 is |a2| * sine, and it must reach eps * max(1, |a2|),
  // i.e. relative once |a2| > 1 (for a huge parallel pair the rounding residual alone would pass an
  // absolute test and give an arbitrary b2).
  const Eigen::Vector3d a2_unit = unit(v.tail<3>(), m2);
  const Eigen::Vector3d u2 = a2_unit - b1.dot(a2_unit) * b1;
  const double sine = u2.norm();
  if (!(m2 > 0) || !(sine >= eps * std::max(1.0, 1.0 / m2))) {
    std::ostringstream os;
    os << "second column (r6d_3..r6d_5) is (nearly) parallel to the first or too short: orthogonal part has norm "
       << sine * m2 << " < " << eps * std::max(1.0, m2) << " (degenerate 6D rotation)";
    throw Error("rotation_from_6d", os.str());
  }
  const Eigen::Vector3d b2 = u2 / sine;
  Eigen::Matrix3d R;
  R.col(0) = b1;
  R.col(1) = b2;
  R.col(2) = b1.cross(b2);
  return R;
}

}  // namespace vtla
