// Drawing a corpus image's scene: objects (shape, colour, material, size, place), the surface, the
// lights and the camera, from the image's own seed; the pinhole projection and the spatial
// relations captions may use. Plain geometry, no MuJoCo: the studio (vl_studio.cpp) poses and
// renders what is drawn here.
#include <algorithm>
#include <cmath>
#include <random>

#include "synth/vl_tables.hpp"
#include "vtla/core/error.hpp"
#include "vtla/synth/objtac.hpp"
#include "vtla/synth/vl_corpus.hpp"

namespace vtla::synth {

using namespace vl;

namespace {

constexpr double kDeg = M_PI / 180.0;

sim::Vec3 sub(const sim::Vec3& a, const sim::Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const sim::Vec3& a, const sim::Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
sim::Vec3 cross(const sim::Vec3& a, const sim::Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
sim::Vec3 unit(const sim::Vec3& v) {
  const double n = std::sqrt(dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

// Size classes by the largest extent (m): small, medium, large.
const double kSizeRange[3][2] = {{0.035, 0.05}, {0.06, 0.085}, {0.10, 0.14}};

int pick_material(std::mt19937_64& r) {
  const double w[kMaterialCount] = {0.22, 0.20, 0.16, 0.14, 0.14, 0.14};
  double u = uniform(r), acc = 0.0;
  for (int i = 0; i < kMaterialCount; ++i)
    if (u < (acc += w[i])) return i;
  return kMaterialCount - 1;
}

// Three factors, one of them 1, the others in [lo, hi], in a random order.
sim::Vec3 aspect(std::mt19937_64& r, double lo, double hi) {
  sim::Vec3 f{1.0, uniform(r, lo, hi), uniform(r, lo, hi)};
  const int first = below(r, 3);
  std::swap(f[0], f[static_cast<size_t>(first)]);
  if (below(r, 2)) std::swap(f[1], f[2]);
  return f;
}

// Shape dimensions: MuJoCo's size for primitives or the mesh scale, and the resting extents.
void draw_dimensions(VlObject& o, std::mt19937_64& r) {
  const double c = uniform(r, kSizeRange[o.size][0], kSizeRange[o.size][1]);
  double hx = 0, hy = 0;  // half extents on the surface (object frame, before yaw)
  switch (o.shape) {
    case kBox: {
      o.cube = uniform(r) < 0.4;
      const sim::Vec3 f = o.cube ? sim::Vec3{1, 1, 1} : aspect(r, 0.45, 0.9);
      o.geom_size = {c / 2 * f[0], c / 2 * f[1], c / 2 * f[2]};
      hx = o.geom_size[0], hy = o.geom_size[1], o.height = 2 * o.geom_size[2];
      break;
    }
    case kSphere:
      o.geom_size = {c / 2, 0, 0};
      hx = hy = c / 2, o.height = c;
      break;
    case kCylinder: {
      double rad, half;
      if (uniform(r) < 0.5) rad = c / 2 * uniform(r, 0.4, 0.8), half = c / 2;  // tall
      else rad = c / 2, half = c / 2 * uniform(r, 0.35, 0.8);                  // wide
      o.geom_size = {rad, half, 0};
      o.lying = uniform(r) < 0.35;
      if (o.lying) hx = rad, hy = half, o.height = 2 * rad;
      else hx = hy = rad, o.height = 2 * half;
      break;
    }
    case kCapsule: {
      const double rad = c * uniform(r, 0.15, 0.3), half = c / 2 - rad;
      o.geom_size = {rad, half, 0};
      o.lying = uniform(r) < 0.4;
      if (o.lying) hx = rad, hy = half + rad, o.height = 2 * rad;
      else hx = hy = rad, o.height = c;
      break;
    }
    case kEllipsoid: {
      const sim::Vec3 f = aspect(r, 0.4, 0.85);
      o.geom_size = {c / 2 * f[0], c / 2 * f[1], c / 2 * f[2]};
      hx = o.geom_size[0], hy = o.geom_size[1], o.height = 2 * o.geom_size[2];
      break;
    }
    default: {  // meshes: two scales per size class
      o.mesh_scale = 2 * o.size + below(r, 2);
      const double s = vl_mesh_scales()[static_cast<size_t>(o.mesh_scale)];
      const sim::Vec3 e = unit_extent(o.shape);
      hx = e[0] * s / 2, hy = e[1] * s / 2, o.height = e[2] * s;
      break;
    }
  }
  o.footprint = std::hypot(hx, hy);
  o.radius = std::sqrt(hx * hx + hy * hy + o.height * o.height / 4);
}

}  // namespace

double VlLighting::brightness() const {
  return (key_rgb[0] + key_rgb[1] + key_rgb[2]) / 3 + fill + headlight + ambient;
}

const std::vector<double>& vl_mesh_scales() {
  static const std::vector<double> k = {0.038, 0.048, 0.064, 0.08, 0.105, 0.13};
  return k;
}

uint64_t vl_image_seed(uint64_t seed, int64_t index) { return derive_seed(seed, static_cast<uint64_t>(index) + 1, 1); }

bool vl_held_out(uint64_t seed, int64_t index, double fraction) {
  const uint64_t z = derive_seed(seed, static_cast<uint64_t>(index) + 1, 2);
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0) < fraction;
}

VlScene sample_vl_objects(uint64_t image_seed) {
  std::mt19937_64 r(derive_seed(image_seed, 1));
  VlScene s;
  const double u = uniform(r);
  const int count = u < 0.25 ? 1 : u < 0.55 ? 2 : u < 0.8 ? 3 : 4;
  const double region = 0.03 + 0.035 * count;  // half side of the square the objects stand in (m)
  for (int k = 0; k < count; ++k) {
    VlObject o;
    o.shape = below(r, kShapeCount);
    o.colour = below(r, static_cast<int>(colours().size()));
    o.material = pick_material(r);
    o.size = below(r, 3);
    draw_dimensions(o, r);
    o.yaw = uniform(r, 0.0, 2 * M_PI);
    const std::array<double, 3>& base = colours()[static_cast<size_t>(o.colour)].rgb;
    for (int i = 0; i < 3; ++i) o.rgb[static_cast<size_t>(i)] = std::min(1.0, std::max(0.0, base[static_cast<size_t>(i)] + uniform(r, -0.04, 0.04)));
    // A place on the surface clear of the others (40 tries; an object that finds none is left out).
    bool placed = false;
    for (int t = 0; t < 40 && !placed; ++t) {
      o.x = count == 1 ? uniform(r, -0.03, 0.03) : uniform(r, -region, region);
      o.y = count == 1 ? uniform(r, -0.03, 0.03) : uniform(r, -region, region);
      placed = true;
      for (const VlObject& p : s.objects)
        if (std::hypot(o.x - p.x, o.y - p.y) < o.footprint + p.footprint + 0.01) placed = false;
    }
    if (placed) s.objects.push_back(o);
  }
  // The surface: any whose colour no object shares.
  std::vector<int> ok;
  for (int i = 0; i < static_cast<int>(surfaces().size()); ++i) {
    bool clash = false;
    for (const VlObject& o : s.objects) clash = clash || o.colour == surfaces()[static_cast<size_t>(i)].clash;
    if (!clash) ok.push_back(i);
  }
  s.surface = ok[static_cast<size_t>(below(r, static_cast<int>(ok.size())))];
  // Lights: a key light from a random direction (warm, cool or neutral; shadows in half the
  // images), a fill light from the other side, and MuJoCo's headlight.
  VlLighting& L = s.light;
  const double ka = uniform(r, 0, 2 * M_PI), ke = uniform(r, 30, 80) * kDeg;
  L.key_dir = {-std::cos(ke) * std::cos(ka), -std::cos(ke) * std::sin(ka), -std::sin(ke)};
  const double intensity = uniform(r, 0.35, 0.85);
  const double t = uniform(r);
  L.tint = t < 0.6 ? 0 : t < 0.8 ? 1 : 2;
  const std::array<double, 3> tint = L.tint == 0 ? std::array<double, 3>{1, 1, 1}
                                     : L.tint == 1 ? std::array<double, 3>{1.0, 0.8, 0.55}
                                                   : std::array<double, 3>{0.65, 0.8, 1.0};
  for (int i = 0; i < 3; ++i) L.key_rgb[static_cast<size_t>(i)] = intensity * tint[static_cast<size_t>(i)];
  L.key_shadow = uniform(r) < 0.5;
  const double fa = ka + M_PI + uniform(r, -0.6, 0.6), fe = uniform(r, 20, 60) * kDeg;
  L.fill_dir = {-std::cos(fe) * std::cos(fa), -std::cos(fe) * std::sin(fa), -std::sin(fe)};
  L.fill = uniform(r, 0.05, 0.3);
  L.headlight = uniform(r, 0.1, 0.35);
  L.ambient = uniform(r, 0.04, 0.18);
  return s;
}

VlCamera sample_vl_camera(const VlScene& scene, uint64_t image_seed, int attempt) {
  if (scene.objects.empty()) throw Error("vl-corpus", "a camera needs at least one object to look at");
  std::mt19937_64 r(derive_seed(image_seed, 2, static_cast<uint64_t>(attempt)));
  sim::Vec3 mid{0, 0, 0};
  for (const VlObject& o : scene.objects) {
    const sim::Vec3 c = o.centre();
    for (int i = 0; i < 3; ++i) mid[static_cast<size_t>(i)] += c[static_cast<size_t>(i)] / static_cast<double>(scene.objects.size());
  }
  VlCamera cam;
  cam.target = {mid[0] + uniform(r, -0.02, 0.02), mid[1] + uniform(r, -0.02, 0.02), mid[2] * uniform(r, 0.5, 1.0)};
  cam.fovy_deg = uniform(r, 38, 55);
  cam.elevation_deg = uniform(r, 20, 75);
  const double az = uniform(r, 0, 2 * M_PI), el = cam.elevation_deg * kDeg;
  double spread = 0.0;  // the sphere about the target that holds every object
  for (const VlObject& o : scene.objects) {
    const sim::Vec3 d = sub(o.centre(), cam.target);
    spread = std::max(spread, std::sqrt(dot(d, d)) + o.radius);
  }
  const double fit = spread / std::sin(0.5 * cam.fovy_deg * kDeg);
  const double dist = std::max(uniform(r, 0.28, 0.42), fit * uniform(r, 1.05, 1.35));
  cam.eye = {cam.target[0] + dist * std::cos(el) * std::cos(az), cam.target[1] + dist * std::cos(el) * std::sin(az),
             cam.target[2] + dist * std::sin(el)};
  return cam;
}

VlView vl_project(const VlCamera& camera, const sim::Vec3& p) {
  // The camera's axes as SceneBuilder::camera and the studio write them: forward f, right x = f x up,
  // up y = x x f; the picture spans depth * tan(fovy / 2) either side of the centre, both ways.
  const sim::Vec3 f = unit(sub(camera.target, camera.eye));
  const sim::Vec3 up = std::abs(f[2]) > 0.999 ? sim::Vec3{0, 1, 0} : sim::Vec3{0, 0, 1};
  const sim::Vec3 x = unit(cross(f, up));
  const sim::Vec3 y = cross(x, f);
  const sim::Vec3 d = sub(p, camera.eye);
  VlView v;
  v.depth = dot(d, f);
  const double t = std::tan(0.5 * camera.fovy_deg * kDeg);
  if (v.depth <= 1e-9) {
    v.u = v.v = -1.0;
    return v;
  }
  v.u = 0.5 + 0.5 * dot(d, x) / (v.depth * t);
  v.v = 0.5 - 0.5 * dot(d, y) / (v.depth * t);
  return v;
}

const char* vl_relation_words(VlRelation relation) {
  switch (relation) {
    case VlRelation::LeftOf: return "left of";
    case VlRelation::RightOf: return "right of";
    case VlRelation::InFrontOf: return "in front of";
    case VlRelation::Behind: return "behind";
  }
  return "?";
}

bool vl_relation_holds(VlRelation relation, const VlView& a, const VlView& b) {
  const double du = std::max(0.05, 0.25 * (a.radius + b.radius));
  const double dd = std::max(0.03, 0.5 * (a.size + b.size));
  switch (relation) {
    case VlRelation::LeftOf: return a.u < b.u - du;
    case VlRelation::RightOf: return a.u > b.u + du;
    case VlRelation::InFrontOf: return a.depth < b.depth - dd;
    case VlRelation::Behind: return a.depth > b.depth + dd;
  }
  return false;
}

bool vl_visible(const VlView& v) {
  return v.depth > 0 && v.u >= 0.05 && v.u <= 0.95 && v.v >= 0.05 && v.v <= 0.95 && v.radius >= 0.04 && v.visible >= 0.35;
}

}  // namespace vtla::synth
