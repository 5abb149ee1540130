// The corpus' slot scene (VlStudio): compiled once, posed per image by writing MuJoCo's model
// fields. Four object slots hold every shape — the five primitives (resized per image) and each
// mesh shape at every scale of vl_mesh_scales() — in geom group 3 (not drawn, not hit by rays)
// until an image shows one of them in group 0. Materials: matte and shiny (coloured by the geom's
// rgba), and per palette colour a brushed-metal, a striped, a checkered and a dotted texture
// (pixels written into the model's texture buffer before the renderers upload it). Six surfaces,
// a key light (its shadow toggled per image), a fill light, MuJoCo's headlight and one camera.
// Nothing collides: the scene is drawn, never stepped.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "synth/vl_tables.hpp"
#include "vtla/core/error.hpp"
#include "vtla/synth/vl_corpus.hpp"

namespace vtla::synth {

using namespace vl;

namespace {

constexpr int kTex = 64;        // object textures, kTex x kTex
constexpr int kFloorTex = 128;  // surface textures
constexpr double kFloorHalf = 20.0;

std::string rgb_text(const std::array<double, 3>& c) {
  return std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]);
}

// Pixel painters: (row, col) -> RGB in [0, 1].
using Rgb = std::array<double, 3>;

void paint(mjModel* m, int tex, const std::function<Rgb(int, int)>& f) {
  const int w = m->tex_width[tex], h = m->tex_height[tex];
  mjtByte* p = m->tex_rgb + m->tex_adr[tex];
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const Rgb v = f(r, c);
      for (int k = 0; k < 3; ++k)
        p[3 * (r * w + c) + k] = static_cast<mjtByte>(std::lround(255.0 * std::min(1.0, std::max(0.0, v[static_cast<size_t>(k)]))));
    }
}

Rgb scale(const Rgb& c, double s) { return {c[0] * s, c[1] * s, c[2] * s}; }

}  // namespace

struct VlStudio::Impl {
  std::unique_ptr<sim::Scene> scene;
  std::map<int, std::unique_ptr<sim::Renderer>> renderers;
  int prim[kSlots][5] = {};                                   // geom ids per slot and primitive shape
  std::vector<int> mesh[kSlots][kMeshShapes];                  // geom ids per slot, mesh shape, scale
  int slot_body[kSlots] = {};
  int mat_matte = -1, mat_shiny = -1;
  std::vector<int> mat_pattern[kMaterialCount];               // metal/striped/checkered/dotted per colour
  std::vector<int> mat_surface;
  int floor = -1, key = -1, fill = -1, camera = -1;
  std::vector<int> slot_geoms[kSlots];

  int geom_of(int slot, const VlObject& o) const {
    if (o.shape < kFirstMesh) return prim[slot][o.shape];
    return mesh[slot][o.shape - kFirstMesh].at(static_cast<size_t>(o.mesh_scale));
  }
};

