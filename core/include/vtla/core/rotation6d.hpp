#pragma once
// The continuous 6D rotation representation of Zhou et al. (CVPR 2019): the first two columns of a
// rotation matrix, stored column-major [r11 r21 r31 r12 r22 r32]. Decoding re-orthonormalises by
// Gram-Schmidt; degenerate input (a zero or near-parallel column pair, NaN) is an Error.
#include <Eigen/Geometry>

#include "vtla/core/export.hpp"

namespace vtla {

using Vector6d = Eigen::Matrix<double, 6, 1>;

VTLA_CORE_API Vector6d rotation_to_6d(const Eigen::Matrix3d& R);
// Throws vtla::Error when |a1| is below `eps`, the part of a2 orthogonal to a1 is below
// eps * max(1, |a2|), or the input is not finite. Columns of any finite size decode (no overflow).
VTLA_CORE_API Eigen::Matrix3d rotation_from_6d(const Vector6d& v, double eps = 1e-6);

}  // namespace vtla
