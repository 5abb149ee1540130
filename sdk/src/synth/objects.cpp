// The synthetic ObjTac objects: the table (configs/datasets/objtac_objects.yaml) and what the labels
// make of each object — contact physics, appearance, and the text description. Random draws use
// raw mt19937_64 output (not the standard distributions, whose results differ between standard
// libraries), so a seed gives the same dataset everywhere.
#include <cctype>
#include <cmath>
#include <random>
#include <set>

#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/synth/objtac.hpp"

namespace vtla::synth {

namespace {

double uniform(std::mt19937_64& r, double lo = 0.0, double hi = 1.0) {
  return lo + (hi - lo) * static_cast<double>(r() >> 11) * (1.0 / 9007199254740992.0);
}
template <typename T>
const T& pick(std::mt19937_64& r, const std::vector<T>& v) {
  return v[static_cast<size_t>(r() % v.size())];
}
double clamp01(double v) { return std::min(1.0, std::max(0.0, v)); }

const std::vector<std::string> kShapes = {"box", "cylinder", "hcylinder", "sphere", "ellipsoid"};
const std::vector<std::string> kKeys = {"name", "material", "roughness", "hardness", "shape", "size_mm"};

bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}

// Sliding friction per material (a typical value for a dry fingertip elastomer on it).
double material_friction(const std::string& m) {
  if (m == "plastic") return 0.35;
  if (m == "glass") return 0.2;
  if (m == "wood") return 0.5;
  if (m == "brick") return 0.7;
  if (m == "metal") return 0.25;
  if (m == "fabric") return 0.8;
  if (m == "leather") return 0.6;
  if (m == "ceramic") return 0.3;
  if (m == "paper") return 0.45;
  return 0.5;  // others
}

}  // namespace

uint64_t derive_seed(uint64_t seed, uint64_t a, uint64_t b) {
  auto mix = [](uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(mix(seed) ^ a) ^ (b * 0x632be59bd9b4e019ULL));
}

std::vector<ObjectSpec> load_object_table(const std::string& path) {
  const ConfigNode root = parse_yaml_file(path);
  const ConfigNode* list = root.find("objects");
  if (!list || !list->is_sequence() || list->size() == 0)
    throw Error(root.loc().str().empty() ? path : root.loc().str(), "object table needs a non-empty list 'objects'");
  std::vector<ObjectSpec> out;
  std::set<std::string> names;
  for (const ConfigNode& n : list->elements()) {
    if (!n.is_map()) throw Error(n.loc().str(), "each object must be a map of " + std::string("name, material, roughness, hardness, shape, size_mm"));
    for (const std::string& k : n.keys())
      if (!contains(kKeys, k)) throw Error(n.key_loc(k).str(), "unknown key '" + k + "' (expected name, material, roughness, hardness, shape, size_mm)");
    ObjectSpec s;
    s.name = n.at("name").as_string();
    s.material = n.at("material").as_string();
    s.roughness = n.at("roughness").as_string();
    s.hardness = n.at("hardness").as_string();
    s.shape = n.at("shape").as_string();
    if (!names.insert(s.name).second) throw Error(n.at("name").loc().str(), "duplicate object name '" + s.name + "'");
    if (!contains(objtac_materials(), s.material))
      throw Error(n.at("material").loc().str(), "material '" + s.material + "' is not one of the 10 ObjTac categories");
    if (s.roughness != "rough" && s.roughness != "smooth")
      throw Error(n.at("roughness").loc().str(), "roughness '" + s.roughness + "' is not one of rough, smooth");
    if (s.hardness != "rigid" && s.hardness != "soft")
      throw Error(n.at("hardness").loc().str(), "hardness '" + s.hardness + "' is not one of rigid, soft");
    if (!contains(kShapes, s.shape))
      throw Error(n.at("shape").loc().str(), "shape '" + s.shape + "' is not one of box, cylinder, hcylinder, sphere, ellipsoid");
    const std::vector<double> mm = n.at("size_mm").as_float_list();
    if (mm.size() != 3) throw Error(n.at("size_mm").loc().str(), "size_mm must be [x, y, z]");
    for (int k = 0; k < 3; ++k) {
      if (!(mm[k] > 0.0) || mm[k] > 2000.0) throw Error(n.at("size_mm").loc().str(), "size_mm values must be in (0, 2000] mm");
      s.size[k] = mm[k] * 1e-3;
    }
    out.push_back(std::move(s));
  }
  return out;
}