VlStudio::VlStudio(const std::vector<int>& sizes) : impl_(std::make_unique<Impl>()) {
  if (sizes.empty()) throw Error("vl-corpus", "no image sizes to render");
  int max_size = 0;
  for (int s : sizes) {
    if (s < 8 || s > 2048) throw Error("vl-corpus", "image size " + std::to_string(s) + " out of range 8..2048");
    max_size = std::max(max_size, s);
  }
  Impl& I = *impl_;
  sim::SceneBuilder b("vl_studio");
  b.offscreen(max_size, max_size).size(50, 10, 10000);
  std::string assets = "<texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.62 0.72 0.86\" rgb2=\"0.96 0.96 0.96\" width=\"64\" height=\"64\"/>";
  assets += "<material name=\"matte\" rgba=\"1 1 1 1\" specular=\"0.02\" shininess=\"0.05\"/>";
  assets += "<material name=\"shiny\" rgba=\"1 1 1 1\" specular=\"0.9\" shininess=\"0.95\"/>";
  const char* const kPattern[kMaterialCount] = {"", "", "metal", "striped", "checkered", "dotted"};
  for (int mat = kMetal; mat < kMaterialCount; ++mat)
    for (size_t c = 0; c < colours().size(); ++c) {
      const std::string n = std::string(kPattern[mat]) + "_" + std::to_string(c);
      assets += "<texture name=\"" + n + "\" type=\"2d\" builtin=\"flat\" rgb1=\"1 1 1\" width=\"" + std::to_string(kTex) +
                "\" height=\"" + std::to_string(kTex) + "\"/>";
      const std::string look = mat == kMetal ? "specular=\"1\" shininess=\"0.6\" reflectance=\"0.3\"" : "specular=\"0.25\" shininess=\"0.3\"";
      assets += "<material name=\"" + n + "\" texture=\"" + n + "\" texrepeat=\"1 1\" rgba=\"1 1 1 1\" " + look + "/>";
    }
  for (size_t s = 0; s < surfaces().size(); ++s) {
    const std::string n = "surface_" + std::to_string(s);
    assets += "<texture name=\"" + n + "\" type=\"2d\" builtin=\"flat\" rgb1=\"1 1 1\" width=\"" + std::to_string(kFloorTex) +
              "\" height=\"" + std::to_string(kFloorTex) + "\"/>";
    const std::string look = s == 2 ? "specular=\"0.3\" shininess=\"0.4\"" : "specular=\"0.1\" shininess=\"0.1\"";
    assets += "<material name=\"" + n + "\" texture=\"" + n + "\" texuniform=\"true\" texrepeat=\"4 4\" rgba=\"1 1 1 1\" " + look + "/>";
  }
  b.raw("asset", assets);
  for (int ms = 0; ms < kMeshShapes; ++ms) {
    const sim::MeshData unit = unit_mesh(kFirstMesh + ms);
    for (size_t k = 0; k < vl_mesh_scales().size(); ++k) {
      sim::MeshData scaled = unit;
      for (sim::Vec3& v : scaled.vertices)
        for (double& x : v) x *= vl_mesh_scales()[k];
      sim::update_aabb(scaled);
      b.mesh("mesh_" + std::to_string(ms) + "_" + std::to_string(k), scaled);
    }
  }
  b.raw("worldbody", "<geom name=\"floor\" type=\"plane\" size=\"" + std::to_string(kFloorHalf) + " " + std::to_string(kFloorHalf) +
                         " 4\" material=\"surface_0\" contype=\"0\" conaffinity=\"0\"/>");
  b.light("key", {0, 0, 2}, {0.3, 0.3, -1}, 0.6, true).light("fill", {0, 0, 2}, {-0.3, -0.3, -1}, 0.2, false);
  b.camera("view", {0, -0.6, 0.4}, {0, 0, 0}, 45.0);
  static const char* const kPrim[5] = {"box", "sphere", "cylinder", "capsule", "ellipsoid"};
  for (int k = 0; k < kSlots; ++k) {
    sim::BodySpec body;
    body.name = "slot_" + std::to_string(k);
    body.pos = {0.5 * k, 5.0, 0.0};
    for (int p = 0; p < 5; ++p) {
      sim::GeomSpec g;
      g.name = "s" + std::to_string(k) + "_" + kPrim[p];
      g.type = kPrim[p];
      g.size = {0.02, 0.02, 0.02};
      g.material = "matte";
      g.rgba = {1, 1, 1, 1};
      g.contype = g.conaffinity = 0;
      g.group = 3;
      body.geoms.push_back(g);
    }
    for (int ms = 0; ms < kMeshShapes; ++ms)
      for (size_t sc = 0; sc < vl_mesh_scales().size(); ++sc) {
        sim::GeomSpec g;
        g.name = "s" + std::to_string(k) + "_mesh_" + std::to_string(ms) + "_" + std::to_string(sc);
        g.type = "mesh";
        g.mesh = "mesh_" + std::to_string(ms) + "_" + std::to_string(sc);
        g.material = "matte";
        g.contype = g.conaffinity = 0;
        g.group = 3;
        body.geoms.push_back(g);
      }
    b.body(body);
  }
  I.scene = std::make_unique<sim::Scene>(b.build());
  sim::Scene& sc = *I.scene;
  mjModel* m = sc.model();

  // Ids.
  for (int k = 0; k < kSlots; ++k) {
    I.slot_body[k] = sc.body("slot_" + std::to_string(k));
    for (int p = 0; p < 5; ++p) I.prim[k][p] = sc.geom("s" + std::to_string(k) + "_" + kPrim[p]);
    for (int ms = 0; ms < kMeshShapes; ++ms)
      for (size_t s = 0; s < vl_mesh_scales().size(); ++s)
        I.mesh[k][ms].push_back(sc.geom("s" + std::to_string(k) + "_mesh_" + std::to_string(ms) + "_" + std::to_string(s)));
    for (int p = 0; p < 5; ++p) I.slot_geoms[k].push_back(I.prim[k][p]);
    for (int ms = 0; ms < kMeshShapes; ++ms) I.slot_geoms[k].insert(I.slot_geoms[k].end(), I.mesh[k][ms].begin(), I.mesh[k][ms].end());
  }
  I.floor = sc.geom("floor");
  I.camera = sc.camera("view");
  I.key = mj_name2id(m, mjOBJ_LIGHT, "key");
  I.fill = mj_name2id(m, mjOBJ_LIGHT, "fill");
  I.mat_matte = mj_name2id(m, mjOBJ_MATERIAL, "matte");
  I.mat_shiny = mj_name2id(m, mjOBJ_MATERIAL, "shiny");
  for (int mat = kMetal; mat < kMaterialCount; ++mat)
    for (size_t c = 0; c < colours().size(); ++c)
      I.mat_pattern[mat].push_back(mj_name2id(m, mjOBJ_MATERIAL, (std::string(kPattern[mat]) + "_" + std::to_string(c)).c_str()));
  for (size_t s = 0; s < surfaces().size(); ++s) I.mat_surface.push_back(mj_name2id(m, mjOBJ_MATERIAL, ("surface_" + std::to_string(s)).c_str()));

  // Texture pixels (before any renderer uploads them). Object patterns have 4 periods across the
  // texture, which MuJoCo stretches over each object.
  std::mt19937_64 noise(0x564c);  // fixed: textures are part of the studio, the same for every image
  auto texid = [&](int mat) { return m->mat_texid[mat]; };
  for (size_t c = 0; c < colours().size(); ++c) {
    const Rgb col = colours()[c].rgb, other = colours()[static_cast<size_t>(colours()[c].partner)].rgb;
    std::vector<double> streak(kTex);
    for (double& s : streak) s = uniform(noise, 0.78, 1.0);
    paint(m, texid(I.mat_pattern[kMetal][c]), [&](int r, int) { return scale(col, 0.6 * streak[static_cast<size_t>(r)] + 0.4); });
    paint(m, texid(I.mat_pattern[kStriped][c]), [&](int, int cc) { return (cc / 8) % 2 ? other : col; });
    paint(m, texid(I.mat_pattern[kCheckered][c]), [&](int r, int cc) { return ((r / 8) + (cc / 8)) % 2 ? other : col; });
    paint(m, texid(I.mat_pattern[kDotted][c]), [&](int r, int cc) {
      const int rr = r % 16, shift = (r / 16) % 2 ? 8 : 0, c2 = (cc + shift) % 16;
      return (rr - 8) * (rr - 8) + (c2 - 8) * (c2 - 8) <= 12 ? other : col;
    });
  }
  {
    const int T = kFloorTex;
    std::vector<double> grain(T), plank(4);
    for (double& g : grain) g = uniform(noise, 0.85, 1.05);
    for (double& p : plank) p = uniform(noise, 0.85, 1.1);
    std::vector<double> speck(static_cast<size_t>(T * T));
    for (double& s : speck) s = uniform(noise, -1.0, 1.0);
    auto sp = [&](int r, int c) { return speck[static_cast<size_t>(r * T + c)]; };
    // grey checkered floor, wooden table, white table, dark floor, blue tiled floor, beige carpet
    paint(m, texid(I.mat_surface[0]), [&](int r, int c) { const double g = ((r / 32) + (c / 32)) % 2 ? 0.62 : 0.46; return Rgb{g, g, g}; });
    paint(m, texid(I.mat_surface[1]), [&](int r, int c) {
      const double f = plank[static_cast<size_t>(r / 32)] * grain[static_cast<size_t>((c + 17 * (r / 32)) % T)] *
                       (0.93 + 0.07 * std::sin(0.35 * r + 2.0 * std::sin(0.05 * c)));
      return (r % 32 == 0) ? Rgb{0.25, 0.15, 0.07} : scale({0.62, 0.4, 0.2}, f);
    });
    paint(m, texid(I.mat_surface[2]), [&](int r, int c) { const double g = 0.86 + 0.015 * sp(r, c); return Rgb{g, g, g * 0.98}; });
    paint(m, texid(I.mat_surface[3]), [&](int r, int c) { const double g = 0.14 + 0.025 * sp(r, c); return Rgb{g, g, g * 1.05}; });
    paint(m, texid(I.mat_surface[4]), [&](int r, int c) {
      if (r % 32 < 2 || c % 32 < 2) return Rgb{0.85, 0.85, 0.82};
      const double v = 0.92 + 0.08 * std::sin(1.7 * (r / 32) + 2.3 * (c / 32));
      return scale({0.22, 0.38, 0.72}, v);
    });
    paint(m, texid(I.mat_surface[5]), [&](int r, int c) { return scale({0.78, 0.69, 0.53}, 1.0 + 0.07 * sp(r, c)); });
  }
  m->stat.extent = 1.0;  // clipping planes and the shadow box scale with it
  m->stat.center[0] = m->stat.center[1] = m->stat.center[2] = 0.0;
  m->vis.map.shadowclip = 0.6;
  std::vector<int> unique = sizes;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  for (int s : unique) {
    // The shadow map is sized at the renderer's creation: about 4 texels per pixel.
    m->vis.quality.shadowsize = std::min(1024, std::max(256, 4 * s));
    I.renderers[s] = std::make_unique<sim::Renderer>(sc, s, s);
  }
}

