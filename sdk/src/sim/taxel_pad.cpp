// Taxel sensing from MuJoCo contacts. For each active contact touching the pad, mj_contactForce
// gives the force in the contact frame (normal first, pointing from geom1 to geom2, positive =
// pushing the geoms apart): that is the force on geom2, and its negative the force on geom1. It is
// turned to world coordinates with the contact frame, then into the pad frame, and distributed over
// the taxels by the grid's pressure model (skin_penetration.cpp for Geometry). Reported: the force
// the other object exerts on the pad, fz = compression.
#include <algorithm>
#include <cmath>

#include "sim/scene_impl.hpp"
#include "vtla/core/error.hpp"

namespace vtla::sim {

TaxelPad TaxelPad::on_geom(const Scene& scene, const std::string& geom, const TaxelGrid& grid) {
  grid.validate("pad '" + geom + "'");
  const mjModel* m = scene.model();
  TaxelPad pad;
  pad.name_ = geom;
  pad.grid_ = grid;
  pad.frame_geom_ = scene.geom(geom);
  pad.geoms_ = {pad.frame_geom_};
  // A box senses on its +z face: the frame sits there, so contact points have z ~ 0.
  if (m->geom_type[pad.frame_geom_] == mjGEOM_BOX) pad.face_offset_ = m->geom_size[3 * pad.frame_geom_ + 2];
  return pad;
}

TaxelPad TaxelPad::on_body(const Scene& scene, const std::string& body, const TaxelGrid& grid) {
  grid.validate("pad '" + body + "'");
  const mjModel* m = scene.model();
  TaxelPad pad;
  pad.name_ = body;
  pad.grid_ = grid;
  pad.frame_body_ = scene.body(body);
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == pad.frame_body_) pad.geoms_.push_back(g);
  if (pad.geoms_.empty())
    throw Error(scene.source(), "pad body '" + body + "' has no geoms to sense contacts with"
                                " (was it fused into its parent? URDF needs <compiler fusestatic=\"false\"/>)");
  return pad;
}

Vec3 TaxelPad::origin(const Scene& scene) const {
  const mjData* d = scene.data();
  if (frame_body_ >= 0) return scene.body_pos(frame_body_);
  Vec3 p = scene.geom_pos(frame_geom_);
  const mjtNum* R = d->geom_xmat + 9 * frame_geom_;
  for (int i = 0; i < 3; ++i) p[i] += face_offset_ * R[3 * i + 2];  // along the geom's z axis
  return p;
}

Mat3 TaxelPad::rotation(const Scene& scene) const {
  return frame_body_ >= 0 ? scene.body_xmat(frame_body_) : scene.geom_xmat(frame_geom_);
}

std::vector<PadContact> TaxelPad::contacts(const Scene& scene) const {
  const mjModel* m = scene.model();
  const mjData* d = scene.data();
  const Vec3 o = origin(scene);
  const Mat3 R = rotation(scene);
  auto mine = [&](int g) { return std::find(geoms_.begin(), geoms_.end(), g) != geoms_.end(); };
  std::vector<PadContact> out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    bool g1 = mine(c.geom1), g2 = mine(c.geom2);
    if (g1 == g2) continue;                          // not the pad's, or pad against itself
    if (c.exclude != 0 || c.efc_address < 0) continue;  // in the margin gap: no force
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    // Contact frame rows are its axes in world coordinates.
    double fw[3];
    for (int k = 0; k < 3; ++k) fw[k] = f[0] * c.frame[k] + f[1] * c.frame[3 + k] + f[2] * c.frame[6 + k];
    const double s = g2 ? 1.0 : -1.0;  // force on geom2 as computed; on geom1 the reaction
    double fl[3], pl[3];
    for (int j = 0; j < 3; ++j) {
      fl[j] = 0.0;
      pl[j] = 0.0;
      for (int k = 0; k < 3; ++k) {
        fl[j] += R[3 * k + j] * s * fw[k];        // R^T f
        pl[j] += R[3 * k + j] * (c.pos[k] - o[k]);  // R^T (p - o)
      }
    }
    PadContact pc;
    pc.x = pl[0];
    pc.y = pl[1];
    pc.z = pl[2];
    pc.force = {fl[0], fl[1], -fl[2]};  // pushing the pad along -z (into it) is positive
    pc.other_geom = g1 ? c.geom2 : c.geom1;
    out.push_back(pc);
  }
  return out;
}

std::vector<tactile::Force3> TaxelPad::forces(const Scene& scene) const {
  std::vector<tactile::Force3> taxels(grid_.taxels());
  const std::vector<PadContact> all = contacts(scene);
  if (grid_.model == PressureModel::ContactPoints) {
    for (const auto& c : all) spread_force(grid_, c.x, c.y, c.force, taxels);
    return taxels;
  }
  // Geometry: each touching body's total force (normal and shear), laid out over the taxels in
  // proportion to its skin penetration (an elastic foundation with one stiffness per pad, which
  // the scaling to the reported force cancels).
  const mjModel* m = scene.model();
  std::vector<int> bodies;
  for (const auto& c : all) {
    const int b = m->geom_bodyid[c.other_geom];
    if (std::find(bodies.begin(), bodies.end(), b) == bodies.end()) bodies.push_back(b);
  }
  for (int b : bodies) {
    tactile::Force3 total;
    for (const auto& c : all) {
      if (m->geom_bodyid[c.other_geom] != b) continue;
      total.fx += c.force.fx;
      total.fy += c.force.fy;
      total.fz += c.force.fz;
    }
    if (!std::isfinite(total.fx) || !std::isfinite(total.fy) || !std::isfinite(total.fz))
      throw Error(scene.source(), "pad '" + name_ + "': non-finite contact force (a diverged simulation?)");
    const std::vector<double> depth = skin_penetration(scene, b);
    double sum = 0.0;
    for (double v : depth) sum += v;
    if (!(sum > 0.0) || !std::isfinite(sum)) {  // touching only the rim: the reported points
      for (const auto& c : all)
        if (m->geom_bodyid[c.other_geom] == b) spread_force(grid_, c.x, c.y, c.force, taxels);
      continue;
    }
    for (size_t t = 0; t < taxels.size(); ++t) {
      const double k = depth[t] / sum;
      taxels[t].fx += k * total.fx;
      taxels[t].fy += k * total.fy;
      taxels[t].fz += k * total.fz;
    }
  }
  return taxels;
}

tactile::Force3 TaxelPad::total(const Scene& scene) const {
  tactile::Force3 t;
  for (const auto& c : contacts(scene)) {
    t.fx += c.force.fx;
    t.fy += c.force.fy;
    t.fz += c.force.fz;
  }
  return t;
}

}  // namespace vtla::sim
