// Volume, centre of mass and inertia of a closed triangle mesh (uniform density) by the divergence
// theorem: each face (a, b, c) and the origin span a tetrahedron of signed volume det[a b c] / 6, and
// the polynomial moments of a tetrahedron with one vertex at the origin have closed forms:
//   int x_i dV       = det / 24  * (a_i + b_i + c_i)
//   int x_i x_j dV   = det / 120 * (sum over vertices p of 2 p_i p_j  +  sum over pairs p != q of p_i q_j)
// Summed over faces the signs cancel outside the solid, leaving the solid's moments. Moments are
// taken about the vertices' centroid, which keeps the sums well conditioned far from the origin.
#include <cmath>

#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::sim {

MassProperties mass_properties(const MeshData& mesh, double density) {
  const std::string where = mesh.source.empty() ? "mesh" : mesh.source;
  if (!(density > 0.0) || !std::isfinite(density)) throw Error(where, "density must be > 0 kg/m^3");
  if (mesh.faces.empty()) throw Error(where, "mesh has no triangles: no volume");
  Vec3 o{0, 0, 0};
  for (const Vec3& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) o[k] += v[k] / static_cast<double>(mesh.vertices.size());
  double vol = 0.0, m1[3] = {0, 0, 0}, m2[3][3] = {{0}};
  const int nv = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.faces) {
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv) throw Error(where, "face indexes vertex " + std::to_string(t[k]) + " out of range");
    double p[3][3];
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k) p[v][k] = mesh.vertices[t[v]][k] - o[k];
    const double det = p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) - p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
                       p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
    vol += det / 6.0;
    for (int i = 0; i < 3; ++i) {
      m1[i] += det / 24.0 * (p[0][i] + p[1][i] + p[2][i]);
      for (int j = 0; j < 3; ++j) {
        double s = 0.0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) s += (a == b ? 2.0 : 1.0) * p[a][i] * p[b][j];
        m2[i][j] += det / 120.0 * s;
      }
    }
  }
  // A zero volume against the bounding box's means an open, flat or self-cancelling mesh.
  double box = 1.0;
  for (int k = 0; k < 3; ++k) box *= std::max(mesh.aabb_max[k] - mesh.aabb_min[k], 0.0);
  if (!std::isfinite(vol) || std::abs(vol) <= 1e-12 * std::max(box, 1e-300) || vol == 0.0)
    throw Error(where, "mesh encloses no volume (open, flat or degenerate; signed volume " + std::to_string(vol) + " m^3)");
  MassProperties mp;
  mp.inverted = vol < 0.0;
  const double sgn = mp.inverted ? -1.0 : 1.0;  // an inside-out mesh negates every moment
  mp.volume = sgn * vol;
  mp.mass = density * mp.volume;
  double c[3];
  for (int i = 0; i < 3; ++i) {
    c[i] = m1[i] / vol;
    mp.com[i] = o[i] + c[i];
  }
  // Second moments about the centre of mass (parallel axis), then the inertia tensor.
  double s[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s[i][j] = density * sgn * m2[i][j] - mp.mass * c[i] * c[j];
  const double tr = s[0][0] + s[1][1] + s[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) mp.inertia[3 * i + j] = (i == j ? tr : 0.0) - s[i][j];
  return mp;
}

}  // namespace vtla::sim