VlStudio::VlStudio(VlStudio&&) noexcept = default;
VlStudio::~VlStudio() = default;

sim::Scene& VlStudio::scene() { return *impl_->scene; }

void VlStudio::pose(const VlScene& s) {
  Impl& I = *impl_;
  if (s.objects.size() > static_cast<size_t>(kSlots))
    throw Error("vl-corpus", "a scene holds at most " + std::to_string(kSlots) + " objects, got " + std::to_string(s.objects.size()));
  mjModel* m = I.scene->model();
  mjData* d = I.scene->data();
  for (int k = 0; k < kSlots; ++k)
    for (int g : I.slot_geoms[k]) m->geom_group[g] = 3;
  for (size_t k = 0; k < s.objects.size(); ++k) {
    const VlObject& o = s.objects[k];
    const int slot = static_cast<int>(k);
    const int g = I.geom_of(slot, o);
    const bool mesh = o.shape >= kFirstMesh;
    mjtNum* bp = m->body_pos + 3 * I.slot_body[slot];
    bp[0] = o.x, bp[1] = o.y, bp[2] = mesh ? 0.0 : 0.5 * o.height;  // meshes stand on their z = 0
    sim::Quat q = sim::axis_angle({0, 0, 1}, o.yaw);
    if (o.lying) {
      const sim::Quat l = sim::axis_angle({1, 0, 0}, M_PI / 2);
      mjtNum a[4] = {q[0], q[1], q[2], q[3]}, bq[4] = {l[0], l[1], l[2], l[3]}, out[4];
      mju_mulQuat(out, a, bq);
      q = {out[0], out[1], out[2], out[3]};
    }
    for (int i = 0; i < 4; ++i) m->body_quat[4 * I.slot_body[slot] + i] = q[static_cast<size_t>(i)];
    m->geom_group[g] = 0;
    if (!mesh) {
      mjtNum* gs = m->geom_size + 3 * g;
      for (int i = 0; i < 3; ++i) gs[i] = o.geom_size[static_cast<size_t>(i)];
      const sim::Vec3& z = o.geom_size;
      m->geom_rbound[g] = o.shape == kBox        ? std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2])
                          : o.shape == kSphere   ? z[0]
                          : o.shape == kCylinder ? std::sqrt(z[0] * z[0] + z[1] * z[1])
                          : o.shape == kCapsule  ? z[0] + z[1]
                                                 : std::max({z[0], z[1], z[2]});
    }
    float* rgba = m->geom_rgba + 4 * g;
    if (o.material == kMatte || o.material == kShiny) {
      m->geom_matid[g] = o.material == kMatte ? I.mat_matte : I.mat_shiny;
      for (int i = 0; i < 3; ++i) rgba[i] = static_cast<float>(o.rgb[static_cast<size_t>(i)]);
    } else {
      m->geom_matid[g] = I.mat_pattern[o.material][static_cast<size_t>(o.colour)];
      for (int i = 0; i < 3; ++i) rgba[i] = 1.0f;  // the texture carries the colours
    }
    rgba[3] = 1.0f;
  }
  m->geom_matid[I.floor] = I.mat_surface[static_cast<size_t>(s.surface)];
  // Lights: directional, placed up-light of the target (the shadow box is centred on the light).
  const VlLighting& L = s.light;
  auto set_light = [&](int id, const sim::Vec3& dir, const std::array<double, 3>& rgb, double spec, bool shadow) {
    const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    for (int i = 0; i < 3; ++i) {
      m->light_dir[3 * id + i] = dir[static_cast<size_t>(i)] / n;
      m->light_pos[3 * id + i] = s.camera.target[static_cast<size_t>(i)] - 1.5 * dir[static_cast<size_t>(i)] / n;
      m->light_diffuse[3 * id + i] = static_cast<float>(rgb[static_cast<size_t>(i)]);
      m->light_specular[3 * id + i] = static_cast<float>(spec);
      m->light_ambient[3 * id + i] = 0.0f;
    }
    m->light_castshadow[id] = shadow ? 1 : 0;
  };
  set_light(I.key, L.key_dir, L.key_rgb, 0.4 * (L.key_rgb[0] + L.key_rgb[1] + L.key_rgb[2]) / 3, L.key_shadow);
  set_light(I.fill, L.fill_dir, {L.fill, L.fill, L.fill}, 0.0, false);
  for (int i = 0; i < 3; ++i) {
    m->vis.headlight.diffuse[i] = static_cast<float>(L.headlight);
    m->vis.headlight.ambient[i] = static_cast<float>(L.ambient);
    m->vis.headlight.specular[i] = 0.1f;
  }
  m->vis.headlight.active = 1;
  // Camera: MuJoCo's cameras look along their -z with +y up (as SceneBuilder::camera writes them).
  const VlCamera& c = s.camera;
  sim::Vec3 f{c.target[0] - c.eye[0], c.target[1] - c.eye[1], c.target[2] - c.eye[2]};
  const double fn = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  if (!(fn > 1e-9)) throw Error("vl-corpus", "camera eye and target coincide");
  for (double& v : f) v /= fn;
  const sim::Vec3 up = std::abs(f[2]) > 0.999 ? sim::Vec3{0, 1, 0} : sim::Vec3{0, 0, 1};
  sim::Vec3 x{f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
  const double xn = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  for (double& v : x) v /= xn;
  const sim::Vec3 y{x[1] * f[2] - x[2] * f[1], x[2] * f[0] - x[0] * f[2], x[0] * f[1] - x[1] * f[0]};
  const mjtNum R[9] = {x[0], y[0], -f[0], x[1], y[1], -f[1], x[2], y[2], -f[2]};
  mjtNum q[4];
  mju_mat2Quat(q, R);
  for (int i = 0; i < 3; ++i) m->cam_pos[3 * I.camera + i] = c.eye[static_cast<size_t>(i)];
  for (int i = 0; i < 4; ++i) m->cam_quat[4 * I.camera + i] = q[i];
  m->cam_fovy[I.camera] = c.fovy_deg;
  mj_kinematics(m, d);
  mj_camlight(m, d);
}

