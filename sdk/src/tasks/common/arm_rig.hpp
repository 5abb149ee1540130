#pragma once
// The robot half every benchmark environment shares (internal to libvtla): the UR5 + effector
// with position actuators and gravity compensation, action execution through the effector plugin
// (decode + IK -> joint targets, `substeps` physics steps), divergence and error capture, the
// tactile rig, camera rendering and the episode's bookkeeping (steps, latched success, failure).
// An environment writes its scene (SceneBuilder + robot + actuator_xml()), calls load(), homes the
// arm and decides success; everything else lives here.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vtla/tasks/task.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks::detail {

constexpr double kPlateHalfHeight = 0.006;  // the plate is 12 mm high
// The base is welded to the world, so MuJoCo's parent filter does not cover the arm's first joint.
constexpr const char* kBaseShoulderExclude = "<exclude body1=\"base_link\" body2=\"shoulder_link\"/>";
// The parallel gripper's wrist camera on gripper_base_link, beside the fingers, looking along the
// tool axis (camera x = -y_tool, y = -x_tool, so its -z is +z_tool).
constexpr const char* kGripperWristBody = "gripper_base_link";
constexpr const char* kGripperWristCamera = "pos=\"0.07 0 0.03\" xyaxes=\"0 -1 0 -1 0 0\" fovy=\"75\"";

// A rigid pick-and-place object: free body "object" with one box/cylinder geom "object_geom" of
// the episode's mass and sliding friction (torsional friction 0.01, condim 4: a pinched object
// does not spin about the grip axis), standing at pos with the given yaw.
void add_rigid_object(sim::SceneBuilder& b, const ObjectSpec& o, const Eigen::Vector3d& pos, double yaw, double mass,
                      double friction);

class ArmRig {
 public:
  ArmRig(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);

  // Joint angles for a tool pose: IK from a grid of seeds, keeping the solution whose elbow
  // (forearm_link) is highest. Error naming the task when none converges.
  Eigen::VectorXd solve_home(const Eigen::Isometry3d& tool) const;
  // The table-top world every task shares: the control-rate time step, the offscreen buffer, two
  // lights, the base camera, the floor and (unless the task builds its own) the table box, top at z = 0.
  void add_tabletop(sim::SceneBuilder& b, bool table_box = true) const;
  // The plate objects go to: task.plate_xy, task.plate_radius, 2 kPlateHalfHeight high.
  void add_plate(sim::SceneBuilder& b) const;
  // The robot under `robot_mount` with its actuators and `contact_xml` (exclusions), compiled to
  // MJCF text with the wrist camera (`camera_attrs`: pos, xyaxes, fovy) on body `wrist_body`.
  std::string finish_scene(sim::SceneBuilder& b, const std::string& contact_xml, const std::string& wrist_body,
                           const std::string& camera_attrs) const;
  // The <actuator> entries (act_<joint>) for the arm's and the effector's joints.
  std::string actuator_xml() const;
  // The effector's joint angles at its widest opening (an action whose gripper column is the max).
  Eigen::VectorXd open_effector_q(const Eigen::VectorXd& arm_q) const;

  // Compiles the scene, configures the solver (implicit integrator, elliptic cones, no-slip),
  // joint damping, the robot's low friction (the objects' friction decides a grip), the tactile
  // rig and the renderer, and clears the episode's bookkeeping.
  void load(const std::string& xml);
  // Puts the arm and effector at q, holds them there and lets the world settle.
  void home(const Eigen::VectorXd& arm_q, const Eigen::VectorXd& effector_q, int settle_steps);
  // One control step (see TaskEnv::step): the action decoded by the effector from the current
  // state, or a command decoded already; the caller checks success afterwards.
  void execute(const Eigen::VectorXd& action);
  void execute(const EffectorCommand& command);
  // Sets success at the current step unless it failed or already succeeded.
  void latch_success();

  // The current step's observation, computed (cameras rendered) once per control step.
  const TaskObservation& observe(const std::string& prompt);
  std::vector<uint8_t> render(const std::string& camera);
  RobotState state() const;
  Eigen::Isometry3d tcp_pose() const;
  bool done() const;
  // Is this body part of the robot (a descendant of robot_mount)?
  bool is_robot_body(int body) const;

  sim::Scene& scene() { return *scene_; }
  const sim::Scene& scene() const { return *scene_; }
  const sim::TactileRig& rig() const { return *rig_; }
  const TaskConfig& task() const { return task_; }
  const EndEffector& effector() const { return *eef_; }
  const tactile::TactileLayout& layout() const { return layout_; }

  // The effector joints' servo limit [N or N m], damping and armature: gains.finger_force /
  // finger_damping / finger_armature in the task file (defaults: the parallel gripper's 30 N, 12, 0.01).
  double finger_force = 30.0, finger_damping = 12.0, finger_armature = 0.01;

  int steps = 0, success_step = 0;
  bool success = false;
  std::string failure;

 private:
  void compensate();
  void finish_step();
  void run_targets(const Eigen::VectorXd& arm, const Eigen::VectorXd& effector);
  void set_targets(const Eigen::VectorXd& arm, const Eigen::VectorXd& effector);

  TaskConfig task_;
  std::shared_ptr<const EndEffector> eef_;
  tactile::TactileLayout layout_;
  bool render_ = false;
  std::unique_ptr<sim::Scene> scene_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::unique_ptr<sim::TactileRig> rig_;
  std::vector<int> arm_qpos_, arm_dof_, arm_act_, eff_qpos_, eff_dof_, eff_act_;
  int mount_body_ = -1;
  TaskObservation observed_;
  bool observed_valid_ = false;  // observed_ is this step's (cleared by load, home and execute)
};

}  // namespace vtla::tasks::detail
