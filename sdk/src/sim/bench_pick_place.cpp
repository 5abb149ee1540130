// pick_place_gripper's environment: the scene (table, plate, one object with seeded mass and
// friction, the UR5 + gripper with position actuators and a wrist camera), action execution
// through the end-effector plugin (decode + IK -> joint targets), observations and success.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bench_geometry.hpp"
#include "vtla/bench.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim.hpp"

namespace vtla::bench {

namespace {

using detail::tool_down;
using detail::uniform;

constexpr double kPlateHalfHeight = 0.006;


// The arm's position-actuator gains: shoulder and elbow joints get arm_kp, the wrists wrist_kp.
bool is_wrist(const std::string& joint) { return joint.rfind("wrist", 0) == 0; }


}  // namespace

struct PickPlaceEnv::Impl {
  TaskConfig task;
  std::shared_ptr<const EndEffector> eef;
  tactile::TactileLayout layout;
  bool render = false;
  std::unique_ptr<sim::Scene> scene;
  std::unique_ptr<sim::Renderer> renderer;
  std::unique_ptr<sim::TactileRig> rig;
  std::vector<int> arm_qpos, arm_dof, fin_qpos, fin_dof, arm_act, fin_act;
  int object_body = -1;
  const ObjectSpec* object = nullptr;
  double mass = 0, friction = 0;
  Eigen::VectorXd home_q;
  int steps = 0, success_step = 0;
  bool success = false;
  std::string failure;

  std::string build_xml(const ObjectSpec& o, const Eigen::Vector3d& pos, double yaw) const {
    sim::SceneBuilder b(task.name);
    b.timestep(1.0 / (task.control_hz * task.substeps)).offscreen(std::max(64, task.image_width), std::max(64, task.image_height));
    b.light("key", {0.6, -0.6, 1.6}, {-0.3, 0.4, -1.0}, 0.6).light("fill", {-0.4, 0.5, 1.2}, {0.4, -0.3, -1.0}, 0.3);
    b.camera("base", {1.05, 0.0, 0.55}, {0.42, 0.02, 0.0}, 50.0);
    b.raw("worldbody", "<geom name=\"floor\" type=\"plane\" pos=\"0 0 -0.75\" size=\"3 3 0.1\" rgba=\"0.45 0.45 0.5 1\"/>");
    sim::BodySpec table;
    table.name = "table";
    table.pos = {0.35, 0.0, -0.375};
    sim::GeomSpec top;
    top.name = "table_top";
    top.size = {0.6, 0.6, 0.375};
    top.rgba = {0.55, 0.42, 0.3, 1.0};
    top.contact.friction = {0.6, 0.005, 0.0001};
    table.geoms.push_back(top);
    b.body(table);
    sim::BodySpec plate;
    plate.name = "plate";
    plate.pos = {task.plate_xy[0], task.plate_xy[1], 0.0};
    sim::GeomSpec disc;
    disc.name = "plate_geom";
    disc.type = "cylinder";
    disc.size = {task.plate_radius, kPlateHalfHeight, 0};
    disc.pos = {0, 0, kPlateHalfHeight};
    disc.rgba = {0.95, 0.95, 0.92, 1.0};
    disc.contact.friction = {0.8, 0.005, 0.0001};
    plate.geoms.push_back(disc);
    b.body(plate);
    sim::BodySpec obj;
    obj.name = "object";
    obj.motion = sim::BodyMotion::Free;
    obj.pos = {pos.x(), pos.y(), pos.z()};
    obj.quat = sim::axis_angle({0, 0, 1}, yaw);
    sim::GeomSpec g;
    g.name = "object_geom";
    g.type = o.shape;
    g.size = o.shape == "box" ? sim::Vec3{o.size[0] / 2, o.size[1] / 2, o.size[2] / 2} : sim::Vec3{o.size[0] / 2, o.size[2] / 2, 0};
    g.mass = mass;
    g.rgba = o.rgba;
    g.contact.friction = {friction, 0.01, 0.0001};
    g.contact.condim = 4;  // torsional friction: a pinched object does not spin about the grip axis
    obj.geoms.push_back(g);
    b.body(obj);
    b.robot(task.urdf, "robot_mount", {0, 0, 0});
    std::string act;
    const KinematicChain& chain = eef->arm_chain();
    for (const std::string& j : chain.joint_names())
      act += "<position name=\"act_" + j + "\" joint=\"" + j + "\" kp=\"" + std::to_string(is_wrist(j) ? task.wrist_kp : task.arm_kp) +
             "\" forcelimited=\"true\" forcerange=\"" + (is_wrist(j) ? "-28 28" : "-150 150") + "\"/>";
    for (const std::string& j : eef->effector_joint_names())
      act += "<position name=\"act_" + j + "\" joint=\"" + j + "\" kp=\"" + std::to_string(task.finger_kp) +
             "\" forcelimited=\"true\" forcerange=\"-30 30\"/>";
    b.raw("actuator", act);
    // The base is welded to the world, so MuJoCo's parent filter does not cover its first joint.
    b.raw("contact", "<exclude body1=\"base_link\" body2=\"shoulder_link\"/>");
    std::string xml = b.xml();
    // The wrist camera rides on the gripper base, beside the fingers, looking along the tool axis.
    const std::string tag = "<body name=\"gripper_base_link\"";
    const size_t at = xml.find(tag);
    if (at == std::string::npos) throw Error(task.urdf, "has no gripper_base_link body for the wrist camera");
    const size_t close = xml.find('>', at);
    xml.insert(close + 1, "<camera name=\"wrist\" pos=\"0.07 0 0.03\" xyaxes=\"0 -1 0 -1 0 0\" fovy=\"75\"/>");
    // xyaxes above: camera x = -y_tool, y = -x_tool, so it looks along +z_tool (its -z = +z_tool).
    return xml;
  }