std::vector<VlView> VlStudio::views(const VlScene& s) {
  Impl& I = *impl_;
  const mjModel* m = I.scene->model();
  const mjData* d = I.scene->data();
  const VlCamera& c = s.camera;
  const double t = std::tan(0.5 * c.fovy_deg * M_PI / 180.0);
  // The camera's axes, from the posed model (the same frame MuJoCo renders with).
  const mjtNum* xm = d->cam_xmat + 9 * I.camera;
  const sim::Vec3 right{xm[0], xm[3], xm[6]}, upv{xm[1], xm[4], xm[7]}, fwd{-xm[2], -xm[5], -xm[8]};
  const mjtNum* eye = d->cam_xpos + 3 * I.camera;
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
  std::vector<VlView> out;
  for (size_t k = 0; k < s.objects.size(); ++k) {
    const VlObject& o = s.objects[k];
    VlView v = vl_project(c, o.centre());
    v.size = o.radius;
    v.radius = v.depth > 0 ? o.radius / (2.0 * v.depth * t) : 0.0;
    v.visible = 0.0;
    if (v.depth > 0) {
      // Rays through a 7 x 7 grid over the object's projected bounding square: of those that hit the
      // object alone, the share whose first hit among all drawn geoms is the object and whose
      // pixel lies inside the image.
      const int g = I.geom_of(static_cast<int>(k), o);
      const bool mesh = o.shape >= kFirstMesh;
      int own = 0, seen = 0;
      const int n = 7;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const double pu = v.u + v.radius * (2.0 * (a + 0.5) / n - 1.0);
          const double pv = v.v + v.radius * (2.0 * (b + 0.5) / n - 1.0);
          const double sx = (2 * pu - 1) * t, sy = (1 - 2 * pv) * t;
          mjtNum dir[3];
          for (int i = 0; i < 3; ++i) dir[i] = fwd[static_cast<size_t>(i)] + sx * right[static_cast<size_t>(i)] + sy * upv[static_cast<size_t>(i)];
          const mjtNum alone = mesh ? mj_rayMesh(m, d, g, eye, dir) : mju_rayGeom(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g, m->geom_size + 3 * g, eye, dir, m->geom_type[g]);
          if (alone < 0) continue;
          ++own;
          if (pu < 0 || pu > 1 || pv < 0 || pv > 1) continue;
          int hit = -1;
          mj_ray(m, d, eye, dir, groups, 1, -1, &hit);
          seen += hit == g;
        }
      v.visible = own > 0 ? static_cast<double>(seen) / own : 0.0;
    }
    out.push_back(v);
  }
  return out;
}

