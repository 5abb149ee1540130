# pick_place_gripper (docs/tasks.md, "pick_place_gripper"): the UR5 + parallel gripper with a Paxini-style
# pad on each finger picks one object from a seeded grid on the table and puts it on the plate.
# Sizes are full extents in metres (cylinder: diameter, diameter, height); mass [kg] and friction
# are drawn uniformly per episode from the ranges.
task: pick_place_gripper
kind: pick_place         # pick_place | pick_place_soft | pick_place_hand | peg_insertion (`vtla task list`)
tactile_group: gripper   # the episode file's tactile group
robot: ../robots/ur5_gripper.urdf
tactile_layout: ../sensors/paxini_gripper.yaml
end_effector:
  type: end_effector.parallel_gripper
  urdf: ../robots/ur5_gripper.urdf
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
gains: {arm_kp: 2500, wrist_kp: 600, finger_kp: 800}
objects:
  - {name: can,            label: can,            shape: cylinder, size: [0.066, 0.066, 0.115], mass: [0.15, 0.45], friction: [0.35, 1.0], rgba: [0.8, 0.15, 0.1, 1]}
  - {name: coffee_bottle,  label: coffee bottle,  shape: box,      size: [0.060, 0.060, 0.140], mass: [0.20, 0.50], friction: [0.35, 1.0], rgba: [0.35, 0.2, 0.1, 1]}
  - {name: gum_tin,        label: gum tin,        shape: box,      size: [0.080, 0.050, 0.040], mass: [0.05, 0.25], friction: [0.35, 1.0], rgba: [0.1, 0.6, 0.3, 1]}
  - {name: milk_carton,    label: milk carton,    shape: box,      size: [0.065, 0.065, 0.160], mass: [0.20, 0.55], friction: [0.35, 1.0], rgba: [0.9, 0.9, 0.95, 1]}
  - {name: plastic_bottle, label: plastic bottle, shape: cylinder, size: [0.060, 0.060, 0.180], mass: [0.10, 0.40], friction: [0.30, 0.9], rgba: [0.5, 0.75, 0.95, 1], unseen: true}
  - {name: square_bottle,  label: square bottle,  shape: box,      size: [0.055, 0.055, 0.170], mass: [0.15, 0.45], friction: [0.30, 0.9], rgba: [0.95, 0.75, 0.2, 1], unseen: true}
