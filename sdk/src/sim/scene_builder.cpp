// SceneBuilder: MJCF text composed from parts (docs/sim.md, "Scene assembly"). Each helper appends
// one element to a section; xml() writes the sections in MuJoCo's order. Numbers are written with
// %.9g (round-trips every value a scene needs).
#include <cmath>
#include <cstdio>

#include "sim/scene_impl.hpp"
#include "vtla/core/error.hpp"

namespace vtla::sim {

namespace {

const char* const kSections[] = {"default", "asset", "worldbody", "contact", "equality", "tendon", "actuator", "sensor"};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
template <typename A>
std::string nums(const A& a) {
  std::string s;
  for (size_t i = 0; i < a.size(); ++i) s += (i ? " " : "") + num(a[i]);
  return s;
}
std::string attr(const std::string& k, const std::string& v) { return " " + k + "=\"" + v + "\""; }

void check_name(const std::string& name, const char* what) {
  if (name.empty()) throw Error("SceneBuilder", std::string(what) + " needs a name");
  for (char c : name)
    if (c == '"' || c == '<' || c == '>' || c == '&')
      throw Error("SceneBuilder", std::string(what) + " name '" + name + "' has a character MJCF cannot carry");
}

std::string geom_xml(const GeomSpec& g, const std::string& where) {
  static const char* const kTypes[] = {"box", "sphere", "capsule", "cylinder", "ellipsoid", "plane", "mesh"};
  bool known = false;
  for (const char* t : kTypes) known = known || g.type == t;
  if (!known) throw Error(where, "geom type '" + g.type + "' is not one of box, sphere, capsule, cylinder, ellipsoid, plane, mesh");
  if (g.type == "mesh" && g.mesh.empty()) throw Error(where, "a mesh geom needs the mesh asset's name");
  std::string s = "<geom";
  if (!g.name.empty()) s += attr("name", g.name);
  s += attr("type", g.type);
  if (g.type == "mesh") s += attr("mesh", g.mesh);
  else s += attr("size", nums(g.size));
  s += attr("pos", nums(g.pos)) + attr("quat", nums(g.quat));
  if (!g.material.empty()) s += attr("material", g.material);
  else s += attr("rgba", nums(g.rgba));
  if (g.mass > 0) s += attr("mass", num(g.mass));
  else s += attr("density", num(g.density));
  const ContactSpec& c = g.contact;
  s += attr("friction", nums(c.friction)) + attr("solref", nums(c.solref)) + attr("solimp", nums(c.solimp)) +
       attr("solmix", num(c.solmix)) + attr("condim", std::to_string(c.condim)) +
       attr("contype", std::to_string(g.contype)) + attr("conaffinity", std::to_string(g.conaffinity)) +
       attr("group", std::to_string(g.group));
  return s + "/>";
}

Vec3 unit(const Vec3& v, const std::string& where) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(n > 1e-12)) throw Error(where, "direction has zero length");
  return {v[0] / n, v[1] / n, v[2] / n};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

Quat axis_angle(const Vec3& axis, double angle) {
  const Vec3 u = unit(axis, "axis_angle");
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * u[0], s * u[1], s * u[2]};
}

SceneBuilder::SceneBuilder(std::string model) : model_(std::move(model)) { check_name(model_, "the model"); }

SceneBuilder& SceneBuilder::timestep(double seconds) {
  if (!(seconds > 0.0) || !std::isfinite(seconds)) throw Error(model_, "timestep must be > 0 s");
  timestep_ = seconds;
  return *this;
}

SceneBuilder& SceneBuilder::gravity(const Vec3& g) {
  gravity_ = g;
  return *this;
}

SceneBuilder& SceneBuilder::offscreen(int width, int height) {
  if (width <= 0 || height <= 0) throw Error(model_, "offscreen size must be positive");
  offwidth_ = width;
  offheight_ = height;
  return *this;
}

SceneBuilder& SceneBuilder::size(int njmax, int nconmax, int nstack) {
  if (njmax < 1 || nconmax < 1 || nstack < 1000) throw Error(model_, "size: njmax, nconmax >= 1 and nstack >= 1000");
  njmax_ = njmax;
  nconmax_ = nconmax;
  nstack_ = nstack;
  return *this;
}

SceneBuilder& SceneBuilder::floor(double half_size, const ContactSpec& contact) {
  if (!(half_size > 0.0)) throw Error(model_, "floor half size must be > 0 m");
  raw("asset", "<texture name=\"floor_tex\" type=\"2d\" builtin=\"checker\" rgb1=\"0.55 0.55 0.55\" rgb2=\"0.45 0.45 0.45\" width=\"64\" height=\"64\"/>"
               "<material name=\"floor_mat\" texture=\"floor_tex\" texrepeat=\"8 8\"/>");
  GeomSpec g;
  g.name = "floor";
  g.type = "plane";
  g.size = {half_size, half_size, 0.05};
  g.material = "floor_mat";
  g.contact = contact;
  return raw("worldbody", geom_xml(g, model_));
}

SceneBuilder& SceneBuilder::light(const std::string& name, const Vec3& pos, const Vec3& dir, double diffuse, bool shadow) {
  check_name(name, "a light");
  const Vec3 d = unit(dir, model_ + ": light '" + name + "'");
  const std::string df = num(diffuse) + " " + num(diffuse) + " " + num(diffuse);
  return raw("worldbody", "<light" + attr("name", name) + attr("pos", nums(pos)) + attr("dir", nums(d)) +
                              attr("directional", "true") + attr("castshadow", shadow ? "true" : "false") + attr("diffuse", df) + attr("specular", "0.2 0.2 0.2") + "/>");
}

