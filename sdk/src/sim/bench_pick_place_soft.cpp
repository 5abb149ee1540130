// pick_place_soft's environment: the pick_place_gripper table scene (table, plate, cameras, the
// UR5 + gripper through detail::ArmRig) with one soft object, a MuJoCo 2.2 <composite type="box">
// under a free centre body, its mass, friction and radial stiffness drawn per episode. Every pose
// query reads the particles; success is the particles resting on the plate, the gripper open.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "bench_arm.hpp"
#include "bench_geometry.hpp"
#include "vtla/bench_pick_place_soft.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim.hpp"

namespace vtla::bench {

namespace {

using detail::tool_down;
using detail::uniform;

const char* const kPrefix = "soft_";  // the composite's name prefix: bodies soft_B<i>_<j>_<k>

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

// The rest positions of the shell's particle centres relative to the centre body, as MuJoCo's
// composite box places them (a grid on the box surface, each sphere moved inwards by its radius
// along the ray from the centre).
std::vector<Eigen::Vector3d> rest_particles(const SoftBodySpec& s) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d half(0.5 * s.spacing * (s.count[0] - 1), 0.5 * s.spacing * (s.count[1] - 1),
                             0.5 * s.spacing * (s.count[2] - 1));
  for (int ix = 0; ix < s.count[0]; ++ix)
    for (int iy = 0; iy < s.count[1]; ++iy)
      for (int iz = 0; iz < s.count[2]; ++iz) {
        if (!(ix == 0 || ix == s.count[0] - 1 || iy == 0 || iy == s.count[1] - 1 || iz == 0 || iz == s.count[2] - 1)) continue;
        Eigen::Vector3d p(2.0 * ix / (s.count[0] - 1) - 1, 2.0 * iy / (s.count[1] - 1) - 1, 2.0 * iz / (s.count[2] - 1) - 1);
        p = p.cwiseProduct(half);
        out.push_back(p - s.particle_radius * p.normalized());
      }
  return out;
}

}  // namespace

struct SoftPickPlaceEnv::Impl {
  detail::ArmRig arm;
  std::vector<SoftBodySpec> specs;  // per task object, parsed once
  const ObjectSpec* object = nullptr;
  const SoftBodySpec* soft = nullptr;
  double mass = 0, friction = 0, stiffness = 0;
  Eigen::VectorXd home_q;
  int object_body = -1;
  std::vector<int> particle_bodies, particle_geoms;  // the shell (not the centre)
  std::vector<char> object_geom;                     // per model geom: part of the object

  Impl(const TaskConfig& task, std::shared_ptr<const EndEffector> eef, bool render) : arm(task, std::move(eef), render) {}
  const TaskConfig& task() const { return arm.task(); }

  std::string object_xml(const Eigen::Vector3d& pos, double yaw) const {
    const ObjectSpec& o = *object;
    const SoftBodySpec& s = *soft;
    const sim::Quat q = sim::axis_angle({0, 0, 1}, yaw);
    const double geom_mass = mass / (s.particles() + 1);  // the centre sphere takes one share
    const std::string rgba = num(o.rgba[0]) + " " + num(o.rgba[1]) + " " + num(o.rgba[2]) + " " + num(o.rgba[3]);
    std::string x = "<body name=\"object\" pos=\"" + num(pos.x()) + " " + num(pos.y()) + " " + num(pos.z()) + "\" quat=\"" +
                    num(q[0]) + " " + num(q[1]) + " " + num(q[2]) + " " + num(q[3]) + "\"><freejoint name=\"object_free\"/>";
    x += "<composite prefix=\"" + std::string(kPrefix) + "\" type=\"box\" count=\"" + std::to_string(s.count[0]) + " " +
         std::to_string(s.count[1]) + " " + std::to_string(s.count[2]) + "\" spacing=\"" + num(s.spacing) + "\">";
    x += "<skin rgba=\"" + rgba + "\" inflate=\"" + num(0.5 * s.particle_radius) + "\"/>";
    // Sliding friction drawn per episode; the particles never collide with each other (MuJoCo's
    // composite sets contype 0), only with the table, plate and robot.
    x += "<geom type=\"sphere\" size=\"" + num(s.particle_radius) + "\" mass=\"" + num(geom_mass) + "\" friction=\"" +
         num(friction) + " 0.01 0.0001\" condim=\"3\" rgba=\"" + rgba + "\"/>";
    // Each particle's radial slider: a spring of the episode's stiffness (its composite fix
    // constraint stays MuJoCo's default soft one), damped; armature keeps the light particles stable.
    x += "<joint kind=\"main\" stiffness=\"" + num(stiffness) + "\" damping=\"" + num(s.damping) + "\" armature=\"0.0005\"/>";
    x += "</composite></body>";
    return x;
  }

  std::string build_xml(const Eigen::Vector3d& pos, double yaw) const {
    const TaskConfig& task = this->task();
    sim::SceneBuilder b(task.name);
    // The composite's constraints (a fix and up to three smoothing rows per particle, the volume
    // tendon) and the bottom layer's table contacts need more rows than a rigid object.
    b.size(1500, 400, 1500000);
    arm.add_tabletop(b);
    arm.add_plate(b);
    b.raw("worldbody", object_xml(pos, yaw));
    return arm.finish_scene(b, detail::kBaseShoulderExclude, detail::kGripperWristBody, detail::kGripperWristCamera);
  }

