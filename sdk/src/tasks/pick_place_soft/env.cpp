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

#include "tasks/common/arm_rig.hpp"
#include "tasks/common/geometry.hpp"
#include "vtla/tasks/pick_place_soft.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks {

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

// The object: a free centre body holding the composite, at pos with the given yaw.
std::string object_xml(const ObjectSpec& o, const SoftBodySpec& s, const Eigen::Vector3d& pos, double yaw, double mass,
                     double friction, double stiffness) {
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

}  // namespace

SoftPickPlaceEnv::SoftPickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> eef, bool render)
    : ArmTaskEnv(task, std::move(eef), render) {
  if (effector().action_space().dim != 10)
    throw Error(task.source, task.name + " needs a 10-D parallel-gripper action space; the effector has " +
                                 std::to_string(effector().action_space().dim));
  for (const ObjectSpec& o : task.objects) {
    if (o.shape != "soft_box")
      throw Error(o.node.loc().str(), "object '" + o.name + "': shape must be soft_box for kind pick_place_soft, got '" + o.shape + "'");
    specs_.push_back(SoftBodySpec::parse(o));
  }
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = tool_down(0.0);
  home.translation() = Eigen::Vector3d(0.40, 0.0, 0.30);
  home_q_ = arm().solve_home(home);
}

SoftPickPlaceEnv::~SoftPickPlaceEnv() = default;

void SoftPickPlaceEnv::index_object() {
  const sim::Scene& sc = arm().scene();
  const mjModel* m = sc.model();
  find_object_body("object");
  const int object = object_body();
  particle_bodies_.clear();
  particle_geoms_.clear();
  object_geom_.assign(static_cast<size_t>(m->ngeom), 0);
  for (int b = 0; b < m->nbody; ++b)
    if (m->body_parentid[b] == object && b != object) particle_bodies_.push_back(b);
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == object || m->body_parentid[b] == object) object_geom_[static_cast<size_t>(g)] = 1;
    if (b != object && m->body_parentid[b] == object) particle_geoms_.push_back(g);
  }
}

void SoftPickPlaceEnv::reset(const std::string& name, uint64_t seed, int cell) {
  EpisodeStart s = begin_episode(name, seed, cell);
  const TaskConfig& task = this->task();
  soft_ = &specs_[static_cast<size_t>(&object() - task.objects.data())];
  stiffness_ = uniform(s.rng, soft_->stiffness[0], soft_->stiffness[1]);
  // The centre body high enough that the lowest sphere starts 0.1 mm above the table.
  double low = 0;
  for (const Eigen::Vector3d& p : rest_particles(*soft_)) low = std::min(low, p.z() - soft_->particle_radius);
  sim::SceneBuilder b(task.name);
  // The composite's constraints (a fix and up to three smoothing rows per particle, the volume
  // tendon) and the bottom layer's table contacts need more rows than a rigid object.
  b.size(1500, 400, 1500000);
  arm().add_tabletop(b);
  arm().add_plate(b);
  b.raw("worldbody", object_xml(object(), *soft_, Eigen::Vector3d(s.xy[0], s.xy[1], -low + 1e-4), s.yaw, object_mass(),
                                object_friction(), stiffness_));
  arm().load(arm().finish_scene(b, detail::kBaseShoulderExclude, detail::kGripperWristBody, detail::kGripperWristCamera));
  index_object();
  // The composite adds hundreds of soft constraint rows: a looser solver tolerance keeps a step
  // affordable (the rigid task keeps MuJoCo's 1e-8).
  arm().scene().model()->opt.tolerance = 1e-6;
  if (static_cast<int>(particle_bodies_.size()) != soft_->particles())
    throw Error(task.source, "object '" + name + "': the composite made " + std::to_string(particle_bodies_.size()) +
                                 " particles, expected " + std::to_string(soft_->particles()));
  // Let the soft body settle on the table (it sags a little under its weight) with the arm at home.
  arm().home(home_q_, arm().open_effector_q(home_q_), 6 * task.substeps);
}

bool SoftPickPlaceEnv::succeeded() const {
  const double seen_width = std::min(object().size[0], object().size[1]);
  return object_on_plate() && !object_touches_pads() && gripper_width() >= std::min(seen_width + 0.01, 0.08);
}

bool SoftPickPlaceEnv::is_object_geom(int geom) const { return object_geom_[static_cast<size_t>(geom)] != 0; }

const SoftBodySpec& SoftPickPlaceEnv::soft() const { return *soft_; }
double SoftPickPlaceEnv::object_stiffness() const { return stiffness_; }
int SoftPickPlaceEnv::particle_count() const { return static_cast<int>(particle_bodies_.size()); }

Eigen::Vector3d SoftPickPlaceEnv::object_centroid() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int g : particle_geoms_) {
    const sim::Vec3 p = arm().scene().geom_pos(g);
    c += Eigen::Vector3d(p[0], p[1], p[2]);
  }
  return c / std::max<size_t>(1, particle_geoms_.size());
}

Eigen::Vector3d SoftPickPlaceEnv::object_velocity() const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int b : particle_bodies_) {
    const sim::Vec3 u = arm().scene().body_linear_velocity(b);
    v += Eigen::Vector3d(u[0], u[1], u[2]);
  }
  return v / std::max<size_t>(1, particle_bodies_.size());
}

double SoftPickPlaceEnv::object_extent(const Eigen::Vector3d& axis) const {
  // The particle bodies sit on the surface (the skin's vertices; each sphere lies just inside).
  const Eigen::Vector3d a = axis.normalized();
  double lo = 1e9, hi = -1e9;
  for (int b : particle_bodies_) {
    const sim::Vec3 p = arm().scene().body_pos(b);
    const double s = a.dot(Eigen::Vector3d(p[0], p[1], p[2]));
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  return hi - lo;
}

double SoftPickPlaceEnv::object_extent_near(const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double radius) const {
  const Eigen::Vector3d a = axis.normalized();
  double lo = 1e9, hi = -1e9;
  for (int b : particle_bodies_) {
    const sim::Vec3 q = arm().scene().body_pos(b);
    const Eigen::Vector3d d = Eigen::Vector3d(q[0], q[1], q[2]) - point;
    const double s = a.dot(d);
    if ((d - s * a).norm() > radius) continue;
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  return hi >= lo ? hi - lo : 0.0;
}

double SoftPickPlaceEnv::object_bottom() const {
  double low = 1e9;
  for (int g : particle_geoms_) low = std::min(low, arm().scene().geom_pos(g)[2]);
  return low - soft_->particle_radius;
}

double SoftPickPlaceEnv::object_long_axis_yaw() const {
  // The principal axis of the particles' horizontal positions.
  const Eigen::Vector3d c = object_centroid();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int g : particle_geoms_) {
    const sim::Vec3 p = arm().scene().geom_pos(g);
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

bool SoftPickPlaceEnv::object_on_plate() const {
  const Eigen::Vector3d c = object_centroid();
  const double dxy = std::hypot(c.x() - task().plate_xy[0], c.y() - task().plate_xy[1]);
  const double bottom = object_bottom();
  return dxy <= task().plate_radius - 0.01 && bottom > plate_top() - 0.006 && bottom < plate_top() + 0.01 &&
         object_velocity().norm() < 0.03;
}

}  // namespace vtla::tasks