  void configure_model() {
    mjModel* m = scene->model();
    m->opt.integrator = mjINT_IMPLICIT;
    // Grasping: elliptic friction cones with a high impedance ratio and a few no-slip iterations,
    // so a pinched object inside its friction cone does not creep (MuJoCo's soft contacts
    // otherwise let it slide slowly under any load).
    m->opt.cone = mjCONE_ELLIPTIC;
    m->opt.impratio = 10.0;
    m->opt.noslip_iterations = 3;
    const KinematicChain& chain = eef->arm_chain();
    arm_qpos.clear(), arm_dof.clear(), fin_qpos.clear(), fin_dof.clear(), arm_act.clear(), fin_act.clear();
    for (const std::string& j : chain.joint_names()) {
      const int id = scene->joint(j);
      arm_qpos.push_back(m->jnt_qposadr[id]);
      arm_dof.push_back(m->jnt_dofadr[id]);
      arm_act.push_back(scene->actuator("act_" + j));
      m->dof_damping[m->jnt_dofadr[id]] = is_wrist(j) ? 20.0 : 120.0;
      m->dof_armature[m->jnt_dofadr[id]] = 0.05;
    }
    for (const std::string& j : eef->effector_joint_names()) {
      const int id = scene->joint(j);
      fin_qpos.push_back(m->jnt_qposadr[id]);
      fin_dof.push_back(m->jnt_dofadr[id]);
      fin_act.push_back(scene->actuator("act_" + j));
      m->dof_damping[m->jnt_dofadr[id]] = 12.0;
      m->dof_armature[m->jnt_dofadr[id]] = 0.01;
    }
    // The robot's own geoms get a low friction so that the object's (varied) friction decides
    // the grip: MuJoCo uses the larger of the two geoms' friction.
    object_body = scene->body("object");
    const int table = scene->body("table"), plate = scene->body("plate");
    for (int g = 0; g < m->ngeom; ++g) {
      const int b = m->geom_bodyid[g];
      if (b != 0 && b != object_body && b != table && b != plate) m->geom_friction[3 * g] = 0.3;
    }
  }

