# pick_place_hand (docs/tasks.md, "pick_place_hand"): the UR5 + the 16-joint four-finger hand with 11
# Paxini-style pads picks one bottle from a seeded grid on the table with a side (power) grasp and
# stands it on the plate. Sizes are full extents in metres (cylinder: diameter, diameter, height),
# sized for the hand's palm-to-fingertip hook (about 61 mm); mass [kg] and friction are drawn
# uniformly per episode from the ranges.
task: pick_place_hand
kind: pick_place_hand    # pick_place | pick_place_soft | pick_place_hand | peg_insertion (`vtla task list`)
tactile_group: hand      # the episode file's tactile group (11 pads, 824 taxels)
robot: ../robots/ur5_hand.urdf
tactile_layout: ../sensors/paxini_hand.yaml
end_effector:
  type: end_effector.dexterous_hand
  urdf: ../robots/ur5_hand.urdf
  state: eef
  relative_to: chunk_start
  workspace_min: [0.1, -0.5, 0.02]
  workspace_max: [0.8, 0.5, 0.6]
control_hz: 30
substeps: 20             # physics at 600 Hz
max_steps: 1500
image: {width: 64, height: 64}
grid: {x: [0.40, 0.50], y: [-0.20, -0.08], nx: 3, ny: 3, yaw_jitter: 0.3}
plate: {xy: [0.45, 0.20], radius: 0.085}
# Hand joints: position servos of finger_kp [N m/rad] limited to finger_force [N m] (the URDF's
# 0.7 N m), with joint damping finger_damping [N m s/rad] and armature finger_armature [kg m^2].
gains: {arm_kp: 2500, wrist_kp: 600, finger_kp: 4.0, finger_force: 0.7, finger_damping: 0.25, finger_armature: 0.004}
objects:
  - {name: coffee_bottle,  label: coffee bottle,  shape: box,      size: [0.056, 0.056, 0.140], mass: [0.15, 0.45], friction: [0.30, 1.0], rgba: [0.35, 0.2, 0.1, 1]}
  - {name: milk_carton,    label: milk carton,    shape: box,      size: [0.058, 0.058, 0.155], mass: [0.15, 0.50], friction: [0.30, 1.0], rgba: [0.9, 0.9, 0.95, 1]}
  - {name: plastic_bottle, label: plastic bottle, shape: cylinder, size: [0.054, 0.054, 0.170], mass: [0.10, 0.40], friction: [0.30, 0.9], rgba: [0.5, 0.75, 0.95, 1], unseen: true}
  - {name: square_bottle,  label: square bottle,  shape: box,      size: [0.052, 0.052, 0.160], mass: [0.15, 0.45], friction: [0.30, 0.9], rgba: [0.95, 0.75, 0.2, 1], unseen: true}