  void index_object() {
    const sim::Scene& sc = arm.scene();
    const mjModel* m = sc.model();
    object_body = sc.body("object");
    particle_bodies.clear();
    particle_geoms.clear();
    object_geom.assign(static_cast<size_t>(m->ngeom), 0);
    for (int b = 0; b < m->nbody; ++b)
      if (m->body_parentid[b] == object_body && b != object_body) particle_bodies.push_back(b);
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = m->geom_bodyid[g];
      if (b == object_body || m->body_parentid[b] == object_body) object_geom[static_cast<size_t>(g)] = 1;
      if (b != object_body && m->body_parentid[b] == object_body) particle_geoms.push_back(g);
    }
  }

  double seen_width() const { return std::min(object->size[0], object->size[1]); }
};

SoftPickPlaceEnv::SoftPickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : impl_(std::make_unique<Impl>(task, std::move(effector), render)) {
  Impl& I = *impl_;
  if (I.arm.effector().action_space().dim != 10)
    throw Error(task.source, task.name + " needs a 10-D parallel-gripper action space; the effector has " +
                                 std::to_string(I.arm.effector().action_space().dim));
  for (const ObjectSpec& o : task.objects) {
    if (o.shape != "soft_box")
      throw Error(o.node.loc().str(), "object '" + o.name + "': shape must be soft_box for kind pick_place_soft, got '" + o.shape + "'");
    I.specs.push_back(SoftBodySpec::parse(o));
  }
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = tool_down(0.0);
  home.translation() = Eigen::Vector3d(0.40, 0.0, 0.30);
  I.home_q = I.arm.solve_home(home);
}

SoftPickPlaceEnv::~SoftPickPlaceEnv() = default;

void SoftPickPlaceEnv::reset(const std::string& object, uint64_t seed, int cell) {
  Impl& I = *impl_;
  const TaskConfig& task = I.task();
  I.object = &task.object(object);
  I.soft = &I.specs[static_cast<size_t>(I.object - task.objects.data())];
  std::mt19937_64 rng(seed);
  I.mass = uniform(rng, I.object->mass[0], I.object->mass[1]);
  I.friction = uniform(rng, I.object->friction[0], I.object->friction[1]);
  const std::array<double, 2> xy = task.grid_xy(cell);
  const double yaw = uniform(rng, -task.yaw_jitter, task.yaw_jitter);
  I.stiffness = uniform(rng, I.soft->stiffness[0], I.soft->stiffness[1]);
  // The centre body high enough that the lowest sphere starts 0.1 mm above the table.
  double low = 0;
  for (const Eigen::Vector3d& p : rest_particles(*I.soft)) low = std::min(low, p.z() - I.soft->particle_radius);
  I.arm.load(I.build_xml(Eigen::Vector3d(xy[0], xy[1], -low + 1e-4), yaw));
  I.index_object();
  // The composite adds hundreds of soft constraint rows: a looser solver tolerance keeps a step
  // affordable (the rigid task keeps MuJoCo's 1e-8).
  I.arm.scene().model()->opt.tolerance = 1e-6;
  if (static_cast<int>(I.particle_bodies.size()) != I.soft->particles())
    throw Error(task.source, "object '" + object + "': the composite made " + std::to_string(I.particle_bodies.size()) +
                                 " particles, expected " + std::to_string(I.soft->particles()));
  // Let the soft body settle on the table (it sags a little under its weight) with the arm at home.
  I.arm.home(I.home_q, I.arm.open_effector_q(I.home_q), 6 * task.substeps);
}

TaskObservation SoftPickPlaceEnv::observe() { return impl_->arm.observe(prompt()); }

void SoftPickPlaceEnv::step(const Eigen::VectorXd& action) {
  Impl& I = *impl_;
  I.arm.execute(action);
  if (I.arm.failure.empty() && object_on_plate() && !object_touches_pads() &&
      gripper_width() >= std::min(I.seen_width() + 0.01, 0.08))
    I.arm.latch_success();
}