ObjectPhysics object_physics(const ObjectSpec& s, uint64_t seed) {
  std::mt19937_64 r(derive_seed(seed, 1));
  ObjectPhysics p;
  p.friction = material_friction(s.material) * uniform(r, 0.85, 1.15);
  if (s.hardness == "soft") {
    // Compliant: a long time constant (low stiffness per unit mass) and an impedance that builds up
    // over millimetres of penetration, as foam or cloth on a table.
    p.solref = {uniform(r, 0.018, 0.035), 1.0};
    p.solimp = {0.3, 0.95, uniform(r, 0.003, 0.006), 0.5, 2.0};
  } else {
    p.solref = {uniform(r, 0.0035, 0.005), 1.0};
    p.solimp = {0.95, 0.99, 0.0005, 0.5, 2.0};
  }
  if (s.roughness == "rough") {
    p.bump_height = uniform(r, 0.0004, 0.001);
    p.bump_spacing = uniform(r, 0.003, 0.0045);
  }
  return p;
}

sim::MaterialSpec object_appearance(const ObjectSpec& s, uint64_t seed) {
  std::mt19937_64 r(derive_seed(seed, 2));
  using C = std::array<double, 3>;
  // Palettes overlap on purpose (white plastic, ceramic and paper; brown wood, leather and
  // cardboard; grey metal and stone), so colour alone does not give the material away.
  static const std::vector<C> kPlastic = {{0.8, 0.1, 0.1}, {0.1, 0.3, 0.8}, {0.9, 0.9, 0.9}, {0.9, 0.8, 0.1}, {0.1, 0.6, 0.2}, {0.1, 0.1, 0.1}};
  static const std::vector<C> kGlass = {{0.8, 0.9, 0.95}, {0.6, 0.8, 0.7}, {0.9, 0.9, 0.9}};
  static const std::vector<C> kWood = {{0.55, 0.35, 0.18}, {0.7, 0.5, 0.3}, {0.45, 0.3, 0.2}};
  static const std::vector<C> kBrick = {{0.5, 0.5, 0.5}, {0.6, 0.55, 0.5}, {0.55, 0.35, 0.3}, {0.35, 0.35, 0.38}};
  static const std::vector<C> kMetal = {{0.7, 0.7, 0.72}, {0.5, 0.5, 0.55}, {0.25, 0.25, 0.28}, {0.75, 0.65, 0.4}};
  static const std::vector<C> kFabric = {{0.2, 0.3, 0.6}, {0.9, 0.9, 0.85}, {0.7, 0.2, 0.3}, {0.3, 0.5, 0.3}, {0.6, 0.5, 0.4}, {0.9, 0.7, 0.2}};
  static const std::vector<C> kLeather = {{0.4, 0.25, 0.15}, {0.1, 0.08, 0.07}, {0.65, 0.45, 0.3}};
  static const std::vector<C> kCeramic = {{0.95, 0.95, 0.92}, {0.85, 0.85, 0.8}, {0.3, 0.45, 0.7}, {0.6, 0.3, 0.2}};
  static const std::vector<C> kPaper = {{0.95, 0.95, 0.93}, {0.9, 0.87, 0.78}, {0.65, 0.5, 0.35}};
  static const std::vector<C> kOthers = {{0.8, 0.15, 0.1}, {0.85, 0.9, 0.9}, {0.15, 0.15, 0.2}, {0.45, 0.3, 0.2}};
  const std::string& m = s.material;
  const std::vector<C>& pal = m == "plastic" ? kPlastic : m == "glass" ? kGlass : m == "wood" ? kWood : m == "brick" ? kBrick
                            : m == "metal" ? kMetal : m == "fabric" ? kFabric : m == "leather" ? kLeather : m == "ceramic" ? kCeramic
                            : m == "paper" ? kPaper : kOthers;
  C c = pick(r, pal);
  for (double& v : c) v = clamp01(v + uniform(r, -0.08, 0.08));
  sim::MaterialSpec mat;
  mat.name = "object_mat";
  mat.rgba = {1, 1, 1, 1};
  mat.rgb1 = {c[0], c[1], c[2]};
  mat.rgb2 = {c[0] * 0.8, c[1] * 0.8, c[2] * 0.8};
  mat.texture = "flat";
  mat.texsize = 128;
  if (m == "glass") {
    mat.rgba = {1, 1, 1, uniform(r, 0.35, 0.55)};
    mat.specular = 1.0, mat.shininess = 0.9, mat.reflectance = 0.2;
  } else if (m == "metal") {
    mat.specular = 1.0, mat.shininess = 0.9, mat.reflectance = uniform(r, 0.1, 0.3);
  } else if (m == "wood") {
    mat.texture = "gradient";
    mat.rgb2 = {c[0] * 0.6, c[1] * 0.6, c[2] * 0.6};
    mat.texrepeat = {uniform(r, 3, 8), 1};
    mat.specular = 0.2;
  } else if (m == "brick" || m == "leather") {
    mat.mark = "random";
    mat.random = m == "brick" ? uniform(r, 0.2, 0.4) : uniform(r, 0.02, 0.08);
    mat.markrgb = {c[0] * 0.6, c[1] * 0.6, c[2] * 0.6};
    mat.specular = m == "brick" ? 0.05 : 0.3;
  } else if (m == "fabric") {
    mat.texture = "checker";
    mat.texrepeat = {uniform(r, 10, 30), uniform(r, 10, 30)};
    mat.specular = 0.05, mat.shininess = 0.1;
  } else if (m == "ceramic") {
    mat.specular = 0.8, mat.shininess = 0.8, mat.reflectance = 0.1;
    if (s.shape == "box") {
      mat.texture = "checker";
      mat.rgb2 = {c[0] * 0.93, c[1] * 0.93, c[2] * 0.93};
      mat.texrepeat = {2, 2};
    }
  } else if (m == "paper") {
    mat.specular = 0.05, mat.shininess = 0.1;
  } else {
    mat.specular = uniform(r, 0.1, 0.7);
  }
  // Rough surfaces of any material get a light speckle; smooth ones stay plain (a weak visual cue).
  if (s.roughness == "rough" && mat.mark.empty() && uniform(r) < 0.6) {
    mat.mark = "random";
    mat.random = uniform(r, 0.02, 0.1);
    mat.markrgb = {c[0] * 0.7, c[1] * 0.7, c[2] * 0.7};
  }
  return mat;
}