std::vector<uint8_t> VlStudio::render(int size) {
  Impl& I = *impl_;
  auto it = I.renderers.find(size);
  if (it == I.renderers.end()) throw Error("vl-corpus", "no renderer for image size " + std::to_string(size));
  sim::CameraImage img = it->second->render(*I.scene, I.camera);
  return std::move(img.rgb);
}

VlScene compose_vl_scene(uint64_t image_seed, VlStudio& studio, std::vector<VlView>& views) {
  VlScene s = sample_vl_objects(image_seed);
  auto visible_count = [&]() {
    size_t k = 0;
    for (const VlView& v : views) k += vl_visible(v) ? 1 : 0;
    return k;
  };
  int best = -1;
  size_t best_count = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    s.camera = sample_vl_camera(s, image_seed, attempt);
    studio.pose(s);
    views = studio.views(s);
    const size_t k = visible_count();
    if (k == s.objects.size()) return s;
    if (k > best_count) best = attempt, best_count = k;
  }
  if (best >= 0) {
    s.camera = sample_vl_camera(s, image_seed, best);
    studio.pose(s);
    views = studio.views(s);
    std::vector<VlObject> kept;
    for (size_t k = 0; k < s.objects.size(); ++k)
      if (vl_visible(views[k])) kept.push_back(s.objects[k]);
    s.objects = kept;  // hiding an object can only uncover the others
    studio.pose(s);
    views = studio.views(s);
    return s;
  }
  // From above the first object, alone.
  s.objects.resize(1);
  const sim::Vec3 c = s.objects[0].centre();
  s.camera.target = c;
  s.camera.fovy_deg = 45;
  s.camera.elevation_deg = 80;
  const double d = std::max(0.3, 2.5 * s.objects[0].radius / std::sin(22.5 * M_PI / 180));
  s.camera.eye = {c[0] + d * std::cos(80 * M_PI / 180), c[1], c[2] + d * std::sin(80 * M_PI / 180)};
  studio.pose(s);
  views = studio.views(s);
  return s;
}

}  // namespace vtla::synth
