// The shared robot machinery of the benchmark environments (arm_rig.hpp).
#include "tasks/common/arm_rig.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "vtla/core/error.hpp"

namespace vtla::tasks::detail {

namespace {

// Shoulder and elbow joints get arm_kp and strong damping, the wrists wrist_kp.
bool is_wrist(const std::string& joint) { return joint.rfind("wrist", 0) == 0; }

}  // namespace

ArmRig::ArmRig(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : task_(task), eef_(std::move(effector)), render_(render) {
  if (!eef_) throw Error(task.source, "no end-effector");
  layout_ = tactile::TactileLayout::load(task.layout);
  if (const ConfigNode* g = task.root.find("gains")) {
    finger_force = g->get_float("finger_force", finger_force);
    finger_damping = g->get_float("finger_damping", finger_damping);
    finger_armature = g->get_float("finger_armature", finger_armature);
    if (!(finger_force > 0) || !(finger_damping >= 0) || !(finger_armature >= 0))
      throw Error(g->loc().str(), "gains: finger_force must be positive, finger_damping and finger_armature >= 0");
  }
}

Eigen::VectorXd ArmRig::solve_home(const Eigen::Isometry3d& tool) const {
  const KinematicChain& chain = eef_->arm_chain();
  const KinematicChain elbow = eef_->model().chain("forearm_link", chain.root());
  Eigen::VectorXd best_q;
  double best = -1e9;
  for (double pan : {0.0, M_PI})
    for (double lift : {-0.5, -1.0, -1.5, -2.0, -2.5})
      for (double el : {-2.2, -1.2, 1.2, 2.2})
        for (double w1 : {-1.5, 0.0, 1.5})
          for (double w2 : {-1.5708, 1.5708}) {
            Eigen::VectorXd seed(6);
            seed << pan, lift, el, w1, w2, 0.0;
            const IkResult r = chain.inverse(tool, seed);
            if (!r.converged || r.q.cwiseAbs().maxCoeff() > M_PI + 0.3) continue;
            const double z = elbow.forward(r.q.head(elbow.dof())).translation().z();
            if (z > best) best = z, best_q = r.q;
          }
  if (best_q.size() == 0) {
    const Eigen::Vector3d p = tool.translation();
    throw Error(task_.source, "no IK solution for the home pose (tool at " + std::to_string(p.x()) + ", " +
                                  std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")");
  }
  return best_q;
}

void add_rigid_object(sim::SceneBuilder& b, const ObjectSpec& o, const Eigen::Vector3d& pos, double yaw, double mass,
                      double friction) {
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
  g.contact.condim = 4;
  obj.geoms.push_back(g);
  b.body(obj);
}

void ArmRig::add_tabletop(sim::SceneBuilder& b, bool table_box) const {
  b.timestep(1.0 / (task_.control_hz * task_.substeps)).offscreen(std::max(64, task_.image_width), std::max(64, task_.image_height));
  b.light("key", {0.6, -0.6, 1.6}, {-0.3, 0.4, -1.0}, 0.6).light("fill", {-0.4, 0.5, 1.2}, {0.4, -0.3, -1.0}, 0.3);
  b.camera("base", {1.05, 0.0, 0.55}, {0.42, 0.02, 0.0}, 50.0);
  b.raw("worldbody", "<geom name=\"floor\" type=\"plane\" pos=\"0 0 -0.75\" size=\"3 3 0.1\" rgba=\"0.45 0.45 0.5 1\"/>");
  if (!table_box) return;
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
}

void ArmRig::add_plate(sim::SceneBuilder& b) const {
  sim::BodySpec plate;
  plate.name = "plate";
  plate.pos = {task_.plate_xy[0], task_.plate_xy[1], 0.0};
  sim::GeomSpec disc;
  disc.name = "plate_geom";
  disc.type = "cylinder";
  disc.size = {task_.plate_radius, kPlateHalfHeight, 0};
  disc.pos = {0, 0, kPlateHalfHeight};
  disc.rgba = {0.95, 0.95, 0.92, 1.0};
  disc.contact.friction = {0.8, 0.005, 0.0001};
  plate.geoms.push_back(disc);
  b.body(plate);
}

std::string ArmRig::finish_scene(sim::SceneBuilder& b, const std::string& contact_xml, const std::string& wrist_body,
                                 const std::string& camera_attrs) const {
  b.robot(task_.urdf, "robot_mount", {0, 0, 0});
  b.raw("actuator", actuator_xml());
  if (!contact_xml.empty()) b.raw("contact", contact_xml);
  std::string xml = b.xml();
  const size_t at = xml.find("<body name=\"" + wrist_body + "\"");
  if (at == std::string::npos) throw Error(task_.urdf, "has no " + wrist_body + " body for the wrist camera");
  xml.insert(xml.find('>', at) + 1, "<camera name=\"wrist\" " + camera_attrs + "/>");
  return xml;
}

std::string ArmRig::actuator_xml() const {
  std::string act;
  for (const std::string& j : eef_->arm_chain().joint_names())
    act += "<position name=\"act_" + j + "\" joint=\"" + j + "\" kp=\"" + std::to_string(is_wrist(j) ? task_.wrist_kp : task_.arm_kp) +
           "\" forcelimited=\"true\" forcerange=\"" + (is_wrist(j) ? "-28 28" : "-150 150") + "\"/>";
  const std::string f = std::to_string(finger_force);
  for (const std::string& j : eef_->effector_joint_names())
    act += "<position name=\"act_" + j + "\" joint=\"" + j + "\" kp=\"" + std::to_string(task_.finger_kp) +
           "\" forcelimited=\"true\" forcerange=\"-" + f + " " + f + "\"/>";
  return act;
}

Eigen::VectorXd ArmRig::open_effector_q(const Eigen::VectorXd& arm_q) const {
  RobotState s;
  s.arm_q = arm_q;
  s.effector_q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(eef_->effector_joint_names().size()));
  EffectorCommand cmd;
  cmd.tool_pose = eef_->tool_pose(s);
  cmd.gripper_width = 1e9;  // a gripper: clamped to the maximum opening
  const ActionSpace& space = eef_->action_space();
  if (space.dim > 10) cmd.effector_q = s.effector_q;  // a hand: every finger joint at 0 (extended)
  const Eigen::VectorXd a = eef_->encode_action(cmd, s);
  return eef_->decode(a.transpose(), s)[0].effector_q;
}

void ArmRig::load(const std::string& xml) {
  observed_valid_ = false;
  scene_ = std::make_unique<sim::Scene>(sim::Scene::from_xml(xml, task_.name + ".xml"));
  mjModel* m = scene_->model();
  m->opt.integrator = mjINT_IMPLICIT;
  // Grasping: elliptic friction cones with a high impedance ratio and a few no-slip iterations,
  // so a pinched object inside its friction cone does not creep (MuJoCo's soft contacts
  // otherwise let it slide slowly under any load).
  m->opt.cone = mjCONE_ELLIPTIC;
  m->opt.impratio = 10.0;
  m->opt.noslip_iterations = 3;
  arm_qpos_.clear(), arm_dof_.clear(), arm_act_.clear(), eff_qpos_.clear(), eff_dof_.clear(), eff_act_.clear();
  for (const std::string& j : eef_->arm_chain().joint_names()) {
    const int id = scene_->joint(j);
    arm_qpos_.push_back(m->jnt_qposadr[id]);
    arm_dof_.push_back(m->jnt_dofadr[id]);
    arm_act_.push_back(scene_->actuator("act_" + j));
    m->dof_damping[m->jnt_dofadr[id]] = is_wrist(j) ? 20.0 : 120.0;
    m->dof_armature[m->jnt_dofadr[id]] = 0.05;
  }
  for (const std::string& j : eef_->effector_joint_names()) {
    const int id = scene_->joint(j);
    eff_qpos_.push_back(m->jnt_qposadr[id]);
    eff_dof_.push_back(m->jnt_dofadr[id]);
    eff_act_.push_back(scene_->actuator("act_" + j));
    m->dof_damping[m->jnt_dofadr[id]] = finger_damping;
    m->dof_armature[m->jnt_dofadr[id]] = finger_armature;
  }
  // The robot's own geoms get a low friction so that the object's (varied) friction decides the
  // grip: MuJoCo uses the larger of the two geoms' friction.
  mount_body_ = scene_->body("robot_mount");
  for (int g = 0; g < m->ngeom; ++g)
    if (is_robot_body(m->geom_bodyid[g])) m->geom_friction[3 * g] = 0.3;
  rig_ = std::make_unique<sim::TactileRig>(*scene_, layout_, 1.0, sim::parse_pressure_model(task_.tactile_model));
  // No multisampling for the cameras: on llvmpipe 4x MSAA (MuJoCo's default) doubles the cost of
  // a 96 px frame (bench_tasks: 160 -> 325 steps/s per core with both cameras), and a policy's
  // 64-96 px input gains nothing from smoothed edges. Read by mjr_makeContext (renderer set-up).
  m->vis.quality.offsamples = 0;
  if (render_) {
    if (!renderer_) renderer_ = std::make_unique<sim::Renderer>(*scene_, task_.image_width, task_.image_height);
    else renderer_->attach(*scene_);
  }
  steps = success_step = 0;
  success = false;
  failure.clear();
}

bool ArmRig::is_robot_body(int body) const {
  const mjModel* m = scene_->model();
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == mount_body_) return true;
  return false;
}