bool SoftPickPlaceEnv::done() const { return impl_->arm.done(); }
bool SoftPickPlaceEnv::success() const { return impl_->arm.success; }
int SoftPickPlaceEnv::steps() const { return impl_->arm.steps; }
int SoftPickPlaceEnv::success_step() const { return impl_->arm.success_step; }
const std::string& SoftPickPlaceEnv::failure() const { return impl_->arm.failure; }
std::string SoftPickPlaceEnv::prompt() const { return "pick up the " + impl_->object->label + " and move it to the plate"; }
const std::string& SoftPickPlaceEnv::object_name() const { return impl_->object->name; }
RobotState SoftPickPlaceEnv::robot_state() const { return impl_->arm.state(); }
Eigen::Isometry3d SoftPickPlaceEnv::tcp_pose() const { return impl_->arm.tcp_pose(); }
double SoftPickPlaceEnv::gripper_width() const { return impl_->arm.state().effector_q.sum(); }
std::vector<uint8_t> SoftPickPlaceEnv::render(const std::string& camera) { return impl_->arm.render(camera); }
const TaskConfig& SoftPickPlaceEnv::task() const { return impl_->task(); }
const EndEffector& SoftPickPlaceEnv::effector() const { return impl_->arm.effector(); }
const ObjectSpec& SoftPickPlaceEnv::object() const { return *impl_->object; }
const SoftBodySpec& SoftPickPlaceEnv::soft() const { return *impl_->soft; }
double SoftPickPlaceEnv::object_mass() const { return impl_->mass; }
double SoftPickPlaceEnv::object_friction() const { return impl_->friction; }
double SoftPickPlaceEnv::object_stiffness() const { return impl_->stiffness; }
int SoftPickPlaceEnv::particle_count() const { return static_cast<int>(impl_->particle_bodies.size()); }
std::array<double, 2> SoftPickPlaceEnv::plate_xy() const { return impl_->task().plate_xy; }
double SoftPickPlaceEnv::plate_top() const { return 2 * detail::kPlateHalfHeight; }

Eigen::Vector3d SoftPickPlaceEnv::object_centroid() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int g : impl_->particle_geoms) {
    const sim::Vec3 p = impl_->arm.scene().geom_pos(g);
    c += Eigen::Vector3d(p[0], p[1], p[2]);
  }
  return c / std::max<size_t>(1, impl_->particle_geoms.size());
}

Eigen::Vector3d SoftPickPlaceEnv::object_velocity() const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int b : impl_->particle_bodies) {
    const sim::Vec3 u = impl_->arm.scene().body_linear_velocity(b);
    v += Eigen::Vector3d(u[0], u[1], u[2]);
  }
  return v / std::max<size_t>(1, impl_->particle_bodies.size());
}

double SoftPickPlaceEnv::object_extent(const Eigen::Vector3d& axis) const {
  // The particle bodies sit on the surface (the skin's vertices; each sphere lies just inside).
  const Eigen::Vector3d a = axis.normalized();
  double lo = 1e9, hi = -1e9;
  for (int b : impl_->particle_bodies) {
    const sim::Vec3 p = impl_->arm.scene().body_pos(b);
    const double s = a.dot(Eigen::Vector3d(p[0], p[1], p[2]));
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  return hi - lo;
}

double SoftPickPlaceEnv::object_extent_near(const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double radius) const {
  const Eigen::Vector3d a = axis.normalized();
  double lo = 1e9, hi = -1e9;
  for (int b : impl_->particle_bodies) {
    const sim::Vec3 q = impl_->arm.scene().body_pos(b);
    const Eigen::Vector3d d = Eigen::Vector3d(q[0], q[1], q[2]) - point;
    const double s = a.dot(d);
    if ((d - s * a).norm() > radius) continue;
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  return hi >= lo ? hi - lo : 0.0;
}

double SoftPickPlaceEnv::object_bottom() const {
  double low = 1e9;
  for (int g : impl_->particle_geoms) low = std::min(low, impl_->arm.scene().geom_pos(g)[2]);
  return low - impl_->soft->particle_radius;
}

double SoftPickPlaceEnv::object_long_axis_yaw() const {
  // The principal axis of the particles' horizontal positions.
  const Eigen::Vector3d c = object_centroid();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int g : impl_->particle_geoms) {
    const sim::Vec3 p = impl_->arm.scene().geom_pos(g);
    const Eigen::Vector2d d(p[0] - c.x(), p[1] - c.y());
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);  // eigenvalues ascend
  double phi = std::atan2(major.y(), major.x());
  while (phi > M_PI / 2) phi -= M_PI;
  while (phi <= -M_PI / 2) phi += M_PI;
  return phi;
}

std::array<double, 2> SoftPickPlaceEnv::pad_normal_forces() const {
  std::array<double, 2> f{0, 0};
  const auto& pads = impl_->arm.rig().pads();
  for (size_t i = 0; i < pads.size() && i < 2; ++i) f[i] = pads[i].total(impl_->arm.scene()).fz;
  return f;
}

bool SoftPickPlaceEnv::object_touches_pads() const {
  for (const auto& pad : impl_->arm.rig().pads())
    for (const auto& c : pad.contacts(impl_->arm.scene()))
      if (c.other_geom >= 0 && impl_->object_geom[static_cast<size_t>(c.other_geom)]) return true;
  return false;
}

bool SoftPickPlaceEnv::object_on_plate() const {
  const Impl& I = *impl_;
  const Eigen::Vector3d c = object_centroid();
  const double dxy = std::hypot(c.x() - I.task().plate_xy[0], c.y() - I.task().plate_xy[1]);
  const double bottom = object_bottom();
  return dxy <= I.task().plate_radius - 0.01 && bottom > plate_top() - 0.006 && bottom < plate_top() + 0.01 &&
         object_velocity().norm() < 0.03;
}

}  // namespace vtla::bench
