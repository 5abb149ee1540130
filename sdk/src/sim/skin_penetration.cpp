// The Geometry pressure model's measurement (docs/sim.md, "Taxel pressure"): per taxel, how far a
// touching body's surface enters the pad's compliant skin. Rays start behind the taxel's area (a
// samples x samples sub-grid; inside the pad, outside anything touching it) and run along the
// pad's outward normal; the first hit on the body's collision geoms is the surface there. The skin is `layer` thick, so the
// penetration is layer - gap, where gap is the surface's height above the pad's face (negative
// where the soft contact lets the body sink into the pad).
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/scene_impl.hpp"

namespace vtla::sim {

namespace {

// Distance along the unit ray to geom g's surface, or -1 for no hit.
double ray_to_geom(const mjModel* m, const mjData* d, int g, const mjtNum pnt[3], const mjtNum vec[3]) {
  switch (m->geom_type[g]) {
    case mjGEOM_MESH: return mj_rayMesh(m, d, g, pnt, vec);
    case mjGEOM_HFIELD: return mj_rayHfield(m, d, g, pnt, vec);
    default: return mju_rayGeom(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m->geom_size + 3 * g, pnt, vec, m->geom_type[g]);
  }
}

}  // namespace

std::vector<double> TaxelPad::skin_penetration(const Scene& scene, int body) const {
  const mjModel* m = scene.model();
  const mjData* d = scene.data();
  const int n = grid_.taxels();
  std::vector<double> out(static_cast<size_t>(n), 0.0);
  if (body < 0 || body >= m->nbody) return out;
  const Vec3 o = origin(scene);
  const Mat3 R = rotation(scene);
  const mjtNum normal[3] = {R[2], R[5], R[8]};  // the pad frame's z axis in world coordinates
  const double layer = grid_.layer;
  // Rays start this far behind the face: deeper than any soft-contact sinking, so never inside
  // the touching body (a ray from inside a geom would report its far side).
  const double back = std::max(5e-3, 4 * layer);
  const double hx = 0.5 * grid_.cols * grid_.pitch, hy = 0.5 * grid_.rows * grid_.pitch;

  // The body's collision geoms whose bounding sphere reaches the slab over the grid: a rough
  // object's hundreds of bumps shrink to the few under the pad. Each keeps its bounding circle in
  // the pad plane, so a ray only tries the geoms it can hit.
  struct Near {
    int geom;
    double x, y, r2;  // pad-frame centre and squared bounding radius (infinite: planes, hfields)
  };
  std::vector<Near> near;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != body || (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0)) continue;
    if (std::find(geoms_.begin(), geoms_.end(), g) != geoms_.end()) continue;
    const int type = m->geom_type[g];
    if (type == mjGEOM_PLANE || type == mjGEOM_HFIELD) {
      near.push_back({g, 0.0, 0.0, std::numeric_limits<double>::infinity()});
      continue;
    }
    double c[3];
    for (int j = 0; j < 3; ++j) {
      c[j] = 0.0;
      for (int k = 0; k < 3; ++k) c[j] += R[3 * k + j] * (d->geom_xpos[3 * g + k] - o[k]);  // R^T (p - o)
    }
    const double rb = m->geom_rbound[g];
    if (std::abs(c[0]) > hx + rb || std::abs(c[1]) > hy + rb || c[2] < -back - rb || c[2] > layer + rb) continue;
    near.push_back({g, c[0], c[1], rb * rb});
  }
  if (near.empty()) return out;

  // Sub-sample offsets over a taxel's square, pitch wide.
  const int s = grid_.samples;
  std::vector<double> offs(static_cast<size_t>(s));
  for (int i = 0; i < s; ++i) offs[static_cast<size_t>(i)] = ((i + 0.5) / s - 0.5) * grid_.pitch;
  for (int t = 0; t < n; ++t) {
    const auto xy = grid_.position(t);
    double sum = 0.0;
    for (double oy : offs)
      for (double ox : offs) {
        const double px = xy[0] + ox, py = xy[1] + oy;
        mjtNum start[3];
        for (int k = 0; k < 3; ++k) start[k] = o[k] + R[3 * k] * px + R[3 * k + 1] * py - normal[k] * back;
        double hit = std::numeric_limits<double>::infinity();
        for (const Near& g : near) {
          if ((px - g.x) * (px - g.x) + (py - g.y) * (py - g.y) > g.r2) continue;  // the ray misses its bound
          const double dist = ray_to_geom(m, d, g.geom, start, normal);
          if (dist >= 0.0) hit = std::min(hit, dist);
        }
        if (std::isfinite(hit)) sum += std::max(0.0, layer - (hit - back));
      }
    out[static_cast<size_t>(t)] = sum / (s * s);
  }
  return out;
}

}  // namespace vtla::sim