void ArmRig::home(const Eigen::VectorXd& arm_q, const Eigen::VectorXd& effector_q, int settle_steps) {
  std::vector<double> q = scene_->qpos();
  for (size_t i = 0; i < arm_qpos_.size(); ++i) q[static_cast<size_t>(arm_qpos_[i])] = arm_q[static_cast<Eigen::Index>(i)];
  for (size_t i = 0; i < eff_qpos_.size(); ++i) q[static_cast<size_t>(eff_qpos_[i])] = effector_q[static_cast<Eigen::Index>(i)];
  observed_valid_ = false;
  scene_->set_qpos(q);
  scene_->forward();
  set_targets(arm_q, effector_q);
  for (int k = 0; k < settle_steps; ++k) {
    compensate();
    scene_->step(1);
  }
}

// Gravity and Coriolis compensation on the robot's joints, as a real arm's controller does.
void ArmRig::compensate() {
  mjData* d = scene_->data();
  for (int k : arm_dof_) d->qfrc_applied[k] = d->qfrc_bias[k];
  for (int k : eff_dof_) d->qfrc_applied[k] = d->qfrc_bias[k];
}

void ArmRig::set_targets(const Eigen::VectorXd& arm, const Eigen::VectorXd& effector) {
  mjData* d = scene_->data();
  for (size_t i = 0; i < arm_act_.size(); ++i) d->ctrl[arm_act_[i]] = arm[static_cast<Eigen::Index>(i)];
  for (size_t i = 0; i < eff_act_.size(); ++i) d->ctrl[eff_act_[i]] = effector[static_cast<Eigen::Index>(i)];
}

