// The corpus' procedural meshes: cone, square pyramid, hexagonal prism, triangular prism (lying on
// a side face) and torus, each at unit size (largest extent 1, standing on z = 0, centred in x-y).
// The project ships no object meshes, so these add shapes MuJoCo's primitives do not have.
#include <cmath>

#include "synth/vl_tables.hpp"
#include "vtla/core/error.hpp"

namespace vtla::synth::vl {

namespace {

struct Builder {
  sim::MeshData m;
  int vertex(double x, double y, double z) {
    m.vertices.push_back({x, y, z});
    return static_cast<int>(m.vertices.size()) - 1;
  }
  void tri(int a, int b, int c) { m.faces.push_back({a, b, c}); }
  // A flat convex polygon with its own vertices, given counter-clockwise seen from outside.
  void polygon(const std::vector<sim::Vec3>& p) {
    std::vector<int> id;
    for (const sim::Vec3& v : p) id.push_back(vertex(v[0], v[1], v[2]));
    for (size_t i = 1; i + 1 < id.size(); ++i) tri(id[0], id[i], id[i + 1]);
  }
};

sim::MeshData cone() {
  Builder b;
  const int n = 32;
  const double r = 0.4, h = 1.0;
  std::vector<int> ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    ring.push_back(b.vertex(r * std::cos(a), r * std::sin(a), 0.0));
  }
  for (int i = 0; i < n; ++i) {  // the side: shared ring vertices (smooth), one apex per segment
    const int apex = b.vertex(0, 0, h);
    b.tri(ring[i], ring[(i + 1) % n], apex);
  }
  std::vector<sim::Vec3> base;
  for (int i = n - 1; i >= 0; --i) {
    const double a = 2 * M_PI * i / n;
    base.push_back({r * std::cos(a), r * std::sin(a), 0.0});
  }
  b.polygon(base);
  return b.m;
}

sim::MeshData pyramid() {
  Builder b;
  const double s = 0.5, h = 0.85;
  const sim::Vec3 c[4] = {{-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0}};
  const sim::Vec3 apex{0, 0, h};
  for (int i = 0; i < 4; ++i) b.polygon({c[i], c[(i + 1) % 4], apex});
  b.polygon({c[3], c[2], c[1], c[0]});
  return b.m;
}

sim::MeshData hex_prism() {
  Builder b;
  const double r = 0.5, h = 0.6;
  std::vector<sim::Vec3> bottom, top;
  for (int i = 0; i < 6; ++i) {
    const double a = M_PI / 3 * i;
    bottom.push_back({r * std::cos(a), r * std::sin(a), 0.0});
    top.push_back({r * std::cos(a), r * std::sin(a), h});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    b.polygon({bottom[i], bottom[j], top[j], top[i]});
  }
  b.polygon(top);
  b.polygon(std::vector<sim::Vec3>(bottom.rbegin(), bottom.rend()));
  return b.m;
}

sim::MeshData tri_prism() {
  Builder b;
  const double l = 0.5, w = 0.275, h = 0.55 * std::sqrt(3.0) / 2;
  const sim::Vec3 f[3] = {{-l, -w, 0}, {-l, w, 0}, {-l, 0, h}};  // the x = -l end
  const sim::Vec3 k[3] = {{l, -w, 0}, {l, w, 0}, {l, 0, h}};
  b.polygon({f[0], f[2], f[1]});
  b.polygon({k[0], k[1], k[2]});
  b.polygon({f[0], f[1], k[1], k[0]});  // bottom
  b.polygon({f[1], f[2], k[2], k[1]});  // +y slope
  b.polygon({f[2], f[0], k[0], k[2]});  // -y slope
  return b.m;
}

sim::MeshData torus() {
  Builder b;
  const int nu = 36, nv = 14;
  const double R = 0.35, r = 0.15;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      b.vertex((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r + r * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      b.tri(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      b.tri(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return b.m;
}

}  // namespace

sim::MeshData unit_mesh(int shape) {
  sim::MeshData m;
  switch (shape) {
    case kCone: m = cone(); break;
    case kPyramid: m = pyramid(); break;
    case kHexPrism: m = hex_prism(); break;
    case kTriPrism: m = tri_prism(); break;
    case kTorus: m = torus(); break;
    default: throw Error("vl-corpus", "shape " + std::to_string(shape) + " has no mesh");
  }
  m.source = "vl-corpus " + shapes()[static_cast<size_t>(shape)].names[0] + " mesh";
  sim::update_aabb(m);
  const double floor = m.aabb_min[2];  // stand exactly on z = 0 (the torus' tessellation does not reach its bottom)
  for (sim::Vec3& v : m.vertices) v[2] -= floor;
  sim::update_aabb(m);
  return m;
}

sim::Vec3 unit_extent(int shape) {
  static const std::vector<sim::Vec3> k = [] {
    std::vector<sim::Vec3> e(kShapeCount, sim::Vec3{0, 0, 0});
    for (int s = kFirstMesh; s < kShapeCount; ++s) {
      const sim::MeshData m = unit_mesh(s);
      for (int i = 0; i < 3; ++i) e[static_cast<size_t>(s)][static_cast<size_t>(i)] = m.aabb_max[static_cast<size_t>(i)] - m.aabb_min[static_cast<size_t>(i)];
    }
    return e;
  }();
  if (shape < kFirstMesh || shape >= kShapeCount) throw Error("vl-corpus", "shape " + std::to_string(shape) + " has no mesh");
  return k[static_cast<size_t>(shape)];
}

}  // namespace vtla::synth::vl
