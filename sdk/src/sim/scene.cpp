// Scene: one compiled MuJoCo model and its data. Loading goes through mj_loadXML, which parses
// MJCF or URDF and compiles; its error buffer becomes a vtla::Error naming the file. Loads are
// serialised process-wide (detail::model_parse_mutex): scenes may be made on any thread. Stepping
// records MuJoCo's warnings instead of letting them pass unseen.
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>

#include "sim/scene_impl.hpp"
#include "vtla/core/error.hpp"

namespace vtla::sim {

namespace detail {

std::recursive_mutex& model_parse_mutex() {
  static std::recursive_mutex lock;
  return lock;
}

std::string object_name(const mjModel* m, mjtObj type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n ? std::string(n) : std::string();
}

int id_of(const mjModel* m, mjtObj type, int count, const std::string& what, const std::string& name,
          const std::string& source) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id >= 0) return id;
  std::string list;
  int listed = 0;
  for (int i = 0; i < count; ++i) {
    std::string n = object_name(m, type, i);
    if (n.empty()) continue;
    if (listed == 40) {  // keep the message one readable line for big robots
      list += ", ...";
      break;
    }
    list += (listed++ ? ", " : "") + n;
  }
  throw Error(source, "unknown " + what + " '" + name + "' (has: " + (list.empty() ? "none" : list) + ")");
}

}  // namespace detail

namespace {

// MuJoCo's messages span lines ("...attribute: 'typo'\n\nElement 'geom', line 1\n"); a
// vtla::Error is one line, so line breaks become single spaces.
std::string one_line(const char* text) {
  std::string out;
  bool gap = false;
  for (const char* p = text; *p; ++p) {
    if (*p == '\n' || *p == '\r') {
      gap = !out.empty();
      continue;
    }
    if (gap) out += ' ';
    gap = false;
    out += *p;
  }
  return out;
}

// mj_loadXML with its error buffer; a null model or an empty message means what it says.
mjModel* compile(const char* file, const mjVFS* vfs, const std::string& source) {
  install_mujoco_handlers();
  char err[2048] = {0};
  mjModel* m = nullptr;
  try {
    std::lock_guard<std::recursive_mutex> guard(detail::model_parse_mutex());
    m = mj_loadXML(file, vfs, err, sizeof(err));
  } catch (const Error& e) {
    throw Error(source, "MuJoCo could not load the model: " + e.message());
  }
  if (!m) throw Error(source, std::string("MuJoCo could not load the model: ") + (err[0] ? one_line(err) : "unknown error"));
  if (err[0]) take_mujoco_warnings();  // a non-fatal compiler remark; the model is usable
  return m;
}

std::unique_ptr<Scene::Impl> make_impl(mjModel* m, const std::string& source) {
  auto impl = std::make_unique<Scene::Impl>();
  impl->source = source;
  impl->m = m;
  impl->d = mj_makeData(m);
  if (!impl->d) throw Error(source, "MuJoCo could not allocate mjData");
  mj_forward(impl->m, impl->d);
  return impl;
}

const char* warning_label(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "(near) singular inertia matrix";
    case mjWARN_CONTACTFULL: return "too many contacts";
    case mjWARN_CNSTRFULL: return "too many constraints";
    case mjWARN_VGEOMFULL: return "too many visual geoms";
    case mjWARN_BADQPOS: return "bad number in qpos";
    case mjWARN_BADQVEL: return "bad number in qvel";
    case mjWARN_BADQACC: return "bad number in qacc (MuJoCo reset the state)";
    case mjWARN_BADCTRL: return "bad number in ctrl";
    default: return "warning";
  }
}

bool all_finite(const mjtNum* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

void check_size(size_t got, int want, const char* what, const std::string& source) {
  if (got != static_cast<size_t>(want))
    throw Error(source, std::string(what) + " has " + std::to_string(got) + " values, the model needs " + std::to_string(want));
}

}  // namespace

Scene Scene::load(const std::string& path) {
  if (!std::ifstream(path).good()) throw Error(path, "cannot open the model file");
  return Scene(make_impl(compile(path.c_str(), nullptr, path), path));
}

