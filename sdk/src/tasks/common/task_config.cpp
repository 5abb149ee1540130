// Task files (configs/tasks/*.yaml): parsing with file:line errors, path resolution beside the
// file, and the task's end-effector plugin.
#include <cmath>
#include <filesystem>

#include "vtla/tasks/task.hpp"
#include "vtla/core/build_options.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"

namespace vtla::tasks {

namespace {

namespace fs = std::filesystem;

std::string beside(const std::string& file, const std::string& rel) {
  fs::path p(rel);
  if (p.is_relative()) p = fs::path(file).parent_path() / p;
  if (!fs::is_regular_file(p)) throw Error(file, "file not found: " + p.string());
  return fs::weakly_canonical(p).string();
}

template <size_t N>
std::array<double, N> fixed(const ConfigNode& n, const std::string& what) {
  const std::vector<double> v = n.as_float_list();
  if (v.size() != N)
    throw Error(n.loc().str(), what + " needs " + std::to_string(N) + " numbers, got " + std::to_string(v.size()));
  std::array<double, N> a{};
  for (size_t i = 0; i < N; ++i) a[i] = v[i];
  return a;
}

// An integer key within [lo, hi], checked before it is narrowed to int (so 2^32 + 1 is refused,
// not read as 1); `fallback` when absent.
int int_in(const ConfigNode& map, const std::string& key, int fallback, int64_t lo, int64_t hi) {
  const ConfigNode* n = map.find(key);
  if (!n) return fallback;
  const int64_t v = n->as_int();
  if (v < lo || v > hi)
    throw Error(n->loc().str(), key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                                    std::to_string(v));
  return static_cast<int>(v);
}

// Table positions and distances [m]: finite and within 10 m of the robot base.
constexpr double kMaxMetres = 10.0;
template <size_t N>
std::array<double, N> metres(const ConfigNode& n, const std::string& what) {
  const std::array<double, N> a = fixed<N>(n, what);
  for (size_t i = 0; i < N; ++i)
    if (!(std::abs(a[i]) <= kMaxMetres))
      throw Error(n[i].loc().str(), what + " must be finite and within 10 m, got " + n[i].as_string());
  return a;
}

ObjectSpec parse_object(const ConfigNode& n) {
  ObjectSpec o;
  o.name = n.at("name").as_string();
  o.label = n.get_string("label", o.name);
  o.node = n;
  o.shape = n.get_string("shape", "box");  // each environment checks the shapes it can build
  o.size = fixed<3>(n.at("size"), "size");
  if (const ConfigNode* m = n.find("mass")) o.mass = fixed<2>(*m, "mass");
  if (const ConfigNode* f = n.find("friction")) o.friction = fixed<2>(*f, "friction");
  if (const ConfigNode* c = n.find("rgba")) o.rgba = fixed<4>(*c, "rgba");
  o.unseen = n.get_bool("unseen", false);
  for (double s : o.size)
    if (!(s > 0.005 && s < 0.3)) throw Error(n.loc().str(), "object '" + o.name + "': sizes must be in (0.005, 0.3) m");
  if (!(o.mass[0] > 0 && o.mass[1] >= o.mass[0])) throw Error(n.loc().str(), "object '" + o.name + "': bad mass range");
  if (!(o.friction[0] > 0 && o.friction[1] >= o.friction[0]))
    throw Error(n.loc().str(), "object '" + o.name + "': bad friction range");
  return o;
}

}  // namespace

TaskConfig TaskConfig::load(const std::string& path) {
  const ConfigNode root = parse_yaml_file(path);
  TaskConfig t;
  t.source = path;
  t.root = root;
  t.name = root.at("task").as_string();
  t.kind = root.get_string("kind", t.kind);
  if (const ConfigNode* k = root.find("kind")) task_kind(t.kind, k->loc().str());  // Error listing the kinds
  t.tactile_group = root.get_string("tactile_group", t.tactile_group);
  t.urdf = beside(path, root.at("robot").as_string());
  t.layout = beside(path, root.at("tactile_layout").as_string());
  t.tactile_model = root.get_string("tactile_model", t.tactile_model);
  if (t.tactile_model != "geometry" && t.tactile_model != "contact_points")
    throw Error(root.at("tactile_model").loc().str(), "tactile_model '" + t.tactile_model + "' is not one of geometry, contact_points");
  t.effector = root.at("end_effector");
  if (const ConfigNode* u = t.effector.find("urdf")) {
    ConfigNode abs = parse_yaml(beside(path, u->as_string()), path);
    t.effector.set("urdf", abs);
  }
  t.control_hz = root.get_float("control_hz", t.control_hz);
  if (!(t.control_hz > 0 && t.control_hz <= 10000))
    throw Error(path, "control_hz must be in (0, 10000], got " + std::to_string(t.control_hz));
  t.substeps = int_in(root, "substeps", t.substeps, 1, 10000);
  t.max_steps = int_in(root, "max_steps", t.max_steps, 1, 10000000);
  if (const ConfigNode* im = root.find("image")) {
    t.image_width = int_in(*im, "width", t.image_width, 1, 4096);
    t.image_height = int_in(*im, "height", t.image_height, 1, 4096);
  }
  if (const ConfigNode* g = root.find("grid")) {
    if (const ConfigNode* x = g->find("x")) t.grid_x = metres<2>(*x, "grid.x");
    if (const ConfigNode* y = g->find("y")) t.grid_y = metres<2>(*y, "grid.y");
    t.grid_nx = int_in(*g, "nx", t.grid_nx, 1, 1000);  // at most 10^6 cells: grid_cells() fits an int
    t.grid_ny = int_in(*g, "ny", t.grid_ny, 1, 1000);
    t.yaw_jitter = g->get_float("yaw_jitter", t.yaw_jitter);
    if (!std::isfinite(t.yaw_jitter)) throw Error(g->at("yaw_jitter").loc().str(), "grid.yaw_jitter must be finite");
  }
  if (const ConfigNode* p = root.find("plate")) {
    if (const ConfigNode* xy = p->find("xy")) t.plate_xy = metres<2>(*xy, "plate.xy");
    t.plate_radius = p->get_float("radius", t.plate_radius);
    if (!(t.plate_radius > 0 && t.plate_radius <= kMaxMetres))
      throw Error(p->loc().str(), "plate.radius must be in (0, 10] m, got " + std::to_string(t.plate_radius));
  }
  if (const ConfigNode* g = root.find("gains")) {
    t.arm_kp = g->get_float("arm_kp", t.arm_kp);
    t.wrist_kp = g->get_float("wrist_kp", t.wrist_kp);
    t.finger_kp = g->get_float("finger_kp", t.finger_kp);
  }
  t.demos_per_object = int_in(root, "demos_per_object", t.demos_per_object, 1, 1000000);
  for (const ConfigNode& o : root.at("objects").elements()) t.objects.push_back(parse_object(o));
  if (t.objects.empty()) throw Error(path, "objects: the task needs at least one object");
  return t;
}

const ObjectSpec& TaskConfig::object(const std::string& name) const {
  std::string names;
  for (const auto& o : objects) {
    if (o.name == name) return o;
    names += (names.empty() ? "" : ", ") + o.name;
  }
  throw Error(source, "task " + this->name + " has no object '" + name + "' (objects: " + names + ")");
}

std::array<double, 2> TaskConfig::grid_xy(int cell) const {
  const int c = ((cell % grid_cells()) + grid_cells()) % grid_cells();
  const int ix = c % grid_nx, iy = c / grid_nx;
  auto lerp = [](const std::array<double, 2>& r, int i, int n) { return n == 1 ? 0.5 * (r[0] + r[1]) : r[0] + (r[1] - r[0]) * i / (n - 1); };
  return {lerp(grid_x, ix, grid_nx), lerp(grid_y, iy, grid_ny)};
}

std::vector<std::string> TaskConfig::object_names(bool unseen) const {
  std::vector<std::string> out;
  for (const auto& o : objects)
    if (o.unseen == unseen) out.push_back(o.name);
  return out;
}

std::string find_task(const std::string& name) {
  if (fs::is_regular_file(name)) return name;
  for (const std::string& dir : default_config_dirs()) {
    const fs::path p = fs::path(dir) / "tasks" / (name + ".yaml");
    if (fs::is_regular_file(p)) return p.string();
  }
  throw Error("task '" + name + "'", "not a file and not found as tasks/" + name + ".yaml in the config directories");
}

std::shared_ptr<const EndEffector> make_effector(const TaskConfig& task, PluginRegistry& registry) {
  return registry.create_end_effector(task.effector, BuildOptions{});
}

std::vector<EpisodePlan> plan_episodes(const TaskConfig& task, const std::vector<std::string>& objects, int n, uint64_t seed) {
  if (objects.empty()) throw Error("plan_episodes", "no objects");
  std::vector<EpisodePlan> plan;
  for (int i = 0; i < n; ++i) {
    EpisodePlan p;
    p.index = i;
    p.object = objects[static_cast<size_t>(i) % objects.size()];
    p.cell = static_cast<int>((static_cast<size_t>(i) / objects.size()) % static_cast<size_t>(task.grid_cells()));
    // splitmix64 of (seed, i): independent streams per episode.
    uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(i + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    p.seed = z ^ (z >> 31);
    plan.push_back(p);
  }
  return plan;
}

}  // namespace vtla::tasks