  // Gravity and Coriolis compensation on the robot's joints, as a real arm's controller does.
  void compensate() {
    mjData* d = scene->data();
    for (int k : arm_dof) d->qfrc_applied[k] = d->qfrc_bias[k];
    for (int k : fin_dof) d->qfrc_applied[k] = d->qfrc_bias[k];
  }

  RobotState state() const {
    const mjData* d = scene->data();
    RobotState s;
    s.arm_q.resize(static_cast<Eigen::Index>(arm_qpos.size()));
    for (size_t i = 0; i < arm_qpos.size(); ++i) s.arm_q[static_cast<Eigen::Index>(i)] = d->qpos[arm_qpos[i]];
    s.effector_q.resize(static_cast<Eigen::Index>(fin_qpos.size()));
    for (size_t i = 0; i < fin_qpos.size(); ++i) s.effector_q[static_cast<Eigen::Index>(i)] = d->qpos[fin_qpos[i]];
    return s;
  }

  void set_targets(const Eigen::VectorXd& arm, const Eigen::VectorXd& fingers) {
    mjData* d = scene->data();
    for (size_t i = 0; i < arm_act.size(); ++i) d->ctrl[arm_act[i]] = arm[static_cast<Eigen::Index>(i)];
    for (size_t i = 0; i < fin_act.size(); ++i) d->ctrl[fin_act[i]] = fingers[static_cast<Eigen::Index>(i)];
  }

  double grasp_width() const { return std::min(object->size[0], object->size[1]); }
};

PickPlaceEnv::PickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.task = task;
  I.eef = std::move(effector);
  if (!I.eef) throw Error("PickPlaceEnv", "no end-effector");
  if (I.eef->action_space().dim != 10)
    throw Error("PickPlaceEnv", task.name + " needs a 10-D parallel-gripper action space; the effector has " +
                                    std::to_string(I.eef->action_space().dim));
  I.layout = tactile::TactileLayout::load(task.layout);
  I.render = render;
  // The home pose: tool down 30 cm above the table in front of the robot, elbow up. IK from a
  // grid of seeds; among the solutions, the one whose elbow (forearm_link) is highest.
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = tool_down(0.0);
  home.translation() = Eigen::Vector3d(0.40, 0.0, 0.30);
  const KinematicChain& chain = I.eef->arm_chain();
  const KinematicChain elbow = I.eef->model().chain("forearm_link", chain.root());
  double best = -1e9;
  for (double pan : {0.0, M_PI})
    for (double lift : {-0.5, -1.0, -1.5, -2.0, -2.5})
      for (double el : {-2.2, -1.2, 1.2, 2.2})
        for (double w1 : {-1.5, 0.0, 1.5})
          for (double w2 : {-1.5708, 1.5708}) {
            Eigen::VectorXd seed(6);
            seed << pan, lift, el, w1, w2, 0.0;
            const IkResult r = chain.inverse(home, seed);
            if (!r.converged || r.q.cwiseAbs().maxCoeff() > M_PI + 0.3) continue;
            const double z = elbow.forward(r.q.head(elbow.dof())).translation().z();
            if (z > best) best = z, I.home_q = r.q;
          }
  if (I.home_q.size() == 0) throw Error(task.source, "no IK solution for the home pose (tool down at 0.40, 0, 0.30)");
}

PickPlaceEnv::~PickPlaceEnv() = default;