void ArmRig::execute(const Eigen::VectorXd& action) {
  if (done()) throw Error(task_.name + " step", "the episode is over (reset first)");
  const int dim = eef_->action_space().dim;
  if (action.size() != dim)
    throw Error(task_.name + " step", "action has shape [" + std::to_string(action.size()) + "]; the effector expects [" +
                                          std::to_string(dim) + "]");
  try {
    const EffectorCommand cmd = eef_->decode(action.transpose(), state())[0];
    run_targets(cmd.arm_q, cmd.effector_q);
  } catch (const Error& e) {
    failure = std::string("error: ") + e.what();
  }
  finish_step();
}

void ArmRig::execute(const EffectorCommand& command) {
  if (done()) throw Error(task_.name + " step", "the episode is over (reset first)");
  auto check = [&](const Eigen::VectorXd& q, size_t want, const char* what) {
    if (static_cast<size_t>(q.size()) != want)
      throw Error(task_.name + " step", std::string("command ") + what + " has shape [" + std::to_string(q.size()) +
                                            "]; the robot has [" + std::to_string(want) + "] (a command for another effector?)");
    if (!q.allFinite()) throw Error(task_.name + " step", std::string("command ") + what + " is not finite");
  };
  check(command.arm_q, arm_act_.size(), "arm_q");
  check(command.effector_q, eff_act_.size(), "effector_q");
  try {
    run_targets(command.arm_q, command.effector_q);
  } catch (const Error& e) {
    failure = std::string("error: ") + e.what();
  }
  finish_step();
}

void ArmRig::run_targets(const Eigen::VectorXd& arm, const Eigen::VectorXd& effector) {
  set_targets(arm, effector);
  for (int k = 0; k < task_.substeps; ++k) {
    compensate();
    scene_->step(1);
  }
}

void ArmRig::finish_step() {
  observed_valid_ = false;
  ++steps;
  if (failure.empty() && scene_->diverged()) {
    std::string w;
    for (const auto& s : scene_->warnings()) w += (w.empty() ? "" : "; ") + s;
    failure = "diverged: " + (w.empty() ? std::string("non-finite state") : w);
  }
}

void ArmRig::latch_success() {
  if (success || !failure.empty()) return;
  success = true;
  success_step = steps;
}

bool ArmRig::done() const { return success || !failure.empty() || steps >= task_.max_steps; }

RobotState ArmRig::state() const {
  const mjData* d = scene_->data();
  RobotState s;
  s.arm_q.resize(static_cast<Eigen::Index>(arm_qpos_.size()));
  for (size_t i = 0; i < arm_qpos_.size(); ++i) s.arm_q[static_cast<Eigen::Index>(i)] = d->qpos[arm_qpos_[i]];
  s.effector_q.resize(static_cast<Eigen::Index>(eff_qpos_.size()));
  for (size_t i = 0; i < eff_qpos_.size(); ++i) s.effector_q[static_cast<Eigen::Index>(i)] = d->qpos[eff_qpos_[i]];
  return s;
}

Eigen::Isometry3d ArmRig::tcp_pose() const { return eef_->tool_pose(state()); }

const TaskObservation& ArmRig::observe(const std::string& prompt) {
  if (observed_valid_ && observed_.prompt == prompt) return observed_;
  TaskObservation& o = observed_;
  o = TaskObservation{};
  if (render_) {
    const sim::CameraImage base = renderer_->render(*scene_, "base");
    const sim::CameraImage wrist = renderer_->render(*scene_, "wrist");
    o.width = base.width;
    o.height = base.height;
    o.base_rgb = base.rgb;
    o.wrist_rgb = wrist.rgb;
  }
  o.tactile = rig_->forces(*scene_);
  o.state = eef_->encode_state(state());
  o.prompt = prompt;
  observed_valid_ = true;
  return o;
}

std::vector<uint8_t> ArmRig::render(const std::string& camera) {
  if (!renderer_) throw Error(task_.name, "camera '" + camera + "': the environment was built without rendering");
  return renderer_->render(*scene_, camera).rgb;
}

}  // namespace vtla::tasks::detail