Scene Scene::from_xml(const std::string& xml, const std::string& name) {
  // A one-file virtual file system: mj_loadXML reads the text from memory under `name`.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  std::string vname = name.empty() ? "model.xml" : name;
  if (mj_makeEmptyFileVFS(vfs.get(), vname.c_str(), static_cast<int>(xml.size())) != 0)
    throw Error(name, "MuJoCo could not make a virtual file for the model text");
  int idx = mj_findFileVFS(vfs.get(), vname.c_str());
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  mjModel* m = nullptr;
  try {
    m = compile(vname.c_str(), vfs.get(), name);
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  mj_deleteVFS(vfs.get());
  return Scene(make_impl(m, name));
}

Scene::Scene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

const std::string& Scene::source() const noexcept { return impl_->source; }

void Scene::step(int n) {
  take_mujoco_warnings();  // drop what other scenes on this thread left behind
  try {
    for (int i = 0; i < n; ++i) mj_step(impl_->m, impl_->d);
  } catch (const Error& e) {
    throw Error(impl_->source, "MuJoCo failed while stepping: " + e.message());
  }
  for (auto& w : take_mujoco_warnings()) {
    if (impl_->handler_warnings.size() < 100) impl_->handler_warnings.push_back(std::move(w));
  }
}

void Scene::forward() {
  try {
    mj_forward(impl_->m, impl_->d);
  } catch (const Error& e) {
    throw Error(impl_->source, "MuJoCo failed in mj_forward: " + e.message());
  }
}

void Scene::reset() {
  mj_resetData(impl_->m, impl_->d);  // also zeroes mjData.warning
  impl_->handler_warnings.clear();
  mj_forward(impl_->m, impl_->d);
}

double Scene::time() const { return impl_->d->time; }
double Scene::timestep() const { return impl_->m->opt.timestep; }

int Scene::body(const std::string& name) const {
  return detail::id_of(impl_->m, mjOBJ_BODY, impl_->m->nbody, "body", name, impl_->source);
}
int Scene::geom(const std::string& name) const {
  return detail::id_of(impl_->m, mjOBJ_GEOM, impl_->m->ngeom, "geom", name, impl_->source);
}
int Scene::site(const std::string& name) const {
  return detail::id_of(impl_->m, mjOBJ_SITE, impl_->m->nsite, "site", name, impl_->source);
}
int Scene::camera(const std::string& name) const {
  return detail::id_of(impl_->m, mjOBJ_CAMERA, impl_->m->ncam, "camera", name, impl_->source);
}
int Scene::joint(const std::string& name) const {
  return detail::id_of(impl_->m, mjOBJ_JOINT, impl_->m->njnt, "joint", name, impl_->source);
}
int Scene::actuator(const std::string& name) const {
  return detail::id_of(impl_->m, mjOBJ_ACTUATOR, impl_->m->nu, "actuator", name, impl_->source);
}

static void check_id(int id, int count, const char* what, const std::string& source) {
  if (id < 0 || id >= count)
    throw Error(source, std::string(what) + " id " + std::to_string(id) + " out of range (0.." + std::to_string(count - 1) + ")");
}

std::string Scene::body_name(int id) const {
  check_id(id, impl_->m->nbody, "body", impl_->source);
  return detail::object_name(impl_->m, mjOBJ_BODY, id);
}
std::string Scene::geom_name(int id) const {
  check_id(id, impl_->m->ngeom, "geom", impl_->source);
  return detail::object_name(impl_->m, mjOBJ_GEOM, id);
}
int Scene::geom_body(int geom) const {
  check_id(geom, impl_->m->ngeom, "geom", impl_->source);
  return impl_->m->geom_bodyid[geom];
}
int Scene::body_count() const { return impl_->m->nbody; }
int Scene::geom_count() const { return impl_->m->ngeom; }

static Vec3 vec3(const mjtNum* p) { return {p[0], p[1], p[2]}; }
static Mat3 mat3(const mjtNum* p) {
  Mat3 r;
  for (int i = 0; i < 9; ++i) r[i] = p[i];
  return r;
}

Vec3 Scene::body_pos(int b) const {
  check_id(b, impl_->m->nbody, "body", impl_->source);
  return vec3(impl_->d->xpos + 3 * b);
}
Mat3 Scene::body_xmat(int b) const {
  check_id(b, impl_->m->nbody, "body", impl_->source);
  return mat3(impl_->d->xmat + 9 * b);
}
Vec3 Scene::geom_pos(int g) const {
  check_id(g, impl_->m->ngeom, "geom", impl_->source);
  return vec3(impl_->d->geom_xpos + 3 * g);
}
Mat3 Scene::geom_xmat(int g) const {
  check_id(g, impl_->m->ngeom, "geom", impl_->source);
  return mat3(impl_->d->geom_xmat + 9 * g);
}
Vec3 Scene::site_pos(int s) const {
  check_id(s, impl_->m->nsite, "site", impl_->source);
  return vec3(impl_->d->site_xpos + 3 * s);
}
Vec3 Scene::body_linear_velocity(int b) const {
  check_id(b, impl_->m->nbody, "body", impl_->source);
  mjtNum v[6];
  mj_objectVelocity(impl_->m, impl_->d, mjOBJ_BODY, b, v, 0);  // world-aligned: [angular, linear]
  return {v[3], v[4], v[5]};
}
double Scene::body_mass(int b) const {
  check_id(b, impl_->m->nbody, "body", impl_->source);
  return impl_->m->body_mass[b];
}
Vec3 Scene::gravity() const { return vec3(impl_->m->opt.gravity); }

std::vector<double> Scene::qpos() const { return {impl_->d->qpos, impl_->d->qpos + impl_->m->nq}; }
std::vector<double> Scene::qvel() const { return {impl_->d->qvel, impl_->d->qvel + impl_->m->nv}; }
void Scene::set_qpos(const std::vector<double>& q) {
  check_size(q.size(), impl_->m->nq, "qpos", impl_->source);
  std::copy(q.begin(), q.end(), impl_->d->qpos);
}
void Scene::set_qvel(const std::vector<double>& v) {
  check_size(v.size(), impl_->m->nv, "qvel", impl_->source);
  std::copy(v.begin(), v.end(), impl_->d->qvel);
}
void Scene::set_ctrl(const std::vector<double>& u) {
  check_size(u.size(), impl_->m->nu, "ctrl", impl_->source);
  std::copy(u.begin(), u.end(), impl_->d->ctrl);
}
void Scene::set_mocap_pose(int b, const Vec3& pos, const std::array<double, 4>& quat) {
  check_id(b, impl_->m->nbody, "body", impl_->source);
  int mid = impl_->m->body_mocapid[b];
  if (mid < 0) throw Error(impl_->source, "body '" + body_name(b) + "' is not a mocap body");
  for (int i = 0; i < 3; ++i) impl_->d->mocap_pos[3 * mid + i] = pos[i];
  for (int i = 0; i < 4; ++i) impl_->d->mocap_quat[4 * mid + i] = quat[i];
}
void Scene::set_applied_force(int b, const Vec3& force, const Vec3& torque) {
  check_id(b, impl_->m->nbody, "body", impl_->source);
  for (int i = 0; i < 3; ++i) {
    impl_->d->xfrc_applied[6 * b + i] = force[i];
    impl_->d->xfrc_applied[6 * b + 3 + i] = torque[i];
  }
}

int Scene::contact_count() const { return impl_->d->ncon; }

std::vector<std::string> Scene::warnings() const {
  std::vector<std::string> out;
  for (int i = 0; i < mjNWARNING; ++i) {
    const mjWarningStat& w = impl_->d->warning[i];
    if (w.number <= 0) continue;
    out.push_back(std::string(warning_label(i)) + " (x" + std::to_string(w.number) + ", last info " +
                  std::to_string(w.lastinfo) + ")");
  }
  for (const auto& w : impl_->handler_warnings) out.push_back(w);
  return out;
}

bool Scene::diverged() const {
  const mjData* d = impl_->d;
  if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQPOS].number > 0 ||
      d->warning[mjWARN_BADQVEL].number > 0)
    return true;
  return !all_finite(d->qpos, impl_->m->nq) || !all_finite(d->qvel, impl_->m->nv) ||
         !all_finite(d->qacc, impl_->m->nv);
}

void Scene::check_stable() const {
  if (!diverged()) return;
  std::string list;
  for (const auto& w : warnings()) list += (list.empty() ? "" : "; ") + w;
  throw Error(impl_->source, "simulation diverged at t = " + std::to_string(time()) + " s" +
                                 (list.empty() ? std::string(" (non-finite state)") : ": " + list));
}

mjModel_* Scene::model() noexcept { return impl_->m; }
const mjModel_* Scene::model() const noexcept { return impl_->m; }
mjData_* Scene::data() noexcept { return impl_->d; }
const mjData_* Scene::data() const noexcept { return impl_->d; }

}  // namespace vtla::sim