void PickPlaceEnv::reset(const std::string& object, uint64_t seed, int cell) {
  Impl& I = *impl_;
  I.object = &I.task.object(object);
  std::mt19937_64 rng(seed);
  I.mass = uniform(rng, I.object->mass[0], I.object->mass[1]);
  I.friction = uniform(rng, I.object->friction[0], I.object->friction[1]);
  const int c = ((cell % I.task.grid_cells()) + I.task.grid_cells()) % I.task.grid_cells();
  const int ix = c % I.task.grid_nx, iy = c / I.task.grid_nx;
  auto lerp = [](const std::array<double, 2>& r, int i, int n) { return n == 1 ? 0.5 * (r[0] + r[1]) : r[0] + (r[1] - r[0]) * i / (n - 1); };
  const Eigen::Vector3d pos(lerp(I.task.grid_x, ix, I.task.grid_nx), lerp(I.task.grid_y, iy, I.task.grid_ny), I.object->size[2] / 2 + 1e-4);
  const double yaw = uniform(rng, -I.task.yaw_jitter, I.task.yaw_jitter);
  I.scene = std::make_unique<sim::Scene>(sim::Scene::from_xml(I.build_xml(*I.object, pos, yaw), I.task.name + ".xml"));
  I.configure_model();
  I.rig = std::make_unique<sim::TactileRig>(*I.scene, I.layout);
  if (I.render) {
    if (!I.renderer) I.renderer = std::make_unique<sim::Renderer>(*I.scene, I.task.image_width, I.task.image_height);
    else I.renderer->attach(*I.scene);
  }
  std::vector<double> q = I.scene->qpos();
  Eigen::VectorXd open(static_cast<Eigen::Index>(I.fin_qpos.size()));
  for (size_t i = 0; i < I.arm_qpos.size(); ++i) q[static_cast<size_t>(I.arm_qpos[i])] = I.home_q[static_cast<Eigen::Index>(i)];
  RobotState s;
  s.arm_q = I.home_q;
  s.effector_q = Eigen::VectorXd::Zero(open.size());
  EffectorCommand cmd;
  cmd.tool_pose = I.eef->tool_pose(s);
  cmd.gripper_width = 1e9;  // clamped to the maximum opening
  const Eigen::VectorXd a = I.eef->encode_action(cmd, s);
  Eigen::MatrixXd A = a.transpose();
  RobotState nolimits = s;
  open = I.eef->decode(A, nolimits)[0].effector_q;
  for (size_t i = 0; i < I.fin_qpos.size(); ++i) q[static_cast<size_t>(I.fin_qpos[i])] = open[static_cast<Eigen::Index>(i)];
  I.scene->set_qpos(q);
  I.scene->forward();
  I.set_targets(I.home_q, open);
  I.steps = 0;
  I.success_step = 0;
  I.success = false;
  I.failure.clear();
  // Let the object settle on the table with the arm held at home.
  for (int k = 0; k < 2 * I.task.substeps; ++k) {
    I.compensate();
    I.scene->step(1);
  }
}

TaskObservation PickPlaceEnv::observe() {
  Impl& I = *impl_;
  TaskObservation o;
  if (I.render) {
    const sim::CameraImage base = I.renderer->render(*I.scene, "base");
    const sim::CameraImage wrist = I.renderer->render(*I.scene, "wrist");
    o.width = base.width;
    o.height = base.height;
    o.base_rgb = base.rgb;
    o.wrist_rgb = wrist.rgb;
  }
  o.tactile = I.rig->forces(*I.scene);
  o.state = I.eef->encode_state(I.state());
  o.prompt = prompt();
  return o;
}

void PickPlaceEnv::step(const Eigen::VectorXd& action) {
  Impl& I = *impl_;
  if (done()) throw Error("PickPlaceEnv::step", "the episode is over (reset first)");
  const int dim = I.eef->action_space().dim;
  if (action.size() != dim)
    throw Error("PickPlaceEnv::step", "action has shape [" + std::to_string(action.size()) + "]; the effector expects [" +
                                          std::to_string(dim) + "]");
  try {
    const Eigen::MatrixXd A = action.transpose();
    const EffectorCommand cmd = I.eef->decode(A, I.state())[0];
    I.set_targets(cmd.arm_q, cmd.effector_q);
    for (int k = 0; k < I.task.substeps; ++k) {
      I.compensate();
      I.scene->step(1);
    }
  } catch (const Error& e) {
    I.failure = std::string("error: ") + e.what();
  }
  ++I.steps;
  if (I.failure.empty() && I.scene->diverged()) {
    std::string w;
    for (const auto& s : I.scene->warnings()) w += (w.empty() ? "" : "; ") + s;
    I.failure = "diverged: " + (w.empty() ? std::string("non-finite state") : w);
  }
  if (I.failure.empty() && !I.success && object_on_plate() && !object_touches_pads() &&
      gripper_width() >= std::min(I.grasp_width() + 0.01, 0.08)) {
    I.success = true;
    I.success_step = I.steps;
  }
}