ObjectMeta object_meta(const ObjectSpec& s, uint64_t seed) {
  std::mt19937_64 r(derive_seed(seed, 3));
  static const std::vector<std::string> kRough = {"rough", "bumpy", "coarse", "textured"};
  static const std::vector<std::string> kSmooth = {"smooth", "even", "sleek", "slick"};
  static const std::vector<std::string> kRigid = {"hard", "rigid", "firm", "stiff"};
  static const std::vector<std::string> kSoft = {"soft", "compliant", "squishy", "yielding"};
  // "A beverage bottle 2" reads badly: the trailing number is dropped from the description.
  std::string thing = s.name;
  while (!thing.empty() && (std::isdigit(static_cast<unsigned char>(thing.back())) || thing.back() == ' ')) thing.pop_back();
  if (thing.empty()) thing = s.name;
  for (char& ch : thing) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const std::string stuff = s.material == "brick" ? "stone" : s.material == "others" ? "a mixed material" : s.material;
  const std::string rough = pick(r, s.roughness == "rough" ? kRough : kSmooth);
  const std::string hard = pick(r, s.hardness == "soft" ? kSoft : kRigid);
  std::string d;
  switch (r() % 4) {
    case 0: d = "A " + thing + " made of " + stuff + "; its surface is " + rough + " and it feels " + hard + " under the fingertip."; break;
    case 1: d = "Touching the " + thing + ": a " + rough + ", " + hard + " " + stuff + " surface."; break;
    case 2: d = "The " + thing + " is " + hard + " to press and " + rough + " to slide over; it is " + stuff + "."; break;
    default: d = "A " + hard + " object of " + stuff + " (" + thing + ") with a " + rough + " surface."; break;
  }
  return {s.name, s.material, s.roughness, s.hardness, d};
}

}  // namespace vtla::synth