SceneBuilder& SceneBuilder::camera(const std::string& name, const Vec3& pos, const Vec3& target, double fovy_deg) {
  check_name(name, "a camera");
  const std::string where = model_ + ": camera '" + name + "'";
  if (!(fovy_deg > 0.0 && fovy_deg < 180.0)) throw Error(where, "fovy must be in (0, 180) degrees");
  // MuJoCo cameras look along their -z with +y up: x = right = forward x up, y = right x forward.
  const Vec3 f = unit({target[0] - pos[0], target[1] - pos[1], target[2] - pos[2]}, where);
  Vec3 up{0, 0, 1};
  if (std::abs(f[2]) > 0.999) up = {0, 1, 0};
  const Vec3 x = unit(cross(f, up), where);
  const Vec3 y = cross(x, f);
  return raw("worldbody", "<camera" + attr("name", name) + attr("pos", nums(pos)) +
                              attr("xyaxes", nums(x) + " " + nums(y)) + attr("fovy", num(fovy_deg)) + "/>");
}

SceneBuilder& SceneBuilder::material(const MaterialSpec& m) {
  check_name(m.name, "a material");
  std::string s;
  std::string mat = "<material" + attr("name", m.name) + attr("rgba", nums(m.rgba)) + attr("specular", num(m.specular)) +
                    attr("shininess", num(m.shininess)) + attr("reflectance", num(m.reflectance));
  if (!m.texture.empty()) {
    if (m.texture != "checker" && m.texture != "gradient" && m.texture != "flat")
      throw Error(model_, "material '" + m.name + "': texture '" + m.texture + "' is not one of checker, gradient, flat");
    if (m.texsize < 2 || m.texsize > 4096) throw Error(model_, "material '" + m.name + "': texsize out of range 2..4096");
    s += "<texture" + attr("name", m.name + "_tex") + attr("type", "2d") + attr("builtin", m.texture) +
         attr("rgb1", nums(m.rgb1)) + attr("rgb2", nums(m.rgb2)) + attr("width", std::to_string(m.texsize)) +
         attr("height", std::to_string(m.texsize));
    if (!m.mark.empty()) s += attr("mark", m.mark) + attr("markrgb", nums(m.markrgb)) + attr("random", num(m.random));
    s += "/>";
    mat += attr("texture", m.name + "_tex") + attr("texrepeat", nums(m.texrepeat));
  }
  return raw("asset", s + mat + "/>");
}

SceneBuilder& SceneBuilder::mesh(const std::string& name, const MeshData& mesh) {
  check_name(name, "a mesh");
  return raw("asset", mjcf_mesh_asset(mesh, name));
}

SceneBuilder& SceneBuilder::body(const BodySpec& b) {
  check_name(b.name, "a body");
  const std::string where = model_ + ": body '" + b.name + "'";
  std::string s = "<body" + attr("name", b.name) + attr("pos", nums(b.pos)) + attr("quat", nums(b.quat));
  if (b.motion == BodyMotion::Mocap) s += attr("mocap", "true");
  s += ">";
  if (b.motion == BodyMotion::Free) s += "<freejoint" + attr("name", b.name + "_free") + "/>";
  if (b.mass > 0.0) {
    const Mat3& I = b.inertia;
    s += "<inertial" + attr("pos", nums(b.com)) + attr("mass", num(b.mass)) +
         attr("fullinertia", num(I[0]) + " " + num(I[4]) + " " + num(I[8]) + " " + num(I[1]) + " " + num(I[2]) + " " + num(I[5])) + "/>";
  }
  for (const GeomSpec& g : b.geoms) s += geom_xml(g, where);
  s += b.children + "</body>";
  return raw("worldbody", s);
}

SceneBuilder& SceneBuilder::robot(const std::string& urdf, const std::string& mount, const Vec3& pos, const Quat& quat,
                                  BodyMotion motion) {
  check_name(mount, "a robot mount");
  if (motion == BodyMotion::Free) throw Error(urdf, "a robot is mounted Fixed or Mocap, not Free");
  const detail::MjcfParts parts = detail::urdf_as_mjcf(urdf);
  if (!parts.assets.empty()) raw("asset", parts.assets);
  BodySpec b;
  b.name = mount;
  b.pos = pos;
  b.quat = quat;
  b.motion = motion;
  b.children = parts.worldbody;
  return body(b);
}

SceneBuilder& SceneBuilder::raw(const std::string& section, const std::string& xml) {
  bool known = false;
  for (const char* s : kSections) known = known || section == s;
  if (!known) throw Error(model_, "unknown MJCF section '" + section + "' (default, asset, worldbody, contact, equality, tendon, actuator, sensor)");
  sections_.emplace_back(section, xml);
  return *this;
}

std::string SceneBuilder::xml() const {
  std::string s = "<mujoco" + attr("model", model_) + ">\n";
  s += "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  s += "  <option" + attr("timestep", num(timestep_)) + attr("gravity", nums(gravity_)) + "/>\n";
  s += "  <size" + attr("njmax", std::to_string(njmax_)) + attr("nconmax", std::to_string(nconmax_)) +
       attr("nstack", std::to_string(nstack_)) + "/>\n";
  s += "  <visual><global" + attr("offwidth", std::to_string(offwidth_)) + attr("offheight", std::to_string(offheight_)) +
       "/><quality shadowsize=\"1024\"/></visual>\n";
  for (const char* sec : kSections) {
    std::string body;
    for (const auto& [name, xml] : sections_)
      if (name == sec) body += "    " + xml + "\n";
    if (!body.empty()) s += std::string("  <") + sec + ">\n" + body + "  </" + sec + ">\n";
  }
  return s + "</mujoco>\n";
}

Scene SceneBuilder::build() const { return Scene::from_xml(xml(), model_ + ".xml"); }

}  // namespace vtla::sim