bool PickPlaceEnv::done() const { return impl_->success || !impl_->failure.empty() || impl_->steps >= impl_->task.max_steps; }
bool PickPlaceEnv::success() const { return impl_->success; }
int PickPlaceEnv::steps() const { return impl_->steps; }
int PickPlaceEnv::success_step() const { return impl_->success_step; }
const std::string& PickPlaceEnv::failure() const { return impl_->failure; }
std::string PickPlaceEnv::prompt() const { return "pick up the " + impl_->object->label + " and move it to the plate"; }
RobotState PickPlaceEnv::robot_state() const { return impl_->state(); }
Eigen::Isometry3d PickPlaceEnv::tcp_pose() const { return impl_->eef->tool_pose(impl_->state()); }
double PickPlaceEnv::gripper_width() const { return impl_->state().effector_q.sum(); }
const ObjectSpec& PickPlaceEnv::object() const { return *impl_->object; }
double PickPlaceEnv::object_mass() const { return impl_->mass; }
double PickPlaceEnv::object_friction() const { return impl_->friction; }
std::array<double, 2> PickPlaceEnv::plate_xy() const { return impl_->task.plate_xy; }
double PickPlaceEnv::plate_top() const { return 2 * kPlateHalfHeight; }
const TaskConfig& PickPlaceEnv::task() const { return impl_->task; }
const EndEffector& PickPlaceEnv::effector() const { return *impl_->eef; }

Eigen::Isometry3d PickPlaceEnv::object_pose() const {
  const sim::Vec3 p = impl_->scene->body_pos(impl_->object_body);
  const sim::Mat3 R = impl_->scene->body_xmat(impl_->object_body);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R[static_cast<size_t>(3 * r + c)];
  return T;
}

std::array<double, 2> PickPlaceEnv::pad_normal_forces() const {
  std::array<double, 2> f{0, 0};
  const auto& pads = impl_->rig->pads();
  for (size_t i = 0; i < pads.size() && i < 2; ++i) f[i] = pads[i].total(*impl_->scene).fz;
  return f;
}

bool PickPlaceEnv::object_touches_pads() const {
  for (const auto& pad : impl_->rig->pads())
    for (const auto& c : pad.contacts(*impl_->scene))
      if (c.other_geom >= 0 && impl_->scene->geom_body(c.other_geom) == impl_->object_body) return true;
  return false;
}

std::vector<std::string> PickPlaceEnv::contact_pairs() const {
  const mjModel* m = impl_->scene->model();
  const mjData* d = impl_->scene->data();
  std::vector<std::string> out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    out.push_back(impl_->scene->body_name(m->geom_bodyid[c.geom1]) + "/" + impl_->scene->body_name(m->geom_bodyid[c.geom2]));
  }
  return out;
}

bool PickPlaceEnv::object_on_plate() const {
  const Impl& I = *impl_;
  const Eigen::Isometry3d T = object_pose();
  const Eigen::Vector3d p = T.translation();
  const double dxy = std::hypot(p.x() - I.task.plate_xy[0], p.y() - I.task.plate_xy[1]);
  const bool upright = T.linear()(2, 2) > 0.9;
  const double bottom = p.z() - I.object->size[2] / 2;
  const sim::Vec3 v = I.scene->body_linear_velocity(I.object_body);
  const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return upright && dxy <= I.task.plate_radius - 0.01 && bottom > plate_top() - 0.006 && bottom < plate_top() + 0.01 && speed < 0.03;
}

}  // namespace vtla::bench
